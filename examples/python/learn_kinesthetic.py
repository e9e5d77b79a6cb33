"""Learning robot trajectories from real demonstrations with pbdvr, notebook style.

Two tasks recorded by people guiding a KUKA LWR arm by hand (datasets/kinesthetic-3d, GPL v3
data, see its NOTICE.md): picking a cube and reaching into a sink. pbdvr clusters the
demonstrations, keeps the most consistent ones of each cluster by HMM likelihood (thesis
algorithm 4), fits one NURBS per cluster and turns it into a robot-ready trajectory.

Run from the repository root after building (python/README.md):

    PYTHONPATH=build/python /usr/bin/python3 examples/python/learn_kinesthetic.py -o /tmp/learned.png
"""

import argparse
from pathlib import Path

import matplotlib

matplotlib.use("Agg")  # no display needed: the figure goes to a PNG
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import pbdvr  # noqa: E402

DATA = Path(__file__).resolve().parents[2] / "datasets" / "kinesthetic-3d"

parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
parser.add_argument("-o", "--output", default="learned.png", help="PNG to write")
args = parser.parse_args()

# %% 1. Demonstrations: the files have no time column; the arm was sampled at about 97 Hz.
files = [DATA / "3D-cube-pick.csv", DATA / "3D_sink.csv"]
demos = pbdvr.load_demonstrations([str(f) for f in files], rate_hz=97)
print(f"{len(demos)} demonstrations, {min(map(len, demos))}..{max(map(len, demos))} samples")

# %% 2. The whole of algorithm 4 in one call. Options are the CLI's keys (pbdvr.options("learn")):
# demos of different speeds are equalized by arc length, and we ask for two clusters.
options = {
    "equalize.method": "arclength",
    "cluster.num_clusters": 2,
    "select.num_selected": 3,
    "seed": 1,
}
result = pbdvr.learn(demos, options)
clusters = result["clusters"]
print(result["summary"])

# %% 3. What was learned, cluster by cluster.
for sel, fit, traj in zip(result["selection"], result["fits"], result["trajectories"]):
    names = [clusters["demo_names"][m] for m in sel["members"]]
    kept = [n for n, s in zip(names, sel["selected"]) if s]
    print(f"cluster {sel['cluster']}: {len(names)} demos, selected {', '.join(kept)}; "
          f"trajectory {traj['length_m']:.3f} m in {traj['duration_s']:.2f} s, "
          f"fit error {1000 * fit['max_error_m']:.1f} mm")

# %% 4. Figure: demonstrations by cluster with the learned paths, HMM convergence, dendrogram.
fig = plt.figure(figsize=(13, 4.5))
ax = fig.add_subplot(1, 3, 1, projection="3d")
colours = plt.cm.tab10(np.arange(10))
for i, d in enumerate(demos):
    label = clusters["labels"][i]
    p = d.positions
    ax.plot(p[:, 0], p[:, 1], p[:, 2], color=colours[label - 1], alpha=0.35, lw=0.8)
for traj in result["trajectories"]:
    p = traj["positions"]
    ax.plot(p[:, 0], p[:, 1], p[:, 2], color="k", lw=2)
ax.set_title("demonstrations by cluster; learned (black)")
ax.set_xlabel("x (m)")
ax.set_ylabel("y (m)")
ax.set_zlabel("z (m)")

ax = fig.add_subplot(1, 3, 2)
for sel in result["selection"]:
    ax.plot(sel["convergence"], marker=".", color=colours[sel["cluster"] - 1],
            label=f"cluster {sel['cluster']}")
ax.set_xlabel("Baum-Welch iteration")
ax.set_ylabel("total log-likelihood")
ax.set_title("HMM training (thesis fig. 4.12)")
ax.legend()

ax = fig.add_subplot(1, 3, 3)
try:  # the linkage matrix is SciPy's, so SciPy draws the dendrogram
    from scipy.cluster.hierarchy import dendrogram

    dendrogram(clusters["linkage"], labels=clusters["demo_names"], ax=ax, leaf_font_size=6)
    ax.set_ylabel("average-link distance (m)")
    ax.set_title("average link (eq. 4.2)")
except ImportError:
    ax.imshow(clusters["distances"])
    ax.set_title("distance matrix (eq. 4.1)")
fig.tight_layout()
fig.savefig(args.output, dpi=110)
print(f"wrote {args.output}")
