#!/usr/bin/env python3
"""Plot the contact-force fabric of a run (like Pan et al. 2024, Figs. 16-17): fabric.png in its
folder, one rose diagram per coordinate plane (xz along the track, yz across it, xy the
horizontal). Each bin's radius is its weight sum f |n_p|^2 (core/contact_fabric.hpp), shown at
its angle and the opposite one (a contact normal has no sign).

Usage: plot_fabric.py OUTDIR   (reads OUTDIR/fabric.csv and OUTDIR/summary.json; needs matplotlib)
"""
import csv
import json
import math
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

PLANES = [("xz: along the track", "x", "z"), ("yz: across the track", "y", "z"), ("xy: horizontal", "x", "y")]


def main(out: Path) -> None:
    rows = list(csv.DictReader(open(out / "fabric.csv")))
    s = json.load(open(out / "summary.json"))
    fab = s["fabric"]
    fig, axes = plt.subplots(1, 3, figsize=(14, 5), subplot_kw={"projection": "polar"})
    for p, (ax, (name, a, b)) in enumerate(zip(axes, PLANES)):
        bins = [r for r in rows if int(float(r["plane"])) == p]
        width = math.radians(float(bins[0]["angle_to_deg"]) - float(bins[0]["angle_from_deg"]))
        for r in bins:
            theta = math.radians(float(r["angle_from_deg"])) + width / 2
            wgt = float(r["weight_N"]) / 1e3
            ax.bar([theta, theta + math.pi], [wgt, wgt], width=width, color="tab:orange", edgecolor="k", lw=0.4)
        ax.set_title(f"{name} (0 deg = +{a}, 90 deg = +{b})", fontsize=10)
    t = s.get("tip_temperature_C")
    p1, p2, p3 = fab["principal"]
    fig.suptitle(f"contact-force fabric after the cut ({fab['compressive_contacts']} compressive contacts, "
                 f"principal {p1:.3f} / {p2:.3f} / {p3:.3f}); " + (f"tip {t:.0f} C" if t is not None else "no heat"))
    fig.tight_layout()
    fig.savefig(out / "fabric.png", dpi=110)


if __name__ == "__main__":
    main(Path(sys.argv[1]))
