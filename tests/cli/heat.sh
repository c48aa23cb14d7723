#!/usr/bin/env bash
# heat.sh CASE ROCKDEM MPIEXEC OUTDIR SOURCE_DIR: the thermal scenarios end to end on the
# small examples (examples/heat_small.toml, examples/hot_ucs_small.toml), shortened.
#   heat - 2 ranks, heat to 300 C: exit 0, a 300 C row in heating.md, the measured pipe-network
#          conductivity within physics.md §8.4's 0.35-0.47 W/(m K), temperature snapshots written;
#   hot  - 1 rank, UCS at 25 C and hot at 600 C: exit 0, both rows of Table 4 with a number.
set -u
case_=$1; rockdem=$2; mpiexec=$3; out=$4; src=$5
fail() { echo "heat.sh $case_: $*"; exit 1; }
rm -rf "$out/$case_"
case "$case_" in
heat)
  "$mpiexec" -n 2 --oversubscribe --allow-run-as-root "$rockdem" run "$src/examples/heat_small.toml" \
    --set 'heat.temperatures_C=[300.0]' -o "$out/heat" > "$out/heat.log" 2>&1 || { cat "$out/heat.log"; fail "exit code $?"; }
  cat "$out/heat.log"
  grep -Eq '^\| 300 \| 0\.[0-9]+ \| [0-9.]+ / 2[0-9][0-9]\.[0-9] / 300\.0 \|' "$out/heat/heating.md" || fail "no 300 C row in heating.md"
  python3 - "$out/heat/summary.json" <<'PY' || fail "conductivity out of range"
import json, sys
s = json.load(open(sys.argv[1]))
k = s["conductivity"]["k_gradient"]
print("k_gradient", k, "converged", s["conductivity"]["converged"])
sys.exit(0 if 0.35 <= k <= 0.47 and s["conductivity"]["converged"] else 1)
PY
  ls "$out/heat/snapshots_heating/heating_00000500.h5" "$out/heat/snapshots_heating/heating.xdmf" > /dev/null \
    || fail "temperature snapshots missing"
  ;;
hot)
  "$rockdem" run "$src/examples/hot_ucs_small.toml" --set 'heat.temperatures_C=[25.0, 600.0]' \
    --set 'test.confinements=[0.0]' -o "$out/hot" > "$out/hot.log" 2>&1 || { cat "$out/hot.log"; fail "exit code $?"; }
  cat "$out/hot.log"
  for t in 25 600; do
    grep -Eq "^\| $t \| [0-9.]+ \| [0-9.]+ \| [0-9]+\.[0-9]+ \|" "$out/hot/tables34.md" || fail "no Table 4 row for $t C"
  done
  ;;
*) fail "unknown case" ;;
esac
echo "heat.sh $case_: ok"
