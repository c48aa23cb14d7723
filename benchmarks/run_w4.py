#!/usr/bin/env python3
"""W4 cutting benchmark (benchmarks/README.md): the main job's cut, its throughput at
1 and 2 ranks and its phase breakdown, with the cutter meshes' share of the step (the Walls
phase: every ball-wall contact, the two cutter meshes and the block's six planes) against the
aim of under 10 %.

The workload is the embedded main job (examples/cut_small.toml: two 17-inch cutters on a
170 x 140 x 75 mm block of 6,880 bonded balls) or --config FILE. One preparation run on the
largest rank count makes the block and stops at the first checkpoint inside the cut (simulated
time --checkpoint-time, default 0.1 s: the cutters ~50 mm into the block, in full contact); each
timed run copies that folder and continues the cut from the checkpoint to its end
(`--restart`), interleaving rank counts and repeats. Its timing table (timing.txt, the part of the
cut since the restart) gives the loop time, the steps, the particle-steps per second and the
share of every phase; GNU time gives each rank's peak RSS. Medians over the repeats; the
2-rank efficiency is rate(2) / (2 rate(1)).

    python3 benchmarks/run_w4.py                       # 5 repeats at 1 and 2 ranks (~40 min here)
    python3 benchmarks/run_w4.py --repeats 1 --ranks 2 # smoke test

Standard library only; builds nothing (expects build/rockdem). Never part of the test suite.
"""
import argparse
import datetime
import json
import re
import shutil
import sys
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
import run_w1 as w1  # noqa: E402  (run helpers, GNU time, machine info, results files)

FLOAT = w1.FLOAT
PHASES = ("Neigh", "Contact+Bond", "Walls", "Heat", "Integrate", "Comm", "Control", "Output", "Other")


def parse_timing(text):
    """Loop time, steps, particles, rate and %total per phase from a timing.txt table."""
    m = re.search(rf"Loop time ({FLOAT}) s on (\d+) ranks for (\d+) steps with (\d+) particles", text)
    if not m:
        return None
    r = {"loop_s": float(m.group(1)), "steps": int(m.group(3)), "particles": int(m.group(4))}
    r["mpsteps_s"] = r["particles"] * r["steps"] / r["loop_s"] / 1e6
    for line in text.splitlines():
        cells = [c.strip() for c in line.split("|")]
        if len(cells) == 6 and cells[0] in PHASES:
            r[f"pct_{cells[0]}"] = float(cells[5])
    return r


def prepare(a, work, ranks):
    prep = work / "prep"
    if prep.exists():
        shutil.rmtree(prep)
    cmd = w1.mpiexec(ranks) + [str(a.rockdem), "run"] + ([str(a.config)] if a.config else []) + [
        "-o", str(prep), "--set", f"checkpoint.every_seconds_simulated={a.checkpoint_time}",
        "--set", "checkpoint.stop_after_writes=1"]
    w1.log(f"W4: preparing the block and the cut to t = {a.checkpoint_time} s on {ranks} ranks")
    rc, out, wall, _ = w1.run_cmd(cmd, work, a.timeout, work / "prep.log")
    if rc != 75:
        sys.exit(f"W4: the preparation run ended with exit code {rc}, not 75 (stopped at its checkpoint); see {work / 'prep.log'}")
    cks = sorted((prep / "checkpoints").glob("checkpoint_*.h5"))
    if not cks:
        sys.exit("W4: no checkpoint written by the preparation run")
    w1.log(f"W4: checkpoint {cks[-1].name} after {wall:.0f} s")
    return prep, cks[-1].name


def one_run(a, work, prep, ck, ranks, rep, ncpu):
    run_dir = work / f"r{rep}_n{ranks}"
    if run_dir.exists():
        shutil.rmtree(run_dir)
    shutil.copytree(prep, run_dir)
    cmd = [str(a.rockdem), "run"] + ([str(a.config)] if a.config else []) + [
        "-o", str(run_dir), "--restart", str(run_dir / "checkpoints" / ck)]
    res = {"ranks": ranks, "rep": rep}
    w1.timed_run(res, cmd, work / f"t{rep}_n{ranks}", ranks, a.timeout, ncpu,
                 lambda out: parse_timing((run_dir / "timing.txt").read_text()) if (run_dir / "timing.txt").exists() else None)
    if res.get("ok"):
        s = json.loads((run_dir / "summary.json").read_text())
        res["mnf_kN"] = [c["mean_normal_force_N"] / 1e3 for c in s["per_cutter"]]
    shutil.rmtree(run_dir, ignore_errors=True)
    return res


def markdown(meta, rows, eff):
    out = [f"# W4 cutting benchmark ({meta['date']}, {meta['machine']})", "",
           f"Workload: {meta['workload']}; {meta['particles']} particles; the cut from its checkpoint at "
           f"t = {meta['checkpoint_time']} s to its end; {meta['repeats']} repeats, rank counts interleaved; medians.", "",
           "| ranks | runs | steps | loop (s) | M p-steps/s | per core | Walls % | Contact+Bond % | Comm % | Integrate % | Neigh % | Control % | Output % | peak RSS per rank (MB) |",
           "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        out.append(f"| {r['ranks']} | {r['runs']} | {r['steps']} | {r['loop_s']:.4g} | {r['mpsteps_s']:.4g} | "
                   f"{r['mpsteps_s'] / r['ranks']:.4g} | {r['pct_Walls']:.3g} | {r['pct_Contact+Bond']:.3g} | "
                   f"{r['pct_Comm']:.3g} | {r['pct_Integrate']:.3g} | {r['pct_Neigh']:.3g} | {r['pct_Control']:.3g} | "
                   f"{r['pct_Output']:.3g} | {r['rss_mb']:.4g} |")
    out.append("")
    if eff is not None:
        out.append(f"2-rank efficiency rate(2) / (2 rate(1)): {eff:.3f}.")
    walls = max(r["pct_Walls"] for r in rows)
    out.append(f"Mesh contact (the Walls phase, all ball-wall contacts): at most {walls:.3g} % of the step "
               f"({'within' if walls < 10 else 'ABOVE'} the 10 % aim).")
    return "\n".join(out) + "\n"


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--ranks", default="1,2")
    ap.add_argument("--config", type=Path, default=None, help="a cutting configuration (default: the embedded main job)")
    ap.add_argument("--checkpoint-time", type=float, default=0.1, help="simulated time of the checkpoint the runs start from [s]")
    ap.add_argument("--rockdem", type=Path, default=w1.ROCKDEM)
    ap.add_argument("--work", type=Path, default=HERE / "out" / "w4")
    ap.add_argument("--results", type=Path, default=HERE / "results")
    ap.add_argument("--timeout", type=float, default=3600)
    a = ap.parse_args()
    ranks_list = [int(x) for x in a.ranks.split(",")]
    a.work.mkdir(parents=True, exist_ok=True)
    snap = a.work / "rockdem"  # the build folder may be rebuilt meanwhile
    shutil.copy2(a.rockdem, snap)
    if (a.rockdem.parent / "share").exists():
        shutil.copytree(a.rockdem.parent / "share", a.work / "share", dirs_exist_ok=True)
    a.rockdem = snap
    if a.config:
        a.config = a.config.resolve()
    t0 = time.time()
    ncpu = w1.os.cpu_count() or 1
    prep, ck = prepare(a, a.work, max(ranks_list))
    runs = []
    for rep in range(a.repeats):
        for n in ranks_list:
            r = one_run(a, a.work, prep, ck, n, rep, ncpu)
            w1.log(f"W4 rep {rep} ranks {n}: " + (f"{r['mpsteps_s']:.4g} M p-steps/s, Walls {r['pct_Walls']:.3g} %, "
                                                  f"MNF {[round(x, 1) for x in r['mnf_kN']]} kN" if r.get("ok") else f"FAILED rc {r.get('rc')}"))
            runs.append(r)
    rows = []
    for n in ranks_list:
        ok = [r for r in runs if r["ranks"] == n and r.get("ok")]
        if not ok:
            continue
        row = {"ranks": n, "runs": len(ok), "steps": ok[0]["steps"], "particles": ok[0]["particles"]}
        for k in ["loop_s", "mpsteps_s"] + [f"pct_{p}" for p in PHASES]:
            row[k] = w1.med([r.get(k) for r in ok])
        row["rss_mb"] = w1.med([max(r.get("rss_kb", [0])) / 1024 for r in ok])
        rows.append(row)
    if not rows:
        sys.exit("W4: no successful run")
    by = {r["ranks"]: r for r in rows}
    eff = by[2]["mpsteps_s"] / (2 * by[1]["mpsteps_s"]) if 1 in by and 2 in by else None
    now = datetime.datetime.now()
    meta = {"date": now.strftime("%Y-%m-%d %H:%M"), "machine": w1.machine_info().get("cpu", "?"),
            "workload": str(a.config) if a.config else "embedded main job (examples/cut_small.toml)",
            "particles": rows[0]["particles"], "checkpoint_time": a.checkpoint_time, "repeats": a.repeats,
            "ranks": ranks_list, "elapsed_s": round(time.time() - t0)}
    md = markdown(meta, rows, eff)
    print(md)
    w1.write_results(a.results, f"w4_{now.strftime('%Y%m%d_%H%M')}", "w4_latest.md",
                     {"meta": meta, "runs": runs, "summary": rows, "efficiency_2_ranks": eff}, md)


if __name__ == "__main__":
    main()
