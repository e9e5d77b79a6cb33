#!/usr/bin/env python3
"""Figures of thesis chapter 5 from CSV written by pbdvr.

  fig_ch5.py variance FIG5_3.csv OUT.png THRESHOLD_RAD2
      figure 5.3: mean variance of each glove joint over the experienced users' training
      postures (columns joint,name,variance_rad2,kept); dropped joints in grey, the threshold
      as a dashed line.
"""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def variance(src, out, threshold):
    with open(src, newline="") as f:
        rows = list(csv.DictReader(f))
    joints = [int(r["joint"]) for r in rows]
    values = [float(r["variance_rad2"]) for r in rows]
    colors = ["tab:blue" if r["kept"] == "1" else "lightgrey" for r in rows]
    fig, ax = plt.subplots(figsize=(8, 3.5))
    ax.bar(joints, values, color=colors)
    ax.axhline(threshold, color="k", linestyle="--", linewidth=1,
               label=f"threshold {threshold:g} rad$^2$ (SD 0.1 rad)")
    ax.set_xticks(joints)
    ax.set_xlabel("joint (sensor number + 1)")
    ax.set_ylabel("mean variance (rad$^2$)")
    ax.set_title("Mean variance of the joint angles, experienced users (synthetic)")
    ax.legend(loc="upper right", fontsize=8)
    fig.tight_layout()
    fig.savefig(out, dpi=120)


def main(argv):
    if len(argv) == 5 and argv[1] == "variance":
        variance(argv[2], argv[3], float(argv[4]))
        return 0
    sys.stderr.write(__doc__)
    return 2


if __name__ == "__main__":
    sys.exit(main(sys.argv))
