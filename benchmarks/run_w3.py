#!/usr/bin/env python3
"""W3 conduction benchmark (benchmarks/README.md): W1 plus heat conduction, rockdem against LIGGGHTS.

Reuses the W1 packing that benchmarks/run_w1.py caches under benchmarks/out/w1_cache/ (makes
it if missing, with run_w1's own code), sets the bottom half (z < side/2) to 600 K and the top
half to 300 K, and times, interleaved, at each rank count:
  rockdem  W1  granular_bench (benchmarks/w1_bench.toml)
  rockdem  W3  the same with bench.conduction = true: thermal-pipe conduction inside every
               step (thermal.couple_every = 1; the temperatures ride on the step's halo
               update and the heat on its force reverse, so there is no extra message)
  LIGGGHTS W1  benchmarks/w1_liggghts.in
  rockdem  W3p W3 in blocks of 100 steps alternately without and with conduction, in one
               process (bench.paired): the cost of conduction on the same state under the same
               machine load, robust to other processes on a shared machine
  LIGGGHTS W3  benchmarks/w3_liggghts.in (fix heat/gran/conduction, overlap contact area)
It reports the median particle-steps/s of the stepping loop, the cost of conduction relative
to mechanics alone, t(W3)/t(W1) - 1 per code (benchmarks/README.md: LIGGGHTS ~1.4x; rockdem's
aim under 3 % of a step), rockdem's Heat phase share from its timing table, rockdem/LIGGGHTS on W3, and
that the mean temperature (heat) is conserved by both (adiabatic walls).

The two codes' conductance laws differ (PFC pipe G = 1/(eta L) against LIGGGHTS's
k sqrt(A_contact)): the same work per contact, not the same temperatures.

    python3 benchmarks/run_w3.py                          # ~100k spheres, ranks 1 and 2, 3 repeats
    python3 benchmarks/run_w3.py --repeats 1 --steps 200 --ranks 1 --tiny   # smoke test (64 spheres)

Standard library only; builds nothing (expects build/rockdem). Never part of the test suite.
"""
import argparse
import datetime
import json
import re
import sys
import os
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
import run_w1 as w1  # noqa: E402  (the W1 driver: packing cache, timed runs, results files, machine info)

W3_LIGGGHTS_IN = HERE / "w3_liggghts.in"
CASES = (("rockdem", "W1"), ("rockdem", "W3"), ("rockdem", "W3p"), ("LIGGGHTS", "W1"), ("LIGGGHTS", "W3"))
FLOAT = w1.FLOAT


def build_cmd(code, wl, pack_dir, side, steps, outdir, rockdem):
    if code == "rockdem":
        cmd = [rockdem, "run", w1.BENCH_TOML, "--set", f"bench.packing={pack_dir / 'packing.txt'}",
               "--set", f"specimen.size=[{side},{side},{side}]", "--set", f"bench.steps={steps}", "-o", outdir]
        if wl in ("W3", "W3p"):
            cmd += ["--set", "bench.conduction=true"]
        if wl == "W3p":
            cmd += ["--set", "bench.paired=true"]
        return cmd
    script = w1.LIGGGHTS_IN if wl == "W1" else W3_LIGGGHTS_IN
    cmd = [w1.LIGGGHTS, "-in", script, "-var", "data", pack_dir / "packing.lammps", "-var", "steps", str(steps),
           "-log", "none"]
    if wl == "W3":
        cmd += ["-var", "zmid", repr(side / 2)]
    return cmd


def parse(code, wl, out, outdir, n, steps):
    r = {}
    if code == "rockdem":
        p = Path(outdir) / "bench.json"
        if not p.exists():
            return None
        j = json.loads(p.read_text())
        r["seconds"], r["rate"] = j["seconds"], j["particle_steps_per_s"]
        for line in out.splitlines():  # the timing table printed by granular_bench: %total per phase
            m = re.match(rf"^([\w+]+)\s*\|\s*({FLOAT})\s*\|\s*({FLOAT})\s*\|\s*({FLOAT})\s*\|\s*({FLOAT})\s*\|\s*({FLOAT})",
                         line)
            if m:
                r[f"phase_{m.group(1)}_pct"] = float(m.group(6))
        m = re.search(rf"W3 heat: (\d+) thermal steps, T mean ({FLOAT}) K.*heat content ({FLOAT}) J, (\d+) pipes", out)
        if m:
            r["thermal_steps"], r["T_mean_end"], r["heat_J"], r["pipes"] = (int(m.group(1)), float(m.group(2)),
                                                                           float(m.group(3)), int(m.group(4)))
        m = re.search(rf"W3 paired: mechanics alone ({FLOAT}) s/step, with conduction ({FLOAT}) s/step.*"
                      rf"conduction costs ({FLOAT}) %", out)
        if m:
            r["paired_off_s"], r["paired_on_s"], r["paired_cost"] = (float(m.group(1)), float(m.group(2)),
                                                                     float(m.group(3)) / 100.0)
        return r
    loops = re.findall(rf"Loop time of ({FLOAT}) on (\d+) procs for (\d+) steps with (\d+) atoms", out)
    timed = [x for x in loops if int(x[2]) == steps]
    if not timed:
        return None
    r["seconds"] = float(timed[-1][0])
    r["atoms_end"] = int(timed[-1][3])
    r["rate"] = n * steps / r["seconds"]
    if wl == "W3":
        rows = re.findall(rf"^\s*(\d+)\s+(\d+)\s+{FLOAT}\s+{FLOAT}\s+{FLOAT}\s+({FLOAT})\s*$", out, re.M)
        first = [x for x in rows if int(x[0]) == 0]
        last = [x for x in rows if int(x[0]) == steps]
        if first and last:
            r["T_mean_start"], r["T_mean_end"] = float(first[-1][2]), float(last[-1][2])
    return r


def one_run(code, wl, ranks, pack_dir, side, n, steps, runs_dir, tag, timeout, ncpu, rockdem):
    outdir = runs_dir / f"w3_{code}_{wl}_r{ranks}_{tag}"
    return w1.timed_run({"code": code, "workload": wl, "ranks": ranks, "tag": tag},
                        build_cmd(code, wl, pack_dir, side, steps, outdir, rockdem), outdir, ranks, timeout, ncpu,
                        lambda out: parse(code, wl, out, outdir, n, steps), cpu_s=True)


med = w1.med


def summarize(results, ranks_list, quiet=0.25):
    rows = []
    for code, wl in CASES:
        for r in ranks_list:
            rs = [x for x in results if x["code"] == code and x["workload"] == wl and x["ranks"] == r and x["ok"]]
            row = {"code": code, "workload": wl, "ranks": r, "runs": len(rs)}
            if rs:
                row["median"] = med([x["rate"] for x in rs])
                row["seconds"] = med([x["seconds"] for x in rs])
                row["per_core"] = row["median"] / r
                row["heat_pct"] = med([x.get("phase_Heat_pct") for x in rs])
                row["T_mean_end"] = med([x.get("T_mean_end") for x in rs])
                row["T_mean_start"] = med([x.get("T_mean_start") for x in rs])
                row["foreign_cpu_share"] = med([x.get("foreign_cpu_share") for x in rs])
                qs = [x for x in rs if x.get("foreign_cpu_share", 1.0) <= quiet]
                row["quiet_runs"] = len(qs)
                row["quiet_median"] = med([x["rate"] for x in qs])
                row["quiet_seconds"] = med([x["seconds"] for x in qs])
                row["cpu_s"] = med([x.get("cpu_s") for x in rs])
                row["paired_cost"] = med([x.get("paired_cost") for x in rs])
            rows.append(row)
    by = {(x["code"], x["workload"], x["ranks"]): x for x in rows}
    costs = []
    for code in ("rockdem", "LIGGGHTS"):
        for r in ranks_list:
            a, b = by.get((code, "W1", r), {}), by.get((code, "W3", r), {})
            pc = by.get((code, "W3p", r), {}).get("paired_cost")
            if a.get("seconds") and b.get("seconds"):
                q = (b["quiet_seconds"] / a["quiet_seconds"] - 1.0) if a.get("quiet_seconds") and b.get("quiet_seconds") else None
                cpu = (b["cpu_s"] / a["cpu_s"] - 1.0) if a.get("cpu_s") and b.get("cpu_s") else None
                costs.append({"code": code, "ranks": r, "conduction_cost": b["seconds"] / a["seconds"] - 1.0,
                              "quiet_conduction_cost": q, "cpu_conduction_cost": cpu, "paired_cost": pc})
    ratios = []
    for wl in ("W1", "W3"):
        for r in ranks_list:
            a, b = by.get(("rockdem", wl, r), {}), by.get(("LIGGGHTS", wl, r), {})
            if a.get("median") and b.get("median"):
                q = a["quiet_median"] / b["quiet_median"] if a.get("quiet_median") and b.get("quiet_median") else None
                ratios.append({"workload": wl, "ranks": r, "ratio": a["median"] / b["median"], "quiet_ratio": q})
    return rows, costs, ratios


def markdown(meta, rows, costs, ratios):
    f = w1.fmt
    L = [f"# W3 conduction benchmark, {meta['date']}\n",
         f"{meta['particles']:,} spheres ({meta['packing']}), bottom half 600 K, top half 300 K, {meta['steps']} steps, "
         f"{meta['repeats']} interleaved repeats, median of the stepping-loop rate. Machine: {meta['machine']['cpu']}, "
         f"{meta['machine']['cores']} cores. Command: `{meta['command']}`\n",
         "| code | workload | ranks | median M p-steps/s | per core | quiet median (runs) | Heat phase % | "
         "mean T at the end (K) | other load |",
         "|---|---|---|---|---|---|---|---|---|"]
    for x in rows:
        if not x["runs"]:
            L.append(f"| {x['code']} | {x['workload']} | {x['ranks']} | failed | | | | | |")
            continue
        qm = x.get("quiet_median")
        L.append(f"| {x['code']} | {x['workload']} | {x['ranks']} | {x['median'] / 1e6:.3f} | {x['per_core'] / 1e6:.3f} | "
                 f"{f(qm / 1e6 if qm else None, '.3f')} ({x.get('quiet_runs', 0)}) | {f(x.get('heat_pct'), '.1f')} | {f(x.get('T_mean_end'), '.6f')} | "
                 f"{f(100 * x['foreign_cpu_share'] if x.get('foreign_cpu_share') is not None else None, '.0f')} % |")
    L.append("")
    if costs:
        pct = lambda v: f(100 * v if v is not None else None, "+.1f") + " %"  # noqa: E731
        L += w1.md_table(["code", "ranks", "cost of conduction t(W3)/t(W1) - 1", "same from quiet runs",
                          "same from CPU time", "paired in one process (W3p)"],
                         [[c["code"], c["ranks"], pct(c["conduction_cost"]), pct(c.get("quiet_conduction_cost")),
                           pct(c.get("cpu_conduction_cost")), pct(c.get("paired_cost"))] for c in costs])
    if ratios:
        L += w1.md_table(["workload", "ranks", "rockdem / LIGGGHTS", "from quiet runs"],
                         [[x["workload"], x["ranks"], f"{x['ratio']:.2f}", f(x.get("quiet_ratio"), ".2f")]
                          for x in ratios])
    L.append("Quiet: only the runs in which other processes used at most 25 % of the machine. "
             "Heat phase %: rockdem's own timing table (pipe powers and temperature update; the heat's reverse "
             "sum rides on the force reverse, counted under Comm). Mean T: the heat content is conserved by both "
             "codes (walls adiabatic), the start being 450 K for an even split. The conductance laws differ (PFC "
             "pipe against LIGGGHTS's overlap-area law): same work per contact, not the same temperatures.\n")
    return "\n".join(L) + "\n"


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--steps", type=int, default=2000)
    ap.add_argument("--ranks", default="1,2")
    ap.add_argument("--small", action="store_true", help="the 50,653-sphere packing")
    ap.add_argument("--tiny", action="store_true", help="the 64-sphere baseline input (smoke test of the script)")
    ap.add_argument("--skip-peers", action="store_true", help="rockdem only")
    ap.add_argument("--pack-ranks", type=int, default=2)
    ap.add_argument("--cache", default=str(HERE / "out" / "w1_cache"))
    ap.add_argument("--results", default=str(HERE / "results"))
    ap.add_argument("--no-write", action="store_true")
    ap.add_argument("--timeout", type=float, default=900)
    ap.add_argument("--wait-idle", type=float, default=30)
    ap.add_argument("--idle-threshold", type=float, default=0.15)
    ap.add_argument("--report", metavar="JSON", help="only re-analyse a results file and rewrite w3_latest.md")
    a = ap.parse_args()
    if a.report:
        j = json.loads(Path(a.report).read_text())
        rows, costs, ratios = summarize(j["runs"], j["meta"]["ranks"])
        j.update(summary=rows, conduction_cost=costs, ratios=ratios)
        return w1.rewrite_report(Path(a.report), j, markdown(j["meta"], rows, costs, ratios),
                                 Path(a.results) / "w3_latest.md", a.no_write, say=False)
    if not w1.ROCKDEM.exists():
        sys.exit(f"{w1.ROCKDEM} not found: build it first")
    cache, sha, rockdem = w1.snapshot_rockdem(a.cache)  # one binary throughout, as run_w1.py
    ranks_list = [int(x) for x in a.ranks.split(",") if x.strip()]
    global CASES
    if a.skip_peers or not Path(w1.LIGGGHTS).exists():
        CASES = tuple(c for c in CASES if c[0] == "rockdem")
    if a.tiny:
        pack_dir, side = w1.make_tiny(cache)
        n = 64
        label = "64-sphere tiny input"
    else:
        side, porosity = w1.SIZES["small" if a.small else "default"]
        pack_dir, pinfo = w1.make_packing(cache, side, porosity, a.pack_ranks, a.timeout)
        n = pinfo["particles"]
        label = f"{side * 1e3:.3f} mm cube, {pack_dir.name}"
    runs_dir = cache / "runs"
    runs_dir.mkdir(exist_ok=True)
    ncpu = os.cpu_count() or 1
    results = []
    t0 = time.time()
    for k, total, rep, r, (code, wl) in w1.interleaved(a.repeats, ranks_list, CASES):
        if a.wait_idle > 0:
            w1.wait_idle(a.wait_idle, a.idle_threshold)
        res = one_run(code, wl, r, pack_dir, side, n, a.steps, runs_dir, f"rep{rep}", a.timeout, ncpu, rockdem)
        res["rep"] = rep
        results.append(res)
        if res["ok"]:
            w1.log(f"[{k}/{total}] {code:8s} {wl} {r} rank(s) rep {rep}: {res['rate'] / 1e6:7.3f} M p-steps/s, "
                   f"{res['seconds']:.3f} s, mean T end {res.get('T_mean_end')}, other load "
                   f"{100 * res.get('foreign_cpu_share', 0):.0f} %")
        else:
            w1.log(f"[{k}/{total}] {code} {wl} {r} rank(s) rep {rep}: FAILED rc {res['rc']}\n{res.get('error', '')}")
    rows, costs, ratios = summarize(results, ranks_list)
    now = datetime.datetime.now()
    meta = {"date": now.strftime("%Y-%m-%d %H:%M"), "particles": n, "steps": a.steps, "repeats": a.repeats,
            "ranks": ranks_list, "packing": label, "command": "python3 benchmarks/run_w3.py " + " ".join(sys.argv[1:]),
            "machine": w1.machine_info(), "rockdem_sha1": sha, "elapsed_s": round(time.time() - t0, 1)}
    md = markdown(meta, rows, costs, ratios)
    print()
    print(md)
    if not a.no_write and not a.tiny:
        w1.write_results(a.results, f"w3_{now.strftime('%Y-%m-%d')}", "w3_latest.md",
                         {"meta": meta, "summary": rows, "conduction_cost": costs, "ratios": ratios, "runs": results},
                         md)
    return 0 if all(x["runs"] for x in rows) else 1


if __name__ == "__main__":
    sys.exit(main())
