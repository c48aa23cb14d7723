#!/usr/bin/env bash
# Set up, build everything and run the whole test suite with CTest (CMakePresets.json's
# `release` test preset, 2 jobs): each unit case, each MPI case at 1, 2 and 3 ranks, and the
# command-line tests, one CTest test each.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
bash tools/setup.sh --test-tools all
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
ctest --preset release
