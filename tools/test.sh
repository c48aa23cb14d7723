#!/usr/bin/env bash
# Set up, build and run the whole test suite (serial unit tests, MPI tests at 1, 2 and
# 3 ranks, command-line tests) with CTest.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
bash tools/setup.sh
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
cd build
ctest --output-on-failure --timeout 900 -j 2
