"""Bad input raises pbdvr.Error (a ValueError) with pbdvr's one-line message; arrays of the
wrong shape are refused, naming the argument."""

import numpy as np
import pytest

import pbdvr


def test_error_types():
    assert issubclass(pbdvr.Error, ValueError) and issubclass(pbdvr.UsageError, pbdvr.Error)


def test_missing_file_names_it(tmp_path):
    missing = str(tmp_path / "nope.db")
    with pytest.raises(pbdvr.Error, match="nope.db"):
        pbdvr.Session(missing)
    with pytest.raises(pbdvr.Error, match="nope.csv"):
        pbdvr.load_demonstrations(str(tmp_path / "nope.csv"))


def test_bad_csv_names_line_and_column(tmp_path):
    path = tmp_path / "bad.csv"
    path.write_text("demo,t,x,y,z\n0,0,0,0,0\n0,0.1,1,zz,0\n")
    with pytest.raises(pbdvr.Error, match=r"bad.csv:3.*'y'"):
        pbdvr.load_demonstrations(str(path))


@pytest.mark.parametrize("call", [
    lambda: pbdvr.distance_matrix([np.zeros((5, 2))]),
    lambda: pbdvr.distance_matrix(np.zeros((5, 3))),
    lambda: pbdvr.Demonstration(np.zeros((4, 4))),
    lambda: pbdvr.Demonstration(np.zeros(3)),
    lambda: pbdvr.average_link(np.zeros(4)),
    lambda: pbdvr.stft(np.zeros((30, 2))),
    lambda: pbdvr.Robot("puma560").fk(np.zeros(5)),
    lambda: pbdvr.Robot("puma560").ik(np.eye(3)),
    lambda: pbdvr.nurbs_fit(np.zeros((10, 2)), control_points=4),
    lambda: pbdvr.GmmHmm.from_json('{"states": 1}').score(np.zeros((3, 7))),
    lambda: pbdvr.cut_linkage(np.zeros((3, 3))),
])
def test_wrong_shapes_are_refused(call):
    with pytest.raises(pbdvr.Error):
        call()


def test_shape_message_names_argument_and_shape():
    with pytest.raises(pbdvr.Error, match=r"demos\[1\].*\(n, 3\).*\(5, 2\)"):
        pbdvr.cluster([np.zeros((5, 3)), np.zeros((5, 2))])


def test_options_errors():
    with pytest.raises(pbdvr.Error, match="unknown option 'hmm.statez'"):
        pbdvr.hmm_train([np.zeros((20, 1))], {"hmm.statez": 3})
    with pytest.raises(pbdvr.Error, match="hmm.states"):
        pbdvr.hmm_train([np.zeros((20, 1))], {"hmm.states": "many"})
    with pytest.raises(pbdvr.UsageError):
        pbdvr.options("no-such-stage")
    keys = {o["key"] for o in pbdvr.options("learn")}
    assert {"hmm.states", "cluster.threshold", "select.num_selected", "learn.random_seed"} <= keys
    assert "learn.seed" not in keys


def test_renamed_options_name_the_new_ones():
    demos = [np.zeros((5, 3)), np.ones((5, 3))]
    with pytest.raises(pbdvr.Error, match="option 'learn.seed' was renamed 'learn.random_seed'"):
        pbdvr.cluster(demos, {"learn.seed": 3})


def test_library_errors_become_exceptions():
    with pytest.raises(pbdvr.Error, match="fewer"):
        pbdvr.hmm_train([np.random.default_rng(0).normal(size=(3, 2))], {"hmm.states": 5})
    with pytest.raises(pbdvr.Error, match="not a whole number|not finite|not valid"):
        pbdvr.Curve.from_json("{")
    with pytest.raises(pbdvr.Error):
        pbdvr.Curve(3, [0, 0, 1, 1], [[0, 0, 0], [1, 0, 0]])
    with pytest.raises(pbdvr.Error, match="non-finite|not finite"):
        pbdvr.distance_filter(np.array([[0, 0, np.nan]]), 0.1)
    with pytest.raises(pbdvr.UsageError):
        pbdvr.Robot("no_such_robot")
