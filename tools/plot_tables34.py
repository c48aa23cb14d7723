#!/usr/bin/env python3
"""Plot a `hot_compression` run: tables34.png in its folder, UCS (the study's Table 4) and
friction angle (Table 3) against the test temperature, rockdem beside the lab values and the
PFC3D values of Pan et al. (2024).

Usage: plot_tables34.py OUTDIR   (reads OUTDIR/tables34.csv; needs matplotlib)
"""
import csv
import math
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

SERIES = (("lab", "ks-", "lab (Pan et al. 2024)"), ("pan2024", "b^--", "PFC3D (Pan et al. 2024)"),
          ("", "ro-", "rockdem"))


def main(out: Path) -> None:
    rows = list(csv.DictReader(open(out / "tables34.csv")))
    t = [float(r["T_C"]) for r in rows]
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.5))
    for ax, qty, label in ((axes[0], "ucs", "UCS (MPa)"), (axes[1], "phi", "friction angle (deg)")):
        for suffix, style, name in SERIES:
            col = f"{qty}_{suffix}" if suffix else qty
            pts = [(x, float(r[col])) for x, r in zip(t, rows) if not math.isnan(float(r[col]))]
            if pts:
                ax.plot(*zip(*pts), style, label=name)
        ax.set_xlabel("temperature (C)")
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
        ax.legend()
    tested = rows[0]["tested"] if rows else "hot"
    how = "tested hot" if tested == "hot" else "tested after cooling"
    axes[0].set_title(f"Table 4: UCS ({how})")
    axes[1].set_title(f"Table 3: friction angle ({how})")
    fig.tight_layout()
    fig.savefig(out / "tables34.png", dpi=120)


if __name__ == "__main__":
    main(Path(sys.argv[1]))
