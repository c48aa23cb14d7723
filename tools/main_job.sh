#!/usr/bin/env bash
# The main job: set up (build only the program), then pack and settle the paper's
# 50 x 100 mm specimen on two MPI ranks with the embedded default configuration
# (examples/pack_specimen.toml). Extra arguments go to `rockdem run` (e.g. --set pack.porosity=0.38).
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
bash tools/setup.sh rockdem
exec mpiexec -n 2 --oversubscribe --allow-run-as-root build/rockdem run "$@"
