#!/usr/bin/env python3
"""Plot a `heat` run: heating.png in its folder (temperatures over time; contacts, largest
contact force and broken bonds against the mean temperature, the study's Fig. 10 quantities).

Usage: plot_heating.py OUTDIR   (reads OUTDIR/heating.csv; needs matplotlib)
"""
import csv
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main(out: Path) -> None:
    rows = list(csv.DictReader(open(out / "heating.csv")))
    col = lambda k: [float(r[k]) for r in rows]  # noqa: E731
    th = [t / 3600 for t in col("time")]
    c = lambda k: [v - 273.15 for v in col(k)]  # noqa: E731
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(11, 4.5))
    ax1.plot(th, c("wall_T"), "k-", label="walls")
    ax1.plot(th, c("T_max"), label="max")
    ax1.plot(th, c("T_mean"), label="mean (with pipe-less particles)")
    ax1.set_xlabel("heating time (h)")
    ax1.set_ylabel("temperature (C)")
    ax1.legend()
    ax1.grid(alpha=0.3)
    tm = c("T_mean")
    ax2.plot(tm, col("max_contact_force"), "r-", label="largest contact force (N)")
    ax2.plot(tm, col("mean_contact_force"), "r:", label="mean contact force (N)")
    ax2.set_xlabel("mean temperature (C)")
    ax2.set_ylabel("contact force (N)")
    ax2.grid(alpha=0.3)
    ax3 = ax2.twinx()
    ax3.plot(tm, col("contacts"), "b-", label="contacts")
    ax3.plot(tm, [a + b for a, b in zip(col("broken_tension"), col("broken_shear"))], "g--", label="broken bonds")
    ax3.set_ylabel("count")
    h1, l1 = ax2.get_legend_handles_labels()
    h2, l2 = ax3.get_legend_handles_labels()
    ax2.legend(h1 + h2, l1 + l2, loc="upper left", fontsize=8)
    fig.suptitle(f"rockdem heating: {out.name}")
    fig.tight_layout()
    fig.savefig(out / "heating.png", dpi=120)


if __name__ == "__main__":
    main(Path(sys.argv[1]))
