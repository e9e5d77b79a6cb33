"""NURBS fit / eval / derivatives / edit against `pbdvr nurbs` on the same files."""

import numpy as np
import pytest

import pbdvr
from conftest import column, read_csv


@pytest.fixture(scope="module")
def helix(work):
    t = np.linspace(0, 2 * np.pi, 120)
    xyz = np.column_stack([0.2 * np.cos(t), 0.2 * np.sin(t), 0.05 * t])
    path = work / "helix.csv"
    pbdvr.write_demonstrations_csv(str(path), [pbdvr.Demonstration(xyz)])
    return path, pbdvr.load_demonstrations(str(path))[0].positions


@pytest.mark.parametrize("args,kwargs", [
    (["--method", "lsq", "--control-points", 12], dict(method="lsq", control_points=12)),
    (["--method", "errbound", "--tolerance", 0.002], dict(method="errbound", tolerance=0.002)),
    (["--method", "lsq", "--control-points", 9, "--order", "arclength", "--parameterization",
      "centripetal"], dict(control_points=9, order="arclength", parameterization="centripetal")),
])
def test_fit_writes_the_same_curve(cli, work, helix, args, kwargs):
    path, xyz = helix
    out = work / "curve.json"
    cli("nurbs", "fit", path, *args, "-o", out)
    r = pbdvr.nurbs_fit(xyz, **kwargs)
    assert r["curve"].to_json() == out.read_text()
    assert r["max_error_m"] >= r["rms_error_m"] >= 0


def test_eval_and_derivatives_equal_cli(cli, work, helix):
    path, xyz = helix
    curve_path, points = work / "c.json", work / "eval.csv"
    cli("nurbs", "fit", path, "--method", "lsq", "--control-points", 10, "-o", curve_path)
    cli("nurbs", "eval", curve_path, "--samples", 7, "--derivatives", 2, "-o", points)
    c = pbdvr.Curve.read(str(curve_path))
    rows = read_csv(points)
    u = column(rows, "u")
    d = c.derivatives(u, 2)
    assert d.shape == (7, 3, 3)
    for k, prefix in enumerate(["", "d1", "d2"]):
        for a, axis in enumerate("xyz"):
            np.testing.assert_array_equal(d[:, k, a], column(rows, prefix + axis))
    np.testing.assert_array_equal(c.evaluate(u), d[:, 0, :])
    np.testing.assert_array_equal(c(0.5), c.evaluate(0.5))


def test_derivative_is_the_finite_difference(helix):
    c = pbdvr.nurbs_fit(helix[1], control_points=10)["curve"]
    h = 1e-6
    for u in (0.2, 0.5, 0.8):
        fd = (c.evaluate(u + h) - c.evaluate(u - h)) / (2 * h)
        np.testing.assert_allclose(c.derivatives(u, 1)[1], fd, rtol=1e-6, atol=1e-8)


def test_edit_equals_cli(cli, work, helix):
    path, xyz = helix
    curve_path, edited = work / "c2.json", work / "edited.json"
    cli("nurbs", "fit", path, "--method", "lsq", "--control-points", 10, "-o", curve_path)
    cli("nurbs", "edit", curve_path, "--move", 3, 0.01, 0, -0.02, "-o", edited)
    c = pbdvr.Curve.read(str(curve_path))
    before = c.copy()
    c.move_control_point(3, [0.01, 0, -0.02])
    assert c.to_json() == edited.read_text()
    a, b = c.influence_interval(3)
    outside = [u for u in np.linspace(0, 1, 101) if u < a or u > b]
    np.testing.assert_array_equal(c.evaluate(outside), before.evaluate(outside))


def test_curve_from_arrays_and_knots():
    # A degree-1 curve is the polyline: C(0.5) is the middle control point.
    c = pbdvr.Curve(1, [0, 0, 0.5, 1, 1], [[0, 0, 0], [1, 0, 0], [1, 1, 0]])
    np.testing.assert_allclose(c.evaluate(0.5), [1, 0, 0])
    assert c.length() == pytest.approx(2.0)
    c2 = c.insert_knot(0.25)
    np.testing.assert_allclose(c2.evaluate([0.1, 0.6]), c.evaluate([0.1, 0.6]), atol=1e-15)
