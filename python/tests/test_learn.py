"""`learn` (thesis algorithm 4) in one call against `pbdvr learn` on the same demonstrations."""

import numpy as np
import pytest

import pbdvr
from conftest import column, read_csv


@pytest.fixture(scope="module")
def learned(cli, work, ch4_exp4):
    out = work / "learn"
    cli("learn", ch4_exp4, "--seed", 1, "-o", out)
    r = pbdvr.learn(pbdvr.load_demonstrations(str(ch4_exp4)), {"seed": 1})
    return out, r


def test_clusters_and_linkage(learned):
    out, r = learned
    rows = read_csv(out / "clusters.csv")
    np.testing.assert_array_equal(r["clusters"]["labels"], column(rows, "cluster", int))
    z = read_csv(out / "linkage.csv")
    np.testing.assert_array_equal(r["clusters"]["linkage"][:, 2], column(z, "distance"))


def test_selection_and_convergence(learned):
    out, r = learned
    names = r["clusters"]["demo_names"]
    rows = read_csv(out / "selection.csv")
    got = []
    for c in r["selection"]:
        for k, member in enumerate(c["members"]):
            ll = repr(float(c["loglik"][k])) if c["trained"] else ""
            got.append((str(c["cluster"]), names[member], ll, str(int(c["selected"][k]))))
    want = [(w["cluster"], w["demo"], repr(float(w["loglik"])) if w["loglik"] else "",
             w["selected"]) for w in rows]
    assert got == want
    conv = read_csv(out / "convergence.csv")
    flat = np.concatenate([c["convergence"] for c in r["selection"]])
    np.testing.assert_array_equal(flat, column(conv, "loglik"))


def test_trajectories_are_the_same_files(learned):
    out, r = learned
    assert len(r["trajectories"]) == 3
    for fit, traj, curve in zip(r["fits"], r["trajectories"], r["curves"]):
        assert fit["fitted"] and isinstance(curve, pbdvr.Curve)
        assert traj["json"] == (out / f"trajectory_{fit['cluster']}.json").read_text()
        assert traj["positions"].shape == (len(traj["t"]), 3)


def test_same_result_for_any_thread_count(ch4_exp4):
    demos = pbdvr.load_demonstrations(str(ch4_exp4))
    try:
        pbdvr.set_threads(1)
        one = pbdvr.learn(demos, {"seed": 2, "fit.enabled": False})
        pbdvr.set_threads(2)
        two = pbdvr.learn(demos, {"seed": 2, "fit.enabled": False})
    finally:
        pbdvr.set_threads(0)  # the default: every core
    for a, b in zip(one["selection"], two["selection"]):
        np.testing.assert_array_equal(a["loglik"], b["loglik"])


def test_select_stage_alone(learned):
    _, r = learned
    # learn's seed 1 is copied into vq.random_seed and hmm.random_seed (defaults 1 already).
    sel = pbdvr.select(r["clusters"]["equalized"], r["clusters"]["labels"],
                       {"vq.random_seed": 1, "hmm.random_seed": 1})
    for a, b in zip(sel["clusters"], r["selection"]):
        np.testing.assert_array_equal(a["members"], b["members"])
        np.testing.assert_array_equal(a["loglik"], b["loglik"])
