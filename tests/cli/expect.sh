#!/usr/bin/env bash
# expect.sh RC REGEX -- CMD...: run CMD, require exit code RC and REGEX in its output.
set -u
rc_want=$1; re=$2; shift 3
out=$("$@" 2>&1); rc=$?
echo "$out"
[ "$rc" -eq "$rc_want" ] || { echo "expect.sh: exit code $rc, wanted $rc_want"; exit 1; }
echo "$out" | grep -Eq -- "$re" || { echo "expect.sh: output does not match /$re/"; exit 1; }
