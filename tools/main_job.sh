#!/usr/bin/env bash
# The main job: set up (build only the program), then run the embedded default configuration
# on two MPI ranks: a hot cut, two 17-inch disc cutters at 600 C rolling over a bonded sandstone
# block under 5 MPa confinement (examples/cut_small.toml; results in out/cut_small/).
# Extra arguments go to `rockdem run` (e.g. --set cut.penetration=0.004, or a file of your own).
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
bash tools/setup.sh rockdem
exec mpiexec -n 2 --oversubscribe --allow-run-as-root build/rockdem run "$@"
