"""Distance matrix, average link, SciPy linkage and cut against `pbdvr cluster` and SciPy."""

import numpy as np
import pytest

import pbdvr
from conftest import column, read_csv


@pytest.fixture(scope="module")
def demos(ch4_exp4):
    return pbdvr.load_demonstrations(str(ch4_exp4))


def test_cluster_equals_cli(cli, work, ch4_exp4, demos):
    out, z = work / "clusters.csv", work / "Z.csv"
    cli("cluster", ch4_exp4, "--threshold", 0.05, "-o", out, "--linkage", z)
    r = pbdvr.cluster(demos, {"threshold": 0.05})
    rows = read_csv(out)
    assert r["demo_names"] == [row["demo"] for row in rows]
    np.testing.assert_array_equal(r["labels"], column(rows, "cluster", int))
    zr = read_csv(z)
    want = np.column_stack([column(zr, k) for k in ("left", "right", "distance", "size")])
    np.testing.assert_array_equal(r["linkage"], want)
    assert r["num_clusters"] == 3


def test_options_by_full_key_and_alias_agree(demos):
    a = pbdvr.cluster(demos, {"cluster.num_clusters": 2, "learn.random_seed": 3})
    b = pbdvr.cluster(demos, {"num-clusters": 2, "seed": 3})
    np.testing.assert_array_equal(a["labels"], b["labels"])
    assert a["num_clusters"] == 2


def test_stages_compose_to_the_cluster_stage(demos):
    r = pbdvr.cluster(demos)
    d = pbdvr.distance_matrix(r["equalized"])
    np.testing.assert_array_equal(d, r["distances"])
    a = pbdvr.average_link(d, threshold_m=0.05)
    np.testing.assert_array_equal(a["labels"], r["labels"])
    np.testing.assert_array_equal(pbdvr.cut_linkage(a["linkage"], threshold_m=0.05), r["labels"])
    cut3 = pbdvr.cut_linkage(a["linkage"], num_clusters=3)
    assert len(set(cut3.tolist())) == 3


def test_distance_matrix_brute_force():
    rng = np.random.default_rng(4)
    paths = [rng.normal(size=(20, 3)) for _ in range(4)]
    d = pbdvr.distance_matrix(paths)
    for i in range(4):
        for j in range(4):
            want = np.mean(np.linalg.norm(paths[i] - paths[j], axis=1))
            assert d[i, j] == pytest.approx(want, rel=1e-12, abs=1e-15)


def test_linkage_matches_scipy(demos):
    hierarchy = pytest.importorskip("scipy.cluster.hierarchy")
    distance = pytest.importorskip("scipy.spatial.distance")
    rng = np.random.default_rng(1)
    points = rng.normal(size=(25, 3))
    d = np.linalg.norm(points[:, None] - points[None], axis=2)
    ours = pbdvr.average_link(d)["linkage"]
    theirs = hierarchy.linkage(distance.squareform(d, checks=False), method="average")
    np.testing.assert_array_equal(ours[:, [0, 1, 3]], theirs[:, [0, 1, 3]])
    np.testing.assert_allclose(ours[:, 2], theirs[:, 2], rtol=1e-12)
    # And on the real clustering input.
    dm = pbdvr.cluster(demos)["distances"]
    theirs = hierarchy.linkage(distance.squareform(dm, checks=False), method="average")
    np.testing.assert_allclose(pbdvr.average_link(dm)["linkage"], theirs, rtol=1e-12)


def test_distance_filter_brute_force():
    rng = np.random.default_rng(2)
    pts = np.cumsum(rng.normal(scale=0.01, size=(200, 3)), axis=0)
    kept = [0]
    for i in range(1, len(pts) - 1):
        if np.linalg.norm(pts[i] - pts[kept[-1]]) >= 0.02:
            kept.append(i)
    kept.append(len(pts) - 1)  # the last sample is always kept
    np.testing.assert_array_equal(pbdvr.distance_filter_indices(pts, 0.02), kept)
    np.testing.assert_array_equal(pbdvr.distance_filter(pts, 0.02), pts[kept])
