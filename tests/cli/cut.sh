#!/usr/bin/env bash
# cut.sh CASE ROCKDEM MPIEXEC OUTDIR SOURCE_DIR [MPIEXEC_FLAGS...]: the `cutting` scenario end to
# end on the tiny cut of tests/cli/cut_tiny.toml (~280 balls, one 40 mm disc, seconds).
#   ranks       - 1 and 2 ranks: exit 0, summary.json, forces.csv, cracks.csv, the snapshots and
#                 the cutter's .pvd, a positive mean normal force (MNF) over the steady window;
#                 then the same with bonds that cannot break, whose MNF must agree on 1 and 2
#                 ranks within 10 %; the crack section's counts and deepest break as counted here
#                 from cracks.csv, and fabric.csv. The genesis on 2 ranks sums in another order, so its block is
#                 another realisation (a few bonds differ) and the MNF differs by about the seed
#                 scatter. Measured on the elastic block (p = 2 mm): seeds 1-5 on 1 rank give
#                 12.9-16.5 kN (sd 9.0 % of the mean), 1 vs 2 ranks differ by +3.6, +1.0, +2.1 and
#                 -2.8 % (seeds 1-4). On the breakable block, which the cut shatters, the scatter is
#                 too wide for a check (seeds 1-5: 273-459 N, sd 21 %; 1 vs 2 ranks +5.1, -0.3, -5.5
#                 and +58 %), so its difference is printed only.
#   penetration - 1 rank, bonds made unbreakable (the tiny block of weak bonds is shattered by
#                 the first centimetres of any cut, and its force then says nothing): the MNF at
#                 2 mm penetration exceeds 1.5 x the MNF at 1 mm (measured: 3.07x for seed 1,
#                 3.08x for seed 2).
#   force       - 1 rank, force control (a servo on F_N, target 300 N): the MNF over the steady
#                 window within 10 % of the target (measured: 306.5 N, sd 97 N over 1,787 samples)
#                 at a mean penetration between 0 and the block's height (measured 1.6 mm).
#   restart     - 1 rank: a cut stopped by SIGTERM in the middle of the cut (exit 75; `rockdem
#                 info` names the stage in progress, the checkpoint's cutter rolls at its speed and
#                 spin) and continued with --restart latest gives forces.csv, cracks.csv, the
#                 snapshot indexes and every summary number (all but the wall times) bit for bit
#                 as a run never stopped. Checkpoints take part in the trajectory (each makes the
#                 run rebuild its neighbour lists on the next step), so that run writes its
#                 periodic checkpoints at the stop's step N (checkpoint.every_steps = N), and so
#                 does the continuation. Before it, a restart with another penetration is refused
#                 (exit 2). Then the wall-time budget stops a run with exit code 75 too.
#   zone        - 1 rank, reading (c): a 600 C tip as a heated zone held for t_h = 20 s
#                 (L = 2 sqrt(kappa t_h) = 4.4 mm) before the cut. The zone heats balls (some,
#                 not all: L is a few balls' depth), none beyond the tip nor below the rock's
#                 25 C; the cutters conduct nothing during the cut; the cut runs to its end.
#   dwell       - 1 rank, reading (b): the 600 C cutter rests on the rock for 20 s before the cut,
#                 conduction only: the heat its wall pipes gave equals the rise of the rock's heat
#                 content sum M c_v T (to 1e-9: explicit updates, the internal pipes cancel in
#                 pairs), some balls are heated, none beyond the tip, all within 0.4 block lengths
#                 of the resting cutter's centre; the cut then runs with the cutter conducting.
#   restart_stages - 2 ranks, a quick genesis and a short cut, a checkpoint every 500 steps: a
#                 run stopped (checkpoint.stop_after_writes, exit 75) inside each stage in turn,
#                 the genesis, the relaxation after bonding, the settling with the top open and the
#                 cut, and restarted each time with --restart latest, ends bit for bit as the run
#                 never stopped with the same checkpoints.
#   restart_ranks - a cut of the block whose bonds cannot break, on 2 ranks, continued on 1 rank
#                 from its first checkpoint inside the cut (before the steady window): it finishes
#                 and its MNF agrees with the 2-rank run's within 1 %. From the same state the two
#                 rank counts part at round-off only: measured (seeds 1-4) +0.02, +0.01, +0.08 and -0.002 %, against
#                 -3.5, -2.2, -1.9 and +2.1 % between whole runs on 1 and 2 ranks (whose geneses differ, see
#                 ranks), so 1 % tells a continuation from another realisation.
set -u
case_=$1; rockdem=$2; mpiexec=$3; out=$4; src=$5; shift 5
flags=("$@")
cfg=$src/tests/cli/cut_tiny.toml
fail() { echo "cut.sh $case_: $*"; exit 1; }
mnf() { python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['per_cutter'][0]['mean_normal_force_N'])" "$1"; }
stage_of() { "$rockdem" info --no-verify "$1" | sed -n 's/^  stage in progress: \([a-z0-9]*\);.*/\1/p'; }
# The CSV files and snapshot indexes of folders $1 and $2 identical, and every summary.json number
# but the wall times.
same_run() {
  for f in forces.csv cracks.csv timeseries.csv cut.md snapshots/cut.xdmf snapshots/cutter0.pvd; do
    cmp "$1/$f" "$2/$f" || fail "$f differs between $1 and $2"
  done
  python3 - "$1/summary.json" "$2/summary.json" <<'PY' || fail "summary.json differs between $1 and $2"
import json, sys
a, b = (json.load(open(f)) for f in sys.argv[1:])
bad = [k for k in a if k not in ("genesis_seconds", "cut_seconds") and a[k] != b.get(k)]
print(f"summary.json: {len(a) - 2} entries identical" if not bad else f"differ: {bad}")
sys.exit(1 if bad or set(a) != set(b) else 0)
PY
}
rm -rf "$out/cut_$case_"
mkdir -p "$out/cut_$case_"
o=$out/cut_$case_
case "$case_" in
ranks)
  strong=(--set bond.tensile_strength=1e11 --set bond.cohesion=1e11)
  for n in 1 2; do
    for b in weak strong; do
      extra=(); [ $b = strong ] && extra=("${strong[@]}")
      "$mpiexec" -n $n "${flags[@]}" "$rockdem" run "$cfg" "${extra[@]}" -o "$o/${b}_np$n" > "$o/${b}_np$n.log" 2>&1 ||
        { rc=$?; cat "$o/${b}_np$n.log"; fail "$b, $n rank(s): exit code $rc"; }
    done
  done
  grep -A4 "steady window" "$o/weak_np1.log"
  for d in weak_np1 weak_np2; do
    for f in summary.json forces.csv cracks.csv fabric.csv timing.txt snapshots/cut.xdmf snapshots/cutter0.pvd; do
      [ -s "$o/$d/$f" ] || fail "$d: $f missing"
    done
  done
  python3 - "$o" <<'PY' || fail "MNF, crack section or fabric"
import csv, json, sys
def load(name):
    return json.load(open(f"{sys.argv[1]}/{name}/summary.json"))
ok = True
for b, tol in (("weak", None), ("strong", 0.10)):
    one, two = load(f"{b}_np1"), load(f"{b}_np2")
    m1, m2 = (s["per_cutter"][0]["mean_normal_force_N"] for s in (one, two))
    print(f"{b} bonds: MNF 1 rank {m1:.4g} N ({one['per_cutter'][0]['samples']} samples), 2 ranks {m2:.4g} N: "
          f"{100 * (m2 - m1) / m1:+.1f} %{'' if tol is None else f' (tolerance {100 * tol:.0f} %)'}; "
          f"particles {one['particles']} / {two['particles']}, bonds {one['bonds_installed']} / {two['bonds_installed']}")
    ok = ok and m1 > 0 and m2 > 0 and one["particles"] == two["particles"]
    ok = ok and one["per_cutter"][0]["samples"] > 100 and one["csm"]["normal_force_N"] > 0
    if tol is not None:
        ok = ok and abs(m2 - m1) <= tol * m1
# The crack section against a count of cracks.csv made here, and the fabric's trace.
for name in ("weak_np1", "weak_np2"):
    s = load(name)
    sec, fab = s["crack_section"], s["fabric"]
    x0, x1 = sec["x_band_m"]
    rows = [r for r in csv.DictReader(open(f"{sys.argv[1]}/{name}/cracks.csv"))
            if float(r["time"]) >= s["cut_start_time_s"] and x0 <= float(r["x"]) <= x1]
    deepest = max([0.0] + [sec["surface_m"] - float(r["z"]) for r in rows])
    print(f"{name}: {len(rows)} breaks in the section (strips: {sum(sec['strip_breaks'])}), deepest "
          f"{deepest * 1e3:.3f} mm (strips: {max(sec['strip_deepest_m']) * 1e3:.3f}); fabric of "
          f"{fab['compressive_contacts']} contacts, principal {fab['principal']}")
    ok = ok and len(rows) > 0 and sum(sec["strip_breaks"]) == len(rows)
    ok = ok and abs(max(sec["strip_deepest_m"]) - deepest) < 1e-8
    ok = ok and sec["cutters"][0]["breaks"] <= len(rows) and sec["cutters"][0]["max_depth_m"] <= deepest + 1e-8
    ok = ok and fab["compressive_contacts"] > 0 and abs(sum(fab["principal"]) - 1.0) < 1e-9
sys.exit(0 if ok else 1)
PY
  ;;
penetration)
  strong=(--set bond.tensile_strength=1e11 --set bond.cohesion=1e11)
  for p in 1 2; do
    "$rockdem" run "$cfg" "${strong[@]}" --set cut.penetration=${p}e-3 -o "$o/p$p" > "$o/p$p.log" 2>&1 ||
      { rc=$?; cat "$o/p$p.log"; fail "p = $p mm: exit code $rc"; }
  done
  python3 - "$(mnf "$o/p1/summary.json")" "$(mnf "$o/p2/summary.json")" <<'PY' || fail "the force does not grow with penetration"
import sys
f1, f2 = float(sys.argv[1]), float(sys.argv[2])
print(f"MNF at 1 mm {f1:.4g} N, at 2 mm {f2:.4g} N: {f2 / f1:.2f}x")
sys.exit(0 if f1 > 0 and f2 > 1.5 * f1 else 1)
PY
  ;;
force)
  "$rockdem" run "$cfg" --set 'cut.control="force"' --set cut.normal_force=300 --set cut.penetration=1e-3 \
    --set cut.force_servo_vmax=0.2 -o "$o/force" > "$o/force.log" 2>&1 ||
    { rc=$?; cat "$o/force.log"; fail "exit code $rc"; }
  python3 - "$o/force/summary.json" <<'PY' || fail "the servo misses its target"
import json, sys
c = json.load(open(sys.argv[1]))["per_cutter"][0]
m, p = c["mean_normal_force_N"], c["mean_penetration_m"]
print(f"force control, target 300 N: MNF {m:.4g} N (sd {c['normal']['sd_N']:.3g} N, {c['samples']} samples), mean penetration {p * 1e3:.3g} mm")
sys.exit(0 if abs(m - 300) <= 30 and 0 < p < 0.015 else 1)
PY
  ;;
zone)
  "$rockdem" run "$cfg" --set cutter.temperature_C=600 --set 'cut.heating="zone"' --set cut.zone_time=20 \
    -o "$o/zone" > "$o/zone.log" 2>&1 || { rc=$?; cat "$o/zone.log"; fail "exit code $rc"; }
  python3 - "$o/zone/summary.json" <<'PY' || fail "the heated zone"
import json, sys
s = json.load(open(sys.argv[1]))
z = s["heated_zone"]
print(f"heating {s['heating']}: {z['heated_balls']} of {s['particles']} balls heated, T_max {z['T_max_K'] - 273.15:.1f} C, "
      f"mean over them {z['T_mean_heated_K'] - 273.15:.1f} C; MNF {s['per_cutter'][0]['mean_normal_force_N']:.4g} N")
ok = s["heating"] == "zone" and 0 < z["heated_balls"] < s["particles"]
ok = ok and 298.15 < z["T_max_K"] <= 873.15 and z["T_mean_heated_K"] > 299.15
ok = ok and s["touching_temperature_max_C"] is None and s["per_cutter"][0]["samples"] > 100
sys.exit(0 if ok else 1)
PY
  ;;
dwell)
  "$rockdem" run "$cfg" --set cutter.temperature_C=600 --set 'cut.heating="dwell"' --set cut.dwell_time=20 \
    -o "$o/dwell" > "$o/dwell.log" 2>&1 || { rc=$?; cat "$o/dwell.log"; fail "exit code $rc"; }
  python3 - "$o/dwell/summary.json" <<'PY' || fail "the dwell"
import json, sys
s = json.load(open(sys.argv[1]))
d = s["dwell"]
print(f"heating {s['heating']}: {d['touching_balls']} balls touching, {d['thermal_steps']} thermal steps, "
      f"{d['heat_in_J']:.6g} J in, heat content +{d['heat_gain_J']:.6g} J; {d['heated_balls']} of {s['particles']} "
      f"heated, T_max {d['T_max_K'] - 273.15:.1f} C, reach {d['reach_m'] * 1e3:.1f} mm from the cutter's centre at "
      f"travel {d['travel_m'] * 1e3:.1f} mm; MNF {s['per_cutter'][0]['mean_normal_force_N']:.4g} N")
ok = s["heating"] == "dwell" and d["touching_balls"] > 0 and d["heat_in_J"] > 0
ok = ok and abs(d["heat_gain_J"] - d["heat_in_J"]) <= 1e-9 * d["heat_in_J"]  # the heat the walls gave
ok = ok and 0 < d["heated_balls"] < s["particles"] and 299.15 < d["T_max_K"] <= 873.15
ok = ok and d["reach_m"] < 0.4 * s["block_m"][0]  # around the resting cutter, not along the block
ok = ok and s["touching_temperature_max_C"] is not None and s["per_cutter"][0]["samples"] > 100
sys.exit(0 if ok else 1)
PY
  ;;
restart)
  # s: stopped by SIGTERM once the cut has written 1500 rows of forces.csv (of ~4100).
  "$rockdem" run "$cfg" -o "$o/s" > "$o/s.log" 2>&1 &
  pid=$!
  for _ in $(seq 1 1200); do [ -f "$o/s/forces.csv" ] && [ "$(wc -l < "$o/s/forces.csv")" -gt 1500 ] && break; sleep 0.1; done
  kill -TERM $pid
  wait $pid; rc=$?
  [ $rc -eq 75 ] || { cat "$o/s.log"; fail "exit code $rc after SIGTERM, wanted 75"; }
  grep -q "cutting: stopped on SIGTERM at step .* in stage 'cut'" "$o/s.log" || { cat "$o/s.log"; fail "no stop message"; }
  last=$(ls "$o"/s/checkpoints/checkpoint_*.h5 | tail -1)
  n=$(basename "$last" .h5); n=$((10#${n#checkpoint_}))
  "$rockdem" info "$last" > "$o/info.txt" || fail "rockdem info refused $last"
  grep -q "stage in progress: cut; finished: bond, genesis1, settle" "$o/info.txt" ||
    { grep stage "$o/info.txt"; fail "rockdem info does not show the cut in progress"; }
  # The cutter as the checkpoint holds it: rolling at 2 m/s with the spin v / R = 2 / 0.02 rad/s.
  grep -q "cutter0 (mesh, .*velocity (2, 0, 0) m/s angular velocity (0, 100, 0) rad/s" "$o/info.txt" ||
    { grep cutter0 "$o/info.txt"; fail "the checkpoint's cutter does not roll at 2 m/s, 100 rad/s"; }
  echo "stopped inside the cut at step $n"
  # Refused: a physics key changed.
  "$rockdem" run "$cfg" -o "$o/s" --restart latest --set cut.penetration=0.003 > "$o/x.log" 2>&1; rc=$?
  [ $rc -eq 2 ] && grep -q "cut.penetration: 0.002 in the checkpoint, 0.003 now" "$o/x.log" ||
    { cat "$o/x.log"; fail "a changed cut.penetration was not refused (exit $rc)"; }
  # a: never stopped, its checkpoints at N, 2N, ...; s goes on with the same schedule.
  "$rockdem" run "$cfg" -o "$o/a" --set checkpoint.every_steps=$n > "$o/a.log" 2>&1 || { cat "$o/a.log"; fail "run a failed"; }
  "$rockdem" run "$cfg" -o "$o/s" --restart latest --set checkpoint.every_steps=$n > "$o/r.log" 2>&1 ||
    { cat "$o/r.log"; fail "the restart failed"; }
  grep -q "restarting from $last inside stage 'cut' (3 stages finished" "$o/r.log" &&
    grep -q "restored step $n (.*same partition" "$o/r.log" || { cat "$o/r.log"; fail "no restart lines"; }
  same_run "$o/a" "$o/s"
  # The wall-time budget stops a run the same way, wherever it is.
  "$rockdem" run "$cfg" -o "$o/w" --set checkpoint.walltime_minutes=0.02 > "$o/w.log" 2>&1; rc=$?
  [ $rc -eq 75 ] && grep -q "cutting: stopped on the wall-time budget" "$o/w.log" ||
    { cat "$o/w.log"; fail "the wall-time budget: exit code $rc, wanted 75 and the stop message"; }
  ;;
restart_stages)
  # A quick genesis, and the disc's front 5 mm into the block: enough for contacts and forces
  # (what is checked does not depend on the block being at equilibrium).
  short=(--set cut.length=0.012 --set pack.growth_stages=5 --set pack.settle_steps_max=1000
         --set pack.servo_steps_max=4000 --set checkpoint.every_steps=500 --set checkpoint.keep=1000
         --set checkpoint.fsync=false)
  run2() { "$mpiexec" -n 2 "${flags[@]}" "$rockdem" run "$cfg" "${short[@]}" "$@"; }
  run2 -o "$o/a" > "$o/a.log" 2>&1 || { cat "$o/a.log"; fail "run a failed"; }
  mapfile -t cks < <(ls "$o"/a/checkpoints/checkpoint_*.h5)
  steps=(); for f in "${cks[@]}"; do n=$(basename "$f" .h5); steps+=($((10#${n#checkpoint_}))); done
  # The cut began at step0 (its first row is record_every = 10 steps later), after the bonding
  # step, 500 steps of relaxing and 500 of settling: which of a's checkpoints lie in which stage.
  step0=$(($(sed -n 2p "$o/a/forces.csv" | cut -d, -f1) - 10))
  in_stage() {  # in_stage I: the stage of a's checkpoint I
    local k=${steps[$1]}
    if [ "$k" -le $((step0 - 1001)) ]; then echo genesis1; elif [ "$k" -le $((step0 - 500)) ]; then echo bond
    elif [ "$k" -le "$step0" ]; then echo settle; else echo cut; fi
  }
  # B stops at the middle checkpoint of a's genesis, the one of the relaxation, the one of the
  # settling and the middle one of the cut: K = a's checkpoints since the last stop.
  stops=()
  for want in genesis1 bond settle cut; do
    idx=(); for i in "${!steps[@]}"; do [ "$(in_stage "$i")" = "$want" ] && idx+=("$i"); done
    [ ${#idx[@]} -gt 0 ] || fail "run a wrote no checkpoint in stage $want"
    stops+=("${idx[$((${#idx[@]} / 2))]}")
  done
  prev=-1; restart=()
  for i in "${stops[@]}"; do
    want=$(in_stage "$i")
    run2 -o "$o/b" "${restart[@]}" --set checkpoint.stop_after_writes=$((i - prev)) > "$o/b_$want.log" 2>&1; rc=$?
    [ $rc -eq 75 ] || { cat "$o/b_$want.log"; fail "the part stopping in $want: exit code $rc, wanted 75"; }
    c=$(ls "$o"/b/checkpoints/checkpoint_*.h5 | tail -1)
    [ "$(basename "$c")" = "$(basename "${cks[$i]}")" ] && [ "$(stage_of "$c")" = "$want" ] ||
      fail "the part stopped at $c, in stage $(stage_of "$c"), not at ${cks[$i]} in $want"
    echo "stopped in $want at $(basename "$c")"
    prev=$i; restart=(--restart latest)
  done
  run2 -o "$o/b" --restart latest > "$o/b_end.log" 2>&1 || { cat "$o/b_end.log"; fail "the last part failed"; }
  for want in genesis1 bond settle cut; do
    grep -q "restarting from .* inside stage '$want'" "$o"/b_*.log || fail "no restart inside stage $want"
  done
  same_run "$o/a" "$o/b"
  ;;
restart_ranks)
  strong=(--set bond.tensile_strength=1e11 --set bond.cohesion=1e11 --set checkpoint.every_steps=10000
          --set checkpoint.keep=20 --set checkpoint.fsync=false)
  "$mpiexec" -n 2 "${flags[@]}" "$rockdem" run "$cfg" -o "$o/a" "${strong[@]}" > "$o/a.log" 2>&1 ||
    { cat "$o/a.log"; fail "run a failed"; }
  c=""; for f in "$o"/a/checkpoints/checkpoint_*.h5; do [ "$(stage_of "$f")" = cut ] && { c=$f; break; }; done
  [ -n "$c" ] || fail "no checkpoint inside the cut"
  cp -r "$o/a" "$o/b"
  "$rockdem" run "$cfg" -o "$o/b" "${strong[@]}" --restart "$o/b/checkpoints/$(basename "$c")" > "$o/b.log" 2>&1 ||
    { cat "$o/b.log"; fail "the restart on 1 rank failed"; }
  grep -q "written on 2 ranks, now 1, repartitioned with METIS" "$o/b.log" || { cat "$o/b.log"; fail "no repartition"; }
  python3 - "$o/a/summary.json" "$o/b/summary.json" <<'PY' || fail "MNF on 1 rank after the restart"
import json, sys
TOL_RANKS = 0.01
a, b = (json.load(open(f)) for f in sys.argv[1:])
m2, m1 = (s["per_cutter"][0]["mean_normal_force_N"] for s in (a, b))
print(f"MNF on 2 ranks {m2:.5g} N, continued on 1 rank {m1:.5g} N: {100 * (m1 - m2) / m2:+.2f} % (tolerance {100 * TOL_RANKS:.0f} %)")
ok = a["particles"] == b["particles"] and a["bonds_installed"] == b["bonds_installed"] and a["steps"] == b["steps"]
sys.exit(0 if ok and abs(m1 - m2) <= TOL_RANKS * m2 else 1)
PY
  ;;
*) fail "unknown case" ;;
esac
echo "cut.sh $case_: ok"
