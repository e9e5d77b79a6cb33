#!/usr/bin/env python3
"""Figures of thesis chapter 4, experiments 1-3 (NURBS approximation), from CSV written by
`pbdvr report thesis`.

  fig_ch4_nurbs.py paths POINTS.csv CURVES.csv OUT.png [TITLE]
      figures 4.4, 4.7, 4.8: demonstration samples (demo,x,y,z; one marker per demo) and the
      fitted curves (label,x,y,z; one panel per label), side view (y, z) and top view (y, x).
  fig_ch4_nurbs.py edit POINTS.csv CURVES.csv CONTROL.csv OBSTACLE.json OUT.png
      figure 4.11: the demonstrated and the edited curve with their control polygons and the
      obstacle box, side view (y, z).
"""
import csv
import json
import sys
from collections import defaultdict

import matplotlib

matplotlib.use("Agg")
import matplotlib.patches as patches  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402

MARKERS = ["o", "s", "^", "D", "v", "P", "X"]


def read(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def grouped(rows, key):
    out = defaultdict(list)
    for row in rows:
        out[row[key]].append((float(row["x"]), float(row["y"]), float(row["z"])))
    return out


def paths(points_csv, curves_csv, out, title):
    demos = grouped(read(points_csv), "demo")
    curves = grouped(read(curves_csv), "label")
    labels = list(curves)
    fig, axes = plt.subplots(len(labels), 2, figsize=(10, 3.6 * len(labels)), squeeze=False)
    for row, label in enumerate(labels):
        for col, (a, b, an, bn) in enumerate([(1, 2, "y (m)", "z (m)"), (1, 0, "y (m)", "x (m)")]):
            ax = axes[row][col]
            for i, (demo, pts) in enumerate(sorted(demos.items())):
                ax.plot([p[a] for p in pts], [p[b] for p in pts], MARKERS[i % len(MARKERS)],
                        ms=4, mfc="none", label=f"demo {demo}")
            c = curves[label]
            ax.plot([p[a] for p in c], [p[b] for p in c], "-", lw=2, color="tab:blue",
                    label=label)
            ax.set_xlabel(an)
            ax.set_ylabel(bn)
            ax.grid(True, alpha=0.3)
            ax.set_title(f"{label}: {'side' if col == 0 else 'top'} view")
        axes[row][0].legend(fontsize=7)
    fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(out, dpi=110)


def edit(points_csv, curves_csv, control_csv, obstacle_json, out):
    demos = grouped(read(points_csv), "demo")
    curves = grouped(read(curves_csv), "label")
    control = grouped(read(control_csv), "label")
    with open(obstacle_json) as f:
        ob = json.load(f)
    fig, ax = plt.subplots(figsize=(8, 4.5))
    cy, cz = ob["center"][1], ob["center"][2]
    sy, sz = ob["size"][1], ob["size"][2]
    ax.add_patch(patches.Rectangle((cy - sy / 2, cz - sz / 2), sy, sz, color="0.8",
                                   label="obstacle"))
    for demo, pts in demos.items():
        ax.plot([p[1] for p in pts], [p[2] for p in pts], "o", ms=3, mfc="none", color="0.4",
                label="samples")
    styles = {"demonstrated": ("tab:red", "--"), "edited": ("tab:blue", "-")}
    for label, c in curves.items():
        color, ls = styles.get(label, ("k", "-"))
        ax.plot([p[1] for p in c], [p[2] for p in c], ls, lw=2, color=color, label=label)
        poly = control[label]
        ax.plot([p[1] for p in poly], [p[2] for p in poly], ":", marker="s", ms=4, color=color,
                alpha=0.6, label=f"{label} control points")
    ax.set_xlabel("y (m)")
    ax.set_ylabel("z (m)")
    ax.set_aspect("equal")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=7, loc="upper right")
    ax.set_title("Figure 4.11: NURBS modification by moving control points (experiment 3)")
    fig.tight_layout()
    fig.savefig(out, dpi=110)


def main(argv):
    if len(argv) >= 5 and argv[1] == "paths":
        paths(argv[2], argv[3], argv[4], argv[5] if len(argv) > 5 else "")
    elif len(argv) == 7 and argv[1] == "edit":
        edit(*argv[2:7])
    else:
        sys.stderr.write(__doc__)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
