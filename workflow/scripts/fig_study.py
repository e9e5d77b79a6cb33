#!/usr/bin/env python3
"""Study figure of the pbdvr workflow from the tables `pbdvr workflow tables` wrote.

usage: fig_study.py subjects.csv conditions.csv OUT.png
Three panels per subject, coloured by condition: mean demonstration path length (m), grasp
recognition rate and peg-in-hole success rate; empty cells (nothing measured) are left out.
The PNG is written to a temporary beside OUT and renamed, so it is never half-written.
"""
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

PANELS = [("path_length_m", "mean path length (m)"),
          ("recognition_rate", "grasp recognition rate"),
          ("success_rate", "peg-in-hole success rate")]


def rows(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def main(argv):
    if len(argv) != 4:
        sys.exit("usage: fig_study.py subjects.csv conditions.csv OUT.png")
    subjects, conditions = rows(argv[1]), rows(argv[2])
    names = [c["condition"] for c in conditions]
    colours = {n: plt.cm.tab10(i % 10) for i, n in enumerate(names)}
    fig, axes = plt.subplots(1, len(PANELS), figsize=(4 * len(PANELS), 3.2))
    for ax, (column, label) in zip(axes, PANELS):
        points = [(s["subject"], float(s[column]), s["condition"]) for s in subjects if s[column]]
        ax.bar([p[0] for p in points], [p[1] for p in points],
               color=[colours[p[2]] for p in points])
        ax.set_title(label, fontsize=9)
        ax.tick_params(axis="x", labelrotation=90, labelsize=6)
    handles = [plt.Rectangle((0, 0), 1, 1, color=colours[n]) for n in names]
    fig.legend(handles, names, loc="lower center", ncol=max(1, len(names)), fontsize=8)
    fig.tight_layout(rect=(0, 0.1, 1, 1))
    out = argv[3]
    os.makedirs(os.path.dirname(out) or ".", exist_ok=True)
    tmp = out + ".tmp.png"
    fig.savefig(tmp, dpi=100, metadata={"Software": None})
    os.replace(tmp, out)


if __name__ == "__main__":
    main(sys.argv)
