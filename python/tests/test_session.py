"""Session tables and demonstrations against `pbdvr export` / `pbdvr demos` on the same file."""

import numpy as np
import pytest

import pbdvr
from conftest import REPO, column, read_csv


def test_tracker_table_equals_export(cli, work, session_db):
    out = work / "tracker.csv"
    cli("export", session_db, "--what", "tracker", "-o", out)
    rows = read_csv(out)
    t = pbdvr.Session(str(session_db)).tracker()
    assert len(rows) == len(t["t"]) > 0
    np.testing.assert_array_equal(t["device_id"], column(rows, "device_id", int))
    np.testing.assert_array_equal(t["station"], column(rows, "station", int))
    np.testing.assert_array_equal(t["t"], column(rows, "t"))
    for i, a in enumerate("xyz"):
        np.testing.assert_array_equal(t["position"][:, i], column(rows, a))
    for i, a in enumerate(["qw", "qx", "qy", "qz"]):
        np.testing.assert_array_equal(t["orientation"][:, i], column(rows, a))
    assert t["t_ns"].dtype == np.int64 and t["position"].shape == (len(rows), 3)


def test_glove_table_equals_export(cli, work, session_db):
    out = work / "glove.csv"
    cli("export", session_db, "--what", "glove", "-o", out)
    rows = read_csv(out)
    g = pbdvr.Session(str(session_db)).glove()
    assert g["angles"].shape[0] == len(rows) > 0
    np.testing.assert_array_equal(g["t"], column(rows, "t"))
    for j in range(g["angles"].shape[1]):
        np.testing.assert_array_equal(g["angles"][:, j], column(rows, f"a{j}"))


def test_events_and_objects(cli, work, session_db):
    out = work / "events.csv"
    cli("export", session_db, "--what", "events", "-o", out)
    rows = read_csv(out)
    s = pbdvr.Session(str(session_db))
    e = s.events()
    assert e["kind"] == [r["kind"] for r in rows]
    assert e["object"] == [r["object"] for r in rows]
    assert e["data_json"] == [r["data_json"] for r in rows]
    np.testing.assert_array_equal(e["t"], column(rows, "t"))
    objects = s.objects()
    assert objects and all(o["initial_pose"].shape == (4, 4) for o in objects)
    assert s.schema_version == 1 and "schema_version" in s.meta()


def test_demonstrations_equal_cli(cli, work, session_db):
    out = work / "demos.csv"
    cli("demos", session_db, "-o", out)
    rows = read_csv(out)
    demos = pbdvr.Session(str(session_db)).demonstrations()
    assert sum(len(d) for d in demos) == len(rows)
    got = np.vstack([d.positions for d in demos])
    want = np.column_stack([column(rows, a) for a in "xyz"])
    np.testing.assert_array_equal(got, want)
    np.testing.assert_array_equal(np.concatenate([d.t for d in demos]), column(rows, "t"))


def test_load_demonstrations_real_data():
    path = REPO / "datasets" / "kinesthetic-3d" / "3D-pick-box.csv"
    demos = pbdvr.load_demonstrations(str(path), rate_hz=97)
    assert len(demos) == 4
    d = demos[1]
    assert d.positions.shape == (len(d), 3) and d.t[1] == pytest.approx(1 / 97)
    # The positions are a view of the demonstration, not a copy.
    assert d.positions.base is not None


def test_demonstration_from_arrays_roundtrip(work):
    xyz = np.cumsum(np.full((50, 3), 0.01), axis=0)
    d = pbdvr.Demonstration(xyz, index=7)
    path = work / "roundtrip.csv"
    pbdvr.write_demonstrations_csv(str(path), [d])
    back = pbdvr.load_demonstrations(str(path))
    np.testing.assert_array_equal(back[0].positions, xyz)
    assert back[0].index == 7
