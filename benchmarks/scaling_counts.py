#!/usr/bin/env python3
"""Halo and load-balance figures at 1-16 ranks for a weak-scaling model.

Runs the W1 workload (scenario granular_bench) for a few steps at each rank count
(oversubscribed on a small machine: these are counts, not speeds) and reads the halo
statistics rockdem writes to bench.json: owned and ghost particles per rank, bytes
exchanged per step (forward positions/velocities + reverse forces), neighbour ranks, and
the owned-count imbalance max/avg after METIS.

    python3 benchmarks/scaling_counts.py [--packing PATH] [--ranks 1,2,4,8,16] [--steps 20]

Writes benchmarks/results/scaling_counts.md and .json. The packing defaults to the one
run_w1.py caches (benchmarks/out/w1_cache/pack_*/packing.txt).
"""
import argparse
import glob
import json
import math
import os
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--packing", default=None)
    ap.add_argument("--ranks", default="1,2,4,8,16")
    ap.add_argument("--steps", type=int, default=20)
    ap.add_argument("--size", type=float, default=None, help="box side [m] of the packing (read from its cache.json if absent)")
    a = ap.parse_args()
    packing = a.packing
    if packing is None:
        found = sorted(glob.glob(str(ROOT / "benchmarks/out/w1_cache/pack_*/packing.txt")))
        if not found:
            print("no cached packing: run benchmarks/run_w1.py first or pass --packing", file=sys.stderr)
            return 2
        packing = found[-1]
    side = a.size
    if side is None:
        meta = Path(packing).parent / "resolved.toml"
        side = 0.0595
        if meta.exists():
            for line in meta.read_text().splitlines():
                if line.strip().startswith("size"):
                    side = float(line.split("[")[1].split(",")[0])
    rows = []
    for np_ in [int(x) for x in a.ranks.split(",")]:
        out = ROOT / f"benchmarks/out/scaling/np{np_}"
        cmd = ["mpiexec", "-n", str(np_), "--oversubscribe", "--allow-run-as-root", str(ROOT / "build/rockdem"), "run",
               str(ROOT / "benchmarks/w1_bench.toml"), "-q", "-o", str(out), "--set", f"bench.packing={packing}",
               "--set", f"bench.steps={a.steps}", "--set", f"specimen.size=[{side},{side},{side}]"]
        subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
        d = json.load(open(out / "bench.json"))
        rows.append(d)
        print(f"np {np_:>3}: owned max/avg {d['owned']['max'] / d['owned']['avg']:.3f}  ghosts/rank avg {d['ghosts']['avg']:.0f} "
              f"max {d['ghosts']['max']:.0f}  bytes/step/rank avg {d['bytes_per_step']['avg']:.0f}  "
              f"neighbours avg {d['neighbor_ranks']['avg']:.1f}")
    # Surface-to-volume model: ghosts per rank ~ c (N/P)^(2/3); fit c over P > 1.
    pts = [(r["particles"] / r["ranks"], r["ghosts"]["avg"]) for r in rows if r["ranks"] > 1]
    c = sum(g / n ** (2 / 3) for n, g in pts) / len(pts) if pts else float("nan")
    bpg = sum(r["bytes_per_step"]["avg"] / max(r["ghosts"]["avg"], 1) for r in rows if r["ranks"] > 1) / max(len(pts), 1)
    lines = ["| ranks | particles/rank (avg) | owned max/avg | ghosts/rank avg | ghosts/rank max | ghost/owned | "
             "bytes/step/rank avg | max | neighbour ranks avg | max |", "|" + "---|" * 10]
    for r in rows:
        lines.append(f"| {r['ranks']} | {r['owned']['avg']:.0f} | {r['owned']['max'] / r['owned']['avg']:.3f} | "
                     f"{r['ghosts']['avg']:.0f} | {r['ghosts']['max']:.0f} | {r['ghosts']['avg'] / r['owned']['avg']:.3f} | "
                     f"{r['bytes_per_step']['avg']:.0f} | {r['bytes_per_step']['max']:.0f} | "
                     f"{r['neighbor_ranks']['avg']:.1f} | {r['neighbor_ranks']['max']:.0f} |")
    model = (f"\nModel fitted over P > 1: ghosts per rank = {c:.2f} (N/P)^(2/3), {bpg:.0f} bytes per ghost per step. "
             f"For a weak-scaling run at n particles per rank the halo traffic per rank per step is then about "
             f"{bpg:.0f} x {c:.2f} n^(2/3) bytes, independent of P once every rank has interior neighbours on all sides; "
             f"e.g. n = 100k: {bpg * c * 1e5 ** (2 / 3) / 1e6:.2f} MB per step per rank.\n")
    text = "\n".join(lines) + "\n" + model
    print(text)
    res = ROOT / "benchmarks/results"
    res.mkdir(parents=True, exist_ok=True)
    (res / "scaling_counts.md").write_text(f"Packing: {packing} ({rows[0]['particles']} particles), {a.steps} steps per run, "
                                           f"oversubscribed on {os.cpu_count()} cores (counts, not speed).\n\n" + text)
    (res / "scaling_counts.json").write_text(json.dumps({"packing": packing, "rows": rows, "ghost_coeff": c,
                                                         "bytes_per_ghost": bpg}, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
