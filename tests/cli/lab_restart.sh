#!/usr/bin/env bash
# lab_restart.sh CASE ROCKDEM MPIEXEC OUTDIR SOURCE_DIR: the lab and heat scenarios stop and
# resume mid-stage (scenarios/blocks/stage_log.hpp), on shortened small examples.
#   compression - 2 ranks, ucs_small with a UCS and one triaxial test: an uninterrupted run A
#                 with periodic checkpoints, and a run B with the same checkpoints that stops
#                 (exit 75) at every few of them (checkpoint.stop_after_writes) and is
#                 restarted with --restart latest until it finishes. B passes through several
#                 stages (genesis, tests); its curves.csv, cracks.csv, timeseries.csv and
#                 summary numbers must equal A's exactly: a restart on the same rank count
#                 continues bit for bit. (A checkpoint write makes the next step rebuild the
#                 neighbour lists, as a restart does, so A must write where B stops.)
#   hot         - the same on 1 rank for hot_compression heated to 600 C (the stops land in
#                 the genesis, the heating's thermal steps and the test): tables34.csv,
#                 curves.csv and cracks.csv equal A's.
#   heat        - the same on 1 rank for heat to 300 C: heating.csv, heating_cracks.csv and
#                 the summary's stage table equal A's. (On 2 ranks a heating restarted mid-way
#                 drifts from the uninterrupted run in the 7th digit of the contact forces
#                 after a few hundred thermal steps: a state that is not restored exactly on
#                 2 ranks, not found yet; the 2-rank compression case is exact.)
#   calibrate   - the same on 1 rank for `rockdem calibrate` (one outer iteration from a far
#                 start, so a genesis remake, several UCS sessions and a triaxial one): the
#                 restart replays the search from the journal, so calibration.csv,
#                 calibrated.toml (but its output folder) and the curves
#                 equal A's.
#   ranks       - a checkpoint of A (compression) written inside the triaxial test, restarted
#                 on 1 rank: it finishes, its UCS test is A's (read from the journal, exact),
#                 and its triaxial peak agrees with A's within 10 %: the specimen is the same,
#                 only the summation order after the restart differs, which moves the peak of
#                 this 757-ball specimen by a few per cent (far less than its 9.5 % seed
#                 scatter, tests/cli/ucs_ranks.sh).
set -u
case_=$1; R=$2; MPIEXEC=$3; W=$4/lab_restart_$1; SRC=$5
M="$MPIEXEC --oversubscribe --allow-run-as-root"
fail() { echo "lab_restart.sh $case_: FAILED: $*"; exit 1; }
rm -rf "$W"; mkdir -p "$W"; cd "$W" || exit 1

# Shortened: a quick genesis, fast platens stopping soon after the peak (what is checked does
# not depend on the test being quasi-static).
CK=(--set checkpoint.keep=1000 --set checkpoint.fsync=false --set checkpoint.every_steps=4000
    --set checkpoint.every_thermal_steps=1500 --set pack.growth_stages=5 --set pack.stage_steps=200
    --set pack.settle_steps_max=1000 --set pack.servo_steps_max=4000 --set test.relax_steps=300
    --set test.post_peak_fraction=0.9)
CMD=run
case $case_ in
calibrate)
  NP=1; T=$SRC/examples/calibrate_small.toml; CMD=calibrate
  # The full genesis here: the shortened one leaves a specimen whose first UCS test fails.
  SETS=(--set contact.emod=40e9 --set bond.emod=40e9 --set bond.tensile_strength=120e6 --set bond.cohesion=240e6
        --set 'test.confinements=[0.0, 5.0e6]' --set calibrate.max_iterations=1 --set test.platen_velocity=0.02
        --set checkpoint.keep=1000 --set checkpoint.fsync=false --set checkpoint.every_steps=4000) ;;
compression | ranks)
  NP=2; T=$SRC/examples/ucs_small.toml
  SETS=(--set 'test.confinements=[0.0, 1.0e6]' --set test.platen_velocity=0.02 "${CK[@]}") ;;
hot)
  NP=1; T=$SRC/examples/hot_ucs_small.toml
  SETS=(--set 'heat.temperatures_C=[600.0]' --set 'test.confinements=[0.0]' --set test.platen_velocity=0.02 "${CK[@]}") ;;
heat)
  NP=1; T=$SRC/examples/heat_small.toml
  SETS=(--set 'heat.temperatures_C=[300.0]' --set heat.measure_conductivity=false "${CK[@]}") ;;
*) fail "unknown case" ;;
esac

# A: uninterrupted.
$M -n $NP "$R" $CMD "$T" -o a -q "${SETS[@]}" > a.log 2>&1
rc=$?; [ $rc -eq 0 ] || [ $CMD = calibrate -a $rc -eq 3 ] || { tail -30 a.log; fail "run A failed ($rc)"; }
# A's checkpoint files (in a heating, several writes at one step index share a file, so this
# is a lower bound of its periodic writes; B then stops more often, which is fine).
writes=$(ls a/checkpoints/checkpoint_*.h5 | wc -l)

same() {  # same FILE...: B's copy of each equals A's
  for f in "$@"; do cmp "a/$f" "b/$f" || fail "$f differs between the uninterrupted and the restarted run"; done
}
summary_equal() {  # every number of summary.json but the wall-clock ones
  python3 - a/summary.json b/summary.json <<'PY' || fail "summary.json differs"
import json, sys
def strip(x):
    if isinstance(x, dict):
        return {k: strip(v) for k, v in x.items() if k != "wall_seconds"}
    if isinstance(x, list):
        return [strip(v) for v in x]
    return x
a, b = (strip(json.load(open(f))) for f in sys.argv[1:])
if a != b:
    print(json.dumps(a, indent=1)[:3000]); print(json.dumps(b, indent=1)[:3000]); sys.exit(1)
PY
}

if [ "$case_" = ranks ]; then
  # The last checkpoint of A written inside the triaxial test (test1).
  ck=""
  for f in a/checkpoints/checkpoint_*.h5; do
    "$R" info "$f" | grep -q "stage in progress: test1;" && ck=$f
  done
  [ -n "$ck" ] || fail "no checkpoint of A inside test1"
  cp -r a b
  $M -n 1 "$R" run "$T" -o b "${SETS[@]}" --restart "$ck" > b.log 2>&1 || { tail -30 b.log; fail "restart on 1 rank failed"; }
  grep -q "written on 2 ranks, now 1, repartitioned with METIS" b.log || { tail -30 b.log; fail "no repartition line"; }
  python3 - a/summary.json b/summary.json <<'PY' || fail "results disagree"
import json, sys
a, b = (json.load(open(f))["tests"] for f in sys.argv[1:])
print(f"UCS {a[0]['peak_Pa']:.6g} vs {b[0]['peak_Pa']:.6g}; triaxial peak {a[1]['peak_Pa']:.6g} vs {b[1]['peak_Pa']:.6g}")
assert a[0] == b[0], "the finished UCS test must come back from the journal unchanged"
assert abs(b[1]["peak_Pa"] - a[1]["peak_Pa"]) < 0.10 * a[1]["peak_Pa"]
PY
  exit 0
fi

# B: the same run in about five pieces, each stopping at one of A's checkpoint steps.
per=$(( (writes + 4) / 5 )); [ "$per" -ge 1 ] || per=1
stops=0
args=($CMD "$T" -o b "${SETS[@]}" --set checkpoint.stop_after_writes=$per)
for i in $(seq 1 40); do
  $M -n $NP "$R" "${args[@]}" > b$i.log 2>&1; rc=$?
  # (`rockdem calibrate` exits 3 when it did not converge: a finished run too)
  [ $rc -eq 0 ] || { [ $CMD = calibrate ] && [ $rc -eq 3 ]; } && break
  [ $rc -eq 75 ] || { tail -30 b$i.log; fail "segment $i: exit code $rc, wanted 0 or 75"; }
  stops=$((stops + 1))
  grep -q "stopped on checkpoint.stop_after_writes" b$i.log || { tail -20 b$i.log; fail "segment $i: no stop message"; }
  args=($CMD "$T" -o b "${SETS[@]}" --set checkpoint.stop_after_writes=$per --restart latest)
done
[ $rc -eq 0 ] || [ $rc -eq 3 ] || fail "B did not finish in 40 segments"
[ $stops -ge 2 ] || fail "B stopped only $stops times: the test did not exercise a chain of restarts"
echo "A wrote $writes checkpoints; B finished after $stops stops, every $per checkpoints; stages resumed in:"
grep -ho "inside stage '[a-z_0-9]*'" b*.log | sort | uniq -c
case $case_ in
compression) same curves.csv cracks.csv timeseries.csv; summary_equal ;;
calibrate)
  [ "$(wc -l < a/calibration.csv)" -ge 4 ] || fail "the calibration made fewer than 3 tries: nothing to replay"
  same calibration.csv curves.csv cracks.csv
  # calibrated.toml repeats the run's own output folder: the rest must agree, and it must not
  # carry the search's checkpoint keys (a stop_after_writes would stop the user's check).
  grep -q "^stop_after_writes = \|^\[checkpoint\]" b/calibrated.toml && fail "calibrated.toml carries checkpoint keys"
  diff <(grep -v "^output = " a/calibrated.toml) <(grep -v "^output = " b/calibrated.toml) ||
    fail "calibrated.toml differs" ;;
hot) same curves.csv cracks.csv tables34.csv ;;
heat) same heating.csv heating_cracks.csv; summary_equal ;;
esac
echo "lab_restart.sh $case_: the restarted run equals the uninterrupted one"
