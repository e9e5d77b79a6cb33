#!/usr/bin/env python3
"""Figures of thesis chapter 4, experiments 4 and 5, from CSV written by `pbdvr report thesis`.

  fig_ch4_learning.py convergence CONVERGENCE.csv OUT.png
      figure 4.12: total log-likelihood of each cluster per Baum-Welch iteration
      (CSV cluster,iteration,loglik).
  fig_ch4_learning.py paths POINTS.csv CURVES.csv OUT.png [TITLE]
      figures 4.13 / 4.15: demonstration samples (cluster,demo,selected,x,y,z; selected ones
      drawn solid, rejected ones faint) and one NURBS per cluster (cluster,x,y,z).
"""
import csv
import sys
from collections import defaultdict

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def read(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def convergence(src, out):
    series = defaultdict(list)
    for row in read(src):
        series[int(row["cluster"])].append((int(row["iteration"]), float(row["loglik"])))
    fig, ax = plt.subplots(figsize=(6, 4))
    for cluster in sorted(series):
        pts = sorted(series[cluster])
        ax.plot([p[0] for p in pts], [p[1] for p in pts], marker="o", label=f"cluster {cluster}")
    ax.set_xlabel("iteration")
    ax.set_ylabel("total log-likelihood")
    ax.set_title("Baum-Welch convergence (experiment 4)")
    ax.grid(True, alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(out, dpi=120)


def paths(points_csv, curves_csv, out, title):
    colors = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    demos = defaultdict(list)
    for row in read(points_csv):
        key = (int(row["cluster"]), row["demo"], row["selected"] == "1")
        demos[key].append((float(row["x"]), float(row["y"]), float(row["z"])))
    curves = defaultdict(list)
    for row in read(curves_csv):
        curves[int(row["cluster"])].append((float(row["x"]), float(row["y"]), float(row["z"])))
    fig = plt.figure(figsize=(7, 5.5))
    ax = fig.add_subplot(projection="3d")
    markers = "o^sdvx+*<>ph"
    for i, ((cluster, demo, selected), pts) in enumerate(sorted(demos.items())):
        c = colors[(cluster - 1) % len(colors)]
        ax.scatter([p[0] for p in pts], [p[1] for p in pts], [p[2] for p in pts], s=6,
                   marker=markers[i % len(markers)], color=c, alpha=0.8 if selected else 0.2,
                   label=f"demo {demo}" + ("" if selected else " (rejected)"))
    for cluster, pts in sorted(curves.items()):
        ax.plot([p[0] for p in pts], [p[1] for p in pts], [p[2] for p in pts], linewidth=2.5,
                color="black")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_zlabel("z (m)")
    ax.set_title(title)
    ax.legend(fontsize=6, loc="upper left", ncol=2)
    fig.tight_layout()
    fig.savefig(out, dpi=120)


def main(argv):
    if len(argv) >= 4 and argv[1] == "convergence":
        convergence(argv[2], argv[3])
    elif len(argv) >= 5 and argv[1] == "paths":
        paths(argv[2], argv[3], argv[4], argv[5] if len(argv) > 5 else "")
    else:
        sys.stderr.write(__doc__)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
