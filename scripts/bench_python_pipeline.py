#!/usr/bin/python3
"""The learning pipeline as a researcher would write it in Python, timed beside pbdvr.

Not a test: it prints wall-clock times of the Python stages and of the same pbdvr commands
on the same CSV file, and their ratio, twice: the stages inside one Python process (best of
--repeats, the imports and the interpreter already loaded), and whole processes as a
researcher runs them (`python3 this_script.py learn demos.csv` against `pbdvr learn ...`: the
interpreter's start and the imports of NumPy, SciPy and scikit-learn, about 1.5 s here,
included; pbdvr's start and its writing of the output files included). Stages (thesis algorithm 4, pbdvr's defaults):
random equalization to the shortest demo, the eq. 4.1 distance matrix (numpy), SciPy
average linkage cut at a threshold, STFT per axis (Hamming 20, hop 10, FFT 30 -> 16 bins),
scikit-learn KMeans (L = 64, 5 k-means++ starts, 100 iterations) per axis, a numpy
left-right Gaussian-mixture HMM (Q = 10, M = 2, Baum-Welch to a 1e-4 relative change, at
most 50 iterations) per cluster on the symbol 3-vectors, the 2 best per cluster, and a
least-squares cubic B-spline of 12 control points (SciPy) per cluster.

Debian packages: python3-numpy python3-scipy python3-sklearn (scripts/install-deps.sh).

Example (from the repository root, after building build/bin/pbdvr; Debian's interpreter,
which has the packages, not a python3 that may come first on PATH):
  /usr/bin/python3 scripts/bench_python_pipeline.py routes --demos 1500 --samples 200 -o /tmp/r.csv
  /usr/bin/python3 scripts/bench_python_pipeline.py cluster /tmp/r.csv
  build/bin/pbdvr synth ch4-exp4 --seed 1 -o /tmp/exp4.csv
  /usr/bin/python3 scripts/bench_python_pipeline.py learn /tmp/exp4.csv
  /usr/bin/python3 scripts/bench_python_pipeline.py routes --demos 1000 --samples 500 -o /tmp/v.csv
  /usr/bin/python3 scripts/bench_python_pipeline.py vq /tmp/v.csv
"""

import argparse
import os
import resource
import subprocess
import sys
import tempfile
import time

import numpy as np
from scipy.cluster.hierarchy import fcluster, linkage
from scipy.interpolate import make_lsq_spline
from scipy.spatial.distance import squareform
from sklearn.cluster import KMeans

PBDVR = os.environ.get("PBDVR", os.path.join(os.path.dirname(os.path.abspath(__file__)), "..",
                                             "build", "bin", "pbdvr"))


def read_demos(path):  # header demo,t,x,y,z (datasets/README.md)
    data = np.loadtxt(path, delimiter=",", skiprows=1)
    ids, xyz = data[:, 0], data[:, 2:5]
    starts = sorted(np.unique(ids, return_index=True)[1])
    return [xyz[a:b] for a, b in zip(starts, starts[1:] + [len(ids)])]


def equalize(demos, rng):
    n = min(len(d) for d in demos)
    out = []
    for d in demos:
        if len(d) == n:
            out.append(d)
            continue
        inner = np.sort(rng.choice(np.arange(1, len(d) - 1), n - 2, replace=False))
        out.append(d[np.concatenate(([0], inner, [len(d) - 1]))])
    return np.stack(out)


def distance_matrix(x):  # eq. 4.1, x: m x N x 3
    m = len(x)
    d = np.zeros((m, m))
    for i in range(m - 1):
        d[i, i + 1:] = np.linalg.norm(x[i + 1:] - x[i], axis=2).mean(axis=1)
    return d + d.T


def cluster(demos, threshold, rng):
    x = equalize(demos, rng)
    z = linkage(squareform(distance_matrix(x), checks=False), method="average")
    return x, fcluster(z, t=threshold, criterion="distance")


def stft(signal, window=20, hop=10, nfft=30):
    w = np.hamming(window)
    frames = np.lib.stride_tricks.sliding_window_view(signal, window)[::hop]
    return np.abs(np.fft.rfft(frames * w, n=nfft, axis=1))


def symbols(x, seed):
    spectra = [[stft(d[:, a]) for a in range(3)] for d in x]
    frames = spectra[0][0].shape[0]
    out = np.zeros((len(x), frames, 3))
    for a in range(3):
        pooled = np.concatenate([s[a] for s in spectra])
        km = KMeans(n_clusters=min(64, len(np.unique(pooled, axis=0))), n_init=5,
                    max_iter=100, init="k-means++", random_state=seed).fit(pooled)
        centres = km.cluster_centers_
        rank = np.argsort(np.argsort((centres ** 2).sum(axis=1)))  # canonical: by norm
        out[:, :, a] = rank[km.labels_].reshape(len(x), frames)
    return out


def log_emissions(obs, means, var, weights):  # obs T x D -> T x Q
    diff = obs[:, None, None, :] - means[None]  # T x Q x M x D
    logn = -0.5 * (np.log(2 * np.pi * var)[None] + diff ** 2 / var[None]).sum(axis=3)
    return np.logaddexp.reduce(logn + np.log(weights)[None], axis=2)


def forward_backward(logb, prior, trans):
    t_len, q = logb.shape
    b = np.exp(logb - logb.max(axis=1, keepdims=True))
    alpha, scale = np.zeros((t_len, q)), np.zeros(t_len)
    alpha[0] = prior * b[0]
    for t in range(t_len):
        if t:
            alpha[t] = (alpha[t - 1] @ trans) * b[t]
        scale[t] = alpha[t].sum()
        alpha[t] /= scale[t]
    beta = np.ones((t_len, q))
    for t in range(t_len - 2, -1, -1):
        beta[t] = trans @ (b[t + 1] * beta[t + 1]) / scale[t + 1]
    loglik = np.log(scale).sum() + logb.max(axis=1).sum()
    return alpha, beta, b, scale, loglik


def train_hmm(seqs, q=10, m=2, iters=50, tol=1e-4, seed=1):
    rng = np.random.default_rng(seed)
    dim = seqs[0].shape[1]
    trans = np.zeros((q, q))
    for i in range(q):
        trans[i, i] = 0.5 if i < q - 1 else 1.0
        if i < q - 1:
            trans[i, i + 1] = 0.5
    prior = np.eye(q)[0]
    segs = [np.array_split(s, q) for s in seqs]
    means, var = np.zeros((q, m, dim)), np.zeros((q, m, dim))
    pooled_var = np.concatenate(seqs).var(axis=0) * 1e-3 + 1e-6
    for j in range(q):
        pts = np.concatenate([s[j] for s in segs])
        k = KMeans(n_clusters=min(m, len(np.unique(pts, axis=0))), n_init=3,
                   random_state=int(rng.integers(1 << 30))).fit(pts)
        for c in range(m):
            mine = pts[k.labels_ == c % k.n_clusters]
            means[j, c] = mine.mean(axis=0)
            var[j, c] = np.maximum(mine.var(axis=0), pooled_var)
    weights = np.full((q, m), 1.0 / m)
    history = []
    for _ in range(iters + 1):
        total, a_num = 0.0, np.zeros((q, q))
        g_sum, g_x, g_x2 = np.zeros((q, m)), np.zeros((q, m, dim)), np.zeros((q, m, dim))
        for s in seqs:
            logb = log_emissions(s, means, var, weights)
            alpha, beta, b, scale, ll = forward_backward(logb, prior, trans)
            total += ll
            gamma = alpha * beta
            gamma /= gamma.sum(axis=1, keepdims=True)
            for t in range(len(s) - 1):
                xi = alpha[t][:, None] * trans * (b[t + 1] * beta[t + 1])[None] / scale[t + 1]
                a_num += xi
            diff = s[:, None, None, :] - means[None]
            logn = -0.5 * (np.log(2 * np.pi * var)[None] + diff ** 2 / var[None]).sum(axis=3)
            comp = np.exp(logn + np.log(weights)[None] - logb[:, :, None])
            gm = gamma[:, :, None] * comp
            g_sum += gm.sum(axis=0)
            g_x += np.einsum("tqm,td->qmd", gm, s)
            g_x2 += np.einsum("tqm,td->qmd", gm, s ** 2)
        history.append(total)
        if len(history) > 1 and abs(history[-1] - history[-2]) <= tol * abs(history[-2]):
            break
        trans = a_num / np.maximum(a_num.sum(axis=1, keepdims=True), 1e-300)
        weights = g_sum / np.maximum(g_sum.sum(axis=1, keepdims=True), 1e-300)
        means = g_x / np.maximum(g_sum[:, :, None], 1e-300)
        var = np.maximum(g_x2 / np.maximum(g_sum[:, :, None], 1e-300) - means ** 2, pooled_var)
    return lambda s: forward_backward(log_emissions(s, means, var, weights), prior, trans)[4]


def fit_curve(points):
    d = np.concatenate(([0.0], np.cumsum(np.linalg.norm(np.diff(points, axis=0), axis=1))))
    u = d / d[-1]
    order = np.argsort(u, kind="stable")
    u, points = u[order], points[order]
    u += np.arange(len(u)) * 1e-12  # strictly increasing sites
    u /= u[-1]
    k, n_ctrl = 3, 12
    inner = np.quantile(u, np.linspace(0, 1, n_ctrl - k + 1)[1:-1])
    t = np.concatenate(([0.0] * (k + 1), inner, [1.0] * (k + 1)))
    return make_lsq_spline(u, points, t, k=k)


def learn(demos, threshold, seed):
    rng = np.random.default_rng(seed)
    x, labels = cluster(demos, threshold, rng)
    sym = symbols(x, seed)
    curves = []
    for c in np.unique(labels):
        idx = np.flatnonzero(labels == c)
        if len(idx) < 2:
            keep = idx
        else:
            score = train_hmm([sym[i] for i in idx], seed=seed)
            keep = idx[np.argsort([-score(sym[i]) for i in idx], kind="stable")[:2]]
        curves.append(fit_curve(np.concatenate([demos[i] for i in keep])))
    return labels, curves


def cpu_seconds():
    """CPU time of this process (all its threads) and of its finished children."""
    own = resource.getrusage(resource.RUSAGE_SELF)
    kids = resource.getrusage(resource.RUSAGE_CHILDREN)
    return own.ru_utime + own.ru_stime + kids.ru_utime + kids.ru_stime


def timed(fn, repeats):
    """Best wall-clock and best CPU seconds of `repeats` runs (CPU time is the fairer number
    on a shared, loaded machine: it does not count the time spent waiting for a core)."""
    wall, cpu = float("inf"), float("inf")
    for _ in range(repeats):
        t0, c0 = time.perf_counter(), cpu_seconds()
        fn()
        wall = min(wall, time.perf_counter() - t0)
        cpu = min(cpu, cpu_seconds() - c0)
    return wall, cpu


def pbdvr_time(args, repeats):
    with tempfile.TemporaryDirectory() as tmp:
        out = os.path.join(tmp, "out")
        return timed(lambda: subprocess.run([PBDVR] + args + ["-o", out], check=True,
                                            stdout=subprocess.DEVNULL), repeats)


def write_routes(path, demos, samples, seed):
    rng = np.random.default_rng(seed)
    via = np.array([[[0, 0, 0], [0.2, 0.1, 0.05], [0.4, 0.0, 0.1], [0.6, -0.1, 0.05], [0.8, 0, 0]],
                    [[0, 0, 0], [0.2, -0.15, 0.0], [0.4, -0.2, 0.0], [0.6, -0.15, 0.0], [0.8, 0, 0]],
                    [[0, 0, 0], [0.2, 0.0, 0.2], [0.4, 0.0, 0.25], [0.6, 0.0, 0.2], [0.8, 0, 0]]])
    with open(path, "w") as f:
        f.write("demo,t,x,y,z\n")
        for d in range(demos):
            v = via[d % 3] + np.vstack(([0, 0, 0], rng.normal(0, 0.012, (3, 3)), [0, 0, 0]))
            s = np.linspace(0, 1, samples) ** rng.uniform(0.9, 1.1)
            p = np.column_stack([np.interp(s, np.linspace(0, 1, 5), v[:, c]) for c in range(3)])
            p += rng.normal(0, 0.001, p.shape)
            for k in range(samples):
                f.write(f"{d + 1},{0.02 * k:.2f},{p[k, 0]:.6f},{p[k, 1]:.6f},{p[k, 2]:.6f}\n")


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("what", choices=["routes", "cluster", "vq", "learn"])
    ap.add_argument("csv", nargs="?")
    ap.add_argument("--demos", type=int, default=1500)
    ap.add_argument("--samples", type=int, default=200)
    ap.add_argument("-o", "--output")
    ap.add_argument("--threshold", type=float, default=0.05)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--once", action="store_true",
                    help="run the stage once and print nothing (what the whole-process time runs)")
    a = ap.parse_args()
    if a.what == "routes":
        write_routes(a.output, a.demos, a.samples, a.seed)
        return
    if a.once:
        demos = read_demos(a.csv)
        rng = np.random.default_rng(a.seed)
        if a.what == "cluster":
            cluster(demos, a.threshold, rng)
        elif a.what == "vq":
            symbols(equalize(demos, rng), a.seed)
        else:
            learn(demos, a.threshold, a.seed)
        return
    t0, c0 = time.perf_counter(), cpu_seconds()
    demos = read_demos(a.csv)
    read_s, read_cpu = time.perf_counter() - t0, cpu_seconds() - c0
    rng = np.random.default_rng(a.seed)
    if a.what == "cluster":
        py = timed(lambda: cluster(demos, a.threshold, rng), a.repeats)
        cmd = ["cluster", a.csv, "--threshold", str(a.threshold)]
    elif a.what == "vq":
        x = equalize(demos, rng)
        py = timed(lambda: symbols(x, a.seed), a.repeats)
        cmd = None
    else:
        py = timed(lambda: learn(demos, a.threshold, a.seed), a.repeats)
        cmd = ["learn", a.csv, "--threshold", str(a.threshold)]
    print(f"python {a.what}: {py[0]:.3f} s wall, {py[1]:.3f} s CPU (best of {a.repeats}; "
          f"reading the CSV: {read_s:.3f} s wall, {read_cpu:.3f} s CPU more)")
    if cmd and os.path.exists(PBDVR):
        pb = pbdvr_time(cmd, max(a.repeats, 10))
        print(f"pbdvr {a.what} (whole command, CSV reading and writing included): "
              f"{pb[0]:.3f} s wall, {pb[1]:.3f} s CPU")
        print(f"ratio python (with CSV reading) / pbdvr: {(py[0] + read_s) / pb[0]:.1f}x wall, "
              f"{(py[1] + read_cpu) / pb[1]:.1f}x CPU")
        once = [sys.executable, os.path.abspath(__file__), a.what, a.csv, "--once",
                "--threshold", str(a.threshold), "--seed", str(a.seed)]
        whole_py = timed(lambda: subprocess.run(once, check=True), a.repeats)[0]
        print(f"whole processes (best of {a.repeats} / {max(a.repeats, 10)}): python "
              f"{whole_py:.3f} s, pbdvr {pb[0]:.3f} s, ratio {whole_py / pb[0]:.1f}x")


if __name__ == "__main__":
    sys.exit(main())
