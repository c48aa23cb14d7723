#!/usr/bin/env python3
"""Plot the stress-strain curves of a `compression` run: stress_strain.png in its folder.

Usage: plot_compression.py OUTDIR   (reads OUTDIR/curves.csv; needs matplotlib)
"""
import csv
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main(out: Path) -> None:
    rows = list(csv.DictReader(open(out / "curves.csv")))
    tests = sorted({int(float(r["test"])) for r in rows})
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(11, 4.5))
    for t in tests:
        rs = [r for r in rows if int(float(r["test"])) == t]
        s3 = float(rs[0]["sigma3"]) / 1e6
        ea = [100 * float(r["strain_axial"]) for r in rs]
        sa = [float(r["stress_axial"]) / 1e6 for r in rs]
        er = [100 * float(r["strain_radial"]) for r in rs]
        ev = [100 * float(r["strain_volumetric"]) for r in rs]
        cr = [float(r["cracks_tension"]) + float(r["cracks_shear"]) for r in rs]
        label = f"sigma3 = {s3:g} MPa"
        (line,) = ax1.plot(ea, sa, label=label)
        ax1.plot([-x for x in er], sa, "--", color=line.get_color(), lw=0.8)
        ax2.plot(ea, cr, color=line.get_color(), label=label)
        ax2.plot(ea, ev, ":", color=line.get_color(), lw=0.8)
    ax1.set_xlabel("strain (%)  [solid: axial, dashed: -radial]")
    ax1.set_ylabel("axial stress (MPa)")
    ax1.legend()
    ax1.grid(alpha=0.3)
    ax2.set_xlabel("axial strain (%)")
    ax2.set_ylabel("broken bonds  [dotted: volumetric strain %]")
    ax2.grid(alpha=0.3)
    fig.suptitle(f"rockdem compression tests: {out.name}")
    fig.tight_layout()
    fig.savefig(out / "stress_strain.png", dpi=120)


if __name__ == "__main__":
    main(Path(sys.argv[1]))
