"""Grasp classify / evaluate against `pbdvr grasp`; chapter 6 statistics against `pbdvr
fixtures fitts` and SciPy."""

import numpy as np
import pytest

import pbdvr
from conftest import REPO, column, read_csv


@pytest.fixture(scope="module")
def grasp_data(cli, work):
    out = work / "g5"
    cli("synth", "ch5-grasp", "--seed", 1, "-o", out)
    return out


@pytest.mark.parametrize("heuristics", [True, False])
def test_classify_equals_cli(cli, work, grasp_data, heuristics):
    pred = work / f"pred_{heuristics}.csv"
    args = [] if heuristics else ["--no-heuristics"]
    cli("grasp", "classify", "--train", grasp_data / "training.csv", "--test",
        grasp_data / "postures.csv", *args, "-o", pred)
    r = pbdvr.grasp_classify(str(grasp_data / "training.csv"), str(grasp_data / "postures.csv"),
                             {"classify.heuristics": heuristics})
    rows = read_csv(pred)
    assert r["subject"] == [x["subject"] for x in rows]
    np.testing.assert_array_equal(r["predicted"], column(rows, "predicted", int))
    np.testing.assert_array_equal(r["label"], column(rows, "label", int))


def test_evaluate_equals_cli(cli, work, grasp_data):
    pred, out = work / "pred_eval.csv", work / "eval"
    cli("grasp", "classify", "--train", grasp_data / "training.csv", "--test",
        grasp_data / "postures.csv", "-o", pred)
    cli("grasp", "evaluate", pred, "-o", out)
    rows = read_csv(pred)
    e = pbdvr.grasp_evaluate(column(rows, "label", int), column(rows, "predicted", int))
    conf = read_csv(out / "confusion.csv")
    want = np.array([[int(r[str(c)]) for c in range(1, 12)] for r in conf])
    np.testing.assert_array_equal(e["confusion"], want)
    rates = {r["label"]: r for r in read_csv(out / "rates.csv")}
    for r in e["rates"]:
        assert int(rates[r["name"]]["correct"]) == r["correct"]
        assert int(rates[r["name"]]["trials"]) == r["trials"]


def test_trained_model_and_postures(grasp_data):
    model = pbdvr.grasp_train(str(grasp_data / "training.csv"))
    assert model.patterns.shape == (len(model.pattern_labels), len(model.joints))
    p = pbdvr.read_postures(str(grasp_data / "postures.csv"))
    assert p["angles"].shape == (len(p["subject"]), 22) and len(p["joint_names"]) == 22
    a = pbdvr.grasp_classify(model, str(grasp_data / "postures.csv"))
    b = pbdvr.grasp_classify(str(grasp_data / "training.csv"), str(grasp_data / "postures.csv"))
    np.testing.assert_array_equal(a["predicted"], b["predicted"])


def test_fitts_equals_cli(cli, work):
    table = REPO / "datasets" / "thesis" / "ch6_table6_2_exp1_times.csv"
    out = work / "fitts.csv"
    cli("fixtures", "fitts", table, "--max-id", 6.81, "-o", out)
    rows = read_csv(out)
    got = pbdvr.fitts(str(table), max_id=6.81)
    assert len(got) == len(rows) > 0
    for g, w in zip(got, rows):
        assert (g["fixture"], g["measure"], g["n"]) == (w["fixture"], w["measure"], int(w["n"]))
        if w["b"]:
            assert (g["slope"], g["intercept"], g["r2"]) == (float(w["b"]), float(w["a"]),
                                                             float(w["r2"]))


def test_statistics_against_scipy():
    st = pytest.importorskip("scipy.stats")
    rng = np.random.default_rng(3)
    groups = [rng.normal(m, 1, size=12) for m in (0, 0.5, 1.2)]
    a = pbdvr.anova(groups)
    f, p = st.f_oneway(*groups)
    assert a["f"] == pytest.approx(f, rel=1e-10) and a["p_value"] == pytest.approx(p, rel=1e-8)
    x = np.arange(10.0)
    y = 2 + 0.5 * x + rng.normal(scale=0.1, size=10)
    line, ref = pbdvr.fit_line(x, y), st.linregress(x, y)
    assert line["slope"] == pytest.approx(ref.slope, rel=1e-12)
    assert line["intercept"] == pytest.approx(ref.intercept, rel=1e-12)
    assert line["r2"] == pytest.approx(ref.rvalue ** 2, rel=1e-12)
    assert line["slope_half_width"] == pytest.approx(ref.stderr * st.t.ppf(0.975, 8), rel=1e-9)
    s = pbdvr.summarize(y)
    assert s["mean"] == pytest.approx(np.mean(y)) and s["sd"] == pytest.approx(np.std(y, ddof=1))
    ci = pbdvr.mean_confidence_interval(y)
    assert ci["half_width"] == pytest.approx(st.sem(y) * st.t.ppf(0.975, 9), rel=1e-9)
    assert pbdvr.student_t_quantile(0.975, 9) == pytest.approx(st.t.ppf(0.975, 9), rel=1e-9)
    assert pbdvr.summarize([1.0])["sd"] is None
