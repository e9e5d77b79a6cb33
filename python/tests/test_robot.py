"""Robot FK / Jacobian / IK and simulate against `pbdvr robot-model` and `pbdvr trajectory
--robot` on the same inputs."""

import json

import numpy as np
import pytest

import pbdvr
from conftest import read_csv


def pose_matrix(p):
    w, x, y, z = p["q"]
    r = np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
                  [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
                  [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]])
    m = np.eye(4)
    m[:3, :3], m[:3, 3] = r, p["t"]
    return m


@pytest.mark.parametrize("name,q_deg", [("puma560", [0, 45, -90, 0, 30, 0]),
                                        ("puma560+barrett", [10, 30, -60, 20, 40, -10]),
                                        ("spider", [5, 20, -10, 30, 0, 15, 0])])
def test_fk_equals_robot_model(cli, work, name, q_deg):
    out = work / "model.json"
    cli("robot-model", name, "--q", ",".join(map(str, q_deg)), "-o", out)
    j = json.loads(out.read_text())
    robot = pbdvr.Robot(name)
    q = np.radians(q_deg)
    tool = robot.fk(q)
    want = pose_matrix(j["base_from_tool"])
    np.testing.assert_array_equal(tool[:3, 3], j["base_from_tool"]["t"])
    np.testing.assert_allclose(tool, want, atol=1e-12)
    frames = robot.link_frames(q)
    assert frames.shape == (robot.dof + 2, 4, 4)
    np.testing.assert_array_equal(frames[-1], tool)


def test_jacobian_is_the_finite_difference():
    robot = pbdvr.Robot("puma560")
    q = np.radians([10, 30, -60, 20, 40, -10])
    jac, h = robot.jacobian(q), 1e-7
    for i in range(robot.dof):
        dq = np.zeros(robot.dof)
        dq[i] = h
        dp = (robot.fk(q + dq)[:3, 3] - robot.fk(q - dq)[:3, 3]) / (2 * h)
        np.testing.assert_allclose(jac[:3, i], dp, atol=1e-6)


def test_ik_reaches_an_fk_pose():
    robot = pbdvr.Robot("puma560")
    target = robot.fk(np.radians([10, 30, -60, 20, 40, -10]))
    r = robot.ik(target)
    assert r["converged"] and r["position_error_m"] < 1e-4
    np.testing.assert_allclose(robot.fk(r["q"])[:3, 3], target[:3, 3], atol=1e-4)
    assert np.all(r["q"] >= robot.lower) and np.all(r["q"] <= robot.upper)


def test_trajectory_and_simulate_equal_cli(cli, work):
    t = np.linspace(0, np.pi, 60)
    xyz = np.column_stack([0.5 + 0.1 * np.cos(t), 0.1 * np.sin(t), 0.3 + 0 * t])
    demos, curve_path, traj = work / "arc.csv", work / "arc.json", work / "arc_traj.json"
    pbdvr.write_demonstrations_csv(str(demos), [pbdvr.Demonstration(xyz)])
    cli("nurbs", "fit", demos, "--method", "lsq", "--control-points", 8, "-o", curve_path)
    cli("trajectory", curve_path, "--speed", 0.1, "--max-accel", 0.5, "--robot", "puma560",
        "-o", traj)
    curve = pbdvr.Curve.read(str(curve_path))
    tr = pbdvr.trajectory(curve, {"trajectory.speed": 0.1, "trajectory.max_accel": 0.5})
    j = json.loads(traj.read_text())
    np.testing.assert_array_equal(tr["t"], [w["t"] for w in j["waypoints"]])
    np.testing.assert_array_equal(tr["positions"][:, 0], [w["x"] for w in j["waypoints"]])
    sim = pbdvr.simulate(pbdvr.Robot("puma560"), tr["t"], tr["positions"])
    rows = read_csv(work / "arc_traj_joints.csv")
    names = pbdvr.Robot("puma560").joint_names
    want = np.array([[float(r[n]) for n in names] for r in rows])
    np.testing.assert_array_equal(sim["q"], want)
    assert sim["passed"] == j["robot"]["passed"]
