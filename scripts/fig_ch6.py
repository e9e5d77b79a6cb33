#!/usr/bin/env python3
"""Figures 6.4-6.8 of the thesis from CSV that `pbdvr report thesis` writes (ch6/).

usage: fig_ch6.py KIND DATA.csv OUT.png
  fig6_4  experiment 1 mean and total times per fixture, I_D <= 6.81 (fig_cells.csv)
  fig6_5  relative improvement over no fixture with 95% CIs, experiment 1, I_D 5.81 (fig6_5.csv)
  fig6_6  subjects whose best mean time came with each fixture, experiment 1 (fig6_6.csv)
  fig6_7  mean times of experiments 1 and 2 against I_D (fig_cells.csv)
  fig6_8  experiment 3 mean times with 95% CIs (fig_cells.csv)
"""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

ORDER = ["none", "sound+color+vibration", "sound+color", "vibration", "color", "sound"]
COLORS = {"none": "0.5", "vibration": "tab:purple", "color": "tab:red", "sound": "tab:blue",
          "sound+color": "tab:green", "sound+color+vibration": "tab:orange"}


def rows(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(line for line in f if not line.startswith("#")))


def num(s):
    return float(s) if s not in ("", None) else None


def fixtures(data):
    present = {r["fixture"] for r in data}
    return [f for f in ORDER if f in present] + sorted(present - set(ORDER))


def fig6_4(data, ax):
    data = [r for r in data if r["experiment"] == "1" and float(r["id"]) <= 6.81 + 1e-9]
    ids = sorted({float(r["id"]) for r in data})
    fx = fixtures(data)
    width = 0.8 / len(fx)
    for k, f in enumerate(fx):
        for j, measure in enumerate(["mean_time", "total_time"]):
            xs, ys, th = [], [], []
            for i, id_ in enumerate(ids):
                for r in data:
                    if r["fixture"] == f and abs(float(r["id"]) - id_) < 1e-9:
                        xs.append(i + j * 4 + (k - len(fx) / 2 + 0.5) * width)
                        ys.append(float(r[measure]))
                        th.append(num(r["thesis_" + measure]))
            ax.bar(xs, ys, width, color=COLORS.get(f, None), label=f if j == 0 else None,
                   alpha=1.0 if j == 0 else 0.55)
            ax.plot([x for x, t in zip(xs, th) if t], [t for t in th if t], "k_", ms=10)
    ax.set_xticks([i for i in range(len(ids))] + [i + 4 for i in range(len(ids))])
    ax.set_xticklabels([f"{i:.2f}\nmean" for i in ids] + [f"{i:.2f}\ntotal" for i in ids])
    ax.set_ylabel("time (s)")
    ax.set_title("Experiment 1, I_D <= 6.81 (bars: pbdvr, black ticks: thesis)")
    ax.legend()


def fig6_5(data, ax):
    fx = [r["fixture"] for r in data]
    means = [100 * float(r["improvement"]) for r in data]
    lo = [100 * (float(r["improvement"]) - float(r["ci_low"])) for r in data]
    hi = [100 * (float(r["ci_high"]) - float(r["improvement"])) for r in data]
    ax.bar(fx, means, yerr=[lo, hi], capsize=6, color=[COLORS.get(f, "0.3") for f in fx])
    ax.axhline(0, color="k", lw=0.8)
    ax.set_ylabel("improvement in mean time over no fixture (%)")
    ax.set_title("Experiment 1, I_D = 5.81 (95% confidence intervals)")


def fig6_6(data, ax):
    ids = sorted({float(r["id"]) for r in data})
    fx = fixtures(data)
    width = 0.8 / len(fx)
    for k, f in enumerate(fx):
        xs = [i + (k - len(fx) / 2 + 0.5) * width for i in range(len(ids))]
        ys = [next((int(r["subjects"]) for r in data
                    if r["fixture"] == f and abs(float(r["id"]) - id_) < 1e-9), 0) for id_ in ids]
        ax.bar(xs, ys, width, color=COLORS.get(f, None), label=f)
    ax.set_xticks(range(len(ids)))
    ax.set_xticklabels([f"{i:.2f}" for i in ids])
    ax.set_xlabel("I_D")
    ax.set_ylabel("subjects with their best mean time")
    ax.set_title("Experiment 1: best fixture per subject")
    ax.legend()


def fig6_7(data, ax):
    for e, style in (("1", "o-"), ("2", "s-")):
        part = [r for r in data if r["experiment"] == e]
        for f in fixtures(part):
            pts = sorted((float(r["id"]), float(r["mean_time"]), num(r["thesis_mean_time"]))
                         for r in part if r["fixture"] == f)
            ax.plot([p[0] for p in pts], [p[1] for p in pts], style, color=COLORS.get(f),
                    label=f"exp {e} {f}")
            ax.plot([p[0] for p in pts if p[2]], [p[2] for p in pts if p[2]], style[0] + "--",
                    color=COLORS.get(f), alpha=0.4)
    ax.set_xlabel("I_D")
    ax.set_ylabel("mean time of successful trials (s)")
    ax.set_title("Experiments 1 and 2 (solid: pbdvr, dashed: thesis)")
    ax.legend(fontsize=7, ncol=2)


def fig6_8(data, ax):
    part = [r for r in data if r["experiment"] == "3"]
    fx = fixtures(part)
    for k, f in enumerate(fx):
        pts = sorted((float(r["id"]), float(r["mean_time"]), float(r["mean_time_ci"]),
                      num(r["thesis_mean_time"])) for r in part if r["fixture"] == f)
        dx = (k - len(fx) / 2 + 0.5) * 0.05
        ax.errorbar([p[0] + dx for p in pts], [p[1] for p in pts], yerr=[p[2] for p in pts],
                    fmt="o-", capsize=4, color=COLORS.get(f), label=f)
        ax.plot([p[0] + dx for p in pts if p[3]], [p[3] for p in pts if p[3]], "x",
                color=COLORS.get(f))
    ax.set_xlabel("I_D")
    ax.set_ylabel("mean time of successful trials (s)")
    ax.set_title("Experiment 3 (95% CIs; x: thesis)")
    ax.legend(fontsize=8)


def main():
    if len(sys.argv) != 4:
        sys.exit(__doc__)
    kind, data_path, out = sys.argv[1:]
    draw = {"fig6_4": fig6_4, "fig6_5": fig6_5, "fig6_6": fig6_6, "fig6_7": fig6_7,
            "fig6_8": fig6_8}.get(kind)
    if draw is None:
        sys.exit(f"unknown figure '{kind}'\n{__doc__}")
    fig, ax = plt.subplots(figsize=(8, 5))
    draw(rows(data_path), ax)
    fig.tight_layout()
    fig.savefig(out, dpi=110)


if __name__ == "__main__":
    main()
