#!/usr/bin/env python3
"""Plot a `cutting` run's cracks in a section across the tracks (like Pan et al. 2024, Fig. 15):
crack_section.png in its folder. Every bond broken during the cut whose break point lies in
the section's band along the tracks (summary.json crack_section.x_band_m), at its lateral
position and depth below the surface, by mode; the cutter tips at their penetration; the
deepest break of each strip as a line.

Usage: plot_cut_section.py OUTDIR   (reads OUTDIR/cracks.csv and OUTDIR/summary.json; needs matplotlib)
"""
import csv
import json
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.patches import Rectangle  # noqa: E402


def main(out: Path) -> None:
    s = json.load(open(out / "summary.json"))
    sec = s["crack_section"]
    x0, x1 = sec["x_band_m"]
    surface = sec["surface_m"]
    t0 = s["cut_start_time_s"]
    pts = {1: ([], []), 2: ([], [])}
    for r in csv.DictReader(open(out / "cracks.csv")):
        if float(r["time"]) < t0 or not x0 <= float(r["x"]) <= x1:
            continue
        m = int(round(float(r["mode"])))
        pts[m][0].append(float(r["y"]) * 1e3)
        pts[m][1].append((surface - float(r["z"])) * 1e3)
    fig, ax = plt.subplots(figsize=(9, 5))
    ax.scatter(*pts[1], s=6, c="tab:blue", label=f"tension ({len(pts[1][0])})")
    ax.scatter(*pts[2], s=6, c="tab:red", label=f"shear ({len(pts[2][0])})")
    ys = [y * 1e3 for y in sec["strip_y_m"]]
    ax.step(ys, [d * 1e3 for d in sec["strip_deepest_m"]], where="mid", color="0.3", lw=1, label="deepest break per strip")
    p = s["penetration_m"] * 1e3
    w = s.get("cutter_tip_width_m", 0.02) * 1e3
    for k, c in enumerate(s["per_cutter"]):
        y = c["y_m"] * 1e3
        ax.add_patch(Rectangle((y - w / 2, 0), w, p, color="0.6", alpha=0.6, label="cutter tip" if k == 0 else None))
    ax.axhline(0, color="k", lw=0.8)
    ax.set_ylim(bottom=max([3 * p] + [d * 1e3 * 1.1 for d in sec["strip_deepest_m"]]), top=-0.1 * p)
    ax.set_xlabel("across the tracks y (mm)")
    ax.set_ylabel("depth below the surface (mm)")
    ax.set_aspect("equal", adjustable="datalim")
    t = s["tip_temperature_C"]
    ax.set_title(f"bonds broken in the cut, x from {x0 * 1e3:.0f} to {x1 * 1e3:.0f} mm; "
                 + (f"tip {t:.0f} C ({s['heating']})" if t is not None else "no heat"))
    ax.legend(fontsize=8, loc="lower right")
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(out / "crack_section.png", dpi=120)


if __name__ == "__main__":
    main(Path(sys.argv[1]))
