#!/usr/bin/env bash
# Build the unit and MPI tests with AddressSanitizer + UndefinedBehaviorSanitizer in
# build-asan/ (CMakePresets.json's `sanitize`: -O1 -g, assertions on) and run them: the unit
# tests once, the MPI tests at 1, 2 and 3 ranks. Any finding (memory error, undefined
# behaviour, a leak in rockdem code) stops that run and fails the script; Catch2 names the case.
#   bash tools/sanitize.sh           build, then run everything
#   bash tools/sanitize.sh --no-build    run what build-asan/ holds
# Leaks: tools/lsan.supp leaves out what Open MPI and the libraries under it keep until exit
# (ROCKDEM_PRINT_SUPPRESSIONS=1 lists the suppressions each run used).
# Cost: the build takes about 1050 CPU-seconds, the runs 650-860 (10-20 min on a shared
# 2-core machine), more than the whole of tools/test.sh, so CI does not run it.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

build=1
if [ "${1:-}" = "--no-build" ]; then build=0; fi

if [ $build -eq 1 ]; then
  jobs=$(nproc 2>/dev/null || echo 2)
  start=$SECONDS
  cmake --preset sanitize > build-asan.log 2>&1 || { cat build-asan.log; exit 1; }
  cmake --build --preset sanitize -j "$jobs" >> build-asan.log 2>&1 || { tail -50 build-asan.log; exit 1; }
  echo "sanitize: built unit_tests and mpi_tests in $((SECONDS - start)) s"
fi

# halt_on_error: the first finding ends the run with a non-zero status (UBSan is built
# recoverable, so it needs it too). fast_unwind_on_malloc=0: Open MPI and its plug-ins are built
# without frame pointers, so only the slow unwinder sees their frames in an allocation's stack,
# which tools/lsan.supp matches to leave out what they keep until exit (their plug-ins are
# unloaded by then, so the frame next to malloc often has no module name).
export ASAN_OPTIONS="halt_on_error=1:detect_leaks=1:fast_unwind_on_malloc=0:check_initialization_order=1:strict_init_order=1:detect_stack_use_after_return=1"
export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1"
export LSAN_OPTIONS="suppressions=$PWD/tools/lsan.supp:print_suppressions=${ROCKDEM_PRINT_SUPPRESSIONS:-0}"
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1

run() {
  local label=$1; shift
  local start=$SECONDS
  if ! "$@" > "build-asan/$label.log" 2>&1; then
    tail -80 "build-asan/$label.log"
    echo "sanitize: $label FAILED (full log: build-asan/$label.log)" >&2
    exit 1
  fi
  echo "sanitize: $label passed in $((SECONDS - start)) s ($(grep -E '^(All tests passed|test cases:)' "build-asan/$label.log" | tail -1))"
}

run unit build-asan/tests/unit_tests --use-colour no
for np in 1 2 3; do
  run "mpi_np$np" mpiexec -n "$np" --oversubscribe --allow-run-as-root build-asan/tests/mpi_tests --use-colour no
done
echo "sanitize: all clean"
