#!/usr/bin/env bash
# Install what rockdem needs from Debian 12 packages (only what is missing), then configure
# build/ (CMakePresets.json's `release`) and build what is asked:
#   bash tools/setup.sh [--test-tools] [all | TARGET...]
#     all (the default)  everything: the program and the test executables
#     TARGET...          only these CMake targets, e.g. `rockdem` (the program, with its plot
#                        scripts and data copied to build/share/rockdem/)
#     --test-tools       also install what only the test suite uses (clang-format)
# Called by tools/main_job.sh (`rockdem`) and tools/test.sh (`--test-tools all`).
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

packages=(build-essential cmake pkg-config git
          libopenmpi-dev openmpi-bin libeigen3-dev libhdf5-openmpi-dev libmetis-dev
          catch2 libfmt-dev libtomlplusplus-dev libcli11-dev nlohmann-json3-dev zlib1g-dev
          python3-matplotlib)  # plots (PNG) of lab tests
test_packages=(clang-format)  # tools/format.sh --check (CTest test `format`)

targets=()
for a in "$@"; do
  case "$a" in
    --test-tools) packages+=("${test_packages[@]}") ;;
    all) ;;
    -*) echo "setup.sh: unknown option $a" >&2; exit 2 ;;
    *) targets+=("$a") ;;
  esac
done

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "rockdem setup: installing ${missing[*]}"
  SUDO=""
  if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update -qq
  $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

jobs=$(nproc 2>/dev/null || echo 2)
build_args=()
if [ ${#targets[@]} -gt 0 ]; then build_args=(--target "${targets[@]}"); fi
cmake --preset release > build.log 2>&1 || { cat build.log; exit 1; }
cmake --build --preset release -j "$jobs" "${build_args[@]}" >> build.log 2>&1 || { tail -50 build.log; exit 1; }
echo "rockdem setup: built ${targets[*]:-all} in build/"
