#!/usr/bin/env python3
"""Controller programs of `pbdvr trajectory --export` read back and compared with the joint
trajectory pbdvr solved (ctest: export.controller_programs). The YAML is parsed with PyYAML,
the URScript by the small reader below; numbers must match the trajectory JSON's robot.q
exactly (pbdvr writes the shortest text that reads back as the same double).
Usage: controller_test.py PBDVR_BINARY"""
import json
import math
import os
import re
import subprocess
import sys
import tempfile

import yaml

pbdvr = sys.argv[1]
tmp = tempfile.mkdtemp(prefix="pbdvr-controller-")


def run(*args, ok=True):
    r = subprocess.run([pbdvr, *args], capture_output=True, text=True, stdin=subprocess.DEVNULL)
    if ok and r.returncode != 0:
        sys.exit(f"controller_test: pbdvr {' '.join(args)} failed: {r.stderr}")
    return r


def check(cond, msg):
    if not cond:
        sys.exit(f"controller_test: {msg}")


# A quarter circle in front of a UR5e (base at the origin), 0.3 m above its base.
demos = os.path.join(tmp, "arc.csv")
with open(demos, "w") as f:
    f.write("demo,t,x,y,z\n")
    for i in range(60):
        a = 0.5 * math.pi * i / 59
        f.write(f"1,{i * 0.05},{0.35 + 0.1 * math.cos(a)},{-0.1 + 0.2 * math.sin(a)},0.3\n")
curve = os.path.join(tmp, "curve.json")
run("nurbs", "fit", demos, "--nurbs.control_points", "8", "-o", curve)
out = os.path.join(tmp, "t.json")
run("trajectory", curve, "--robot", "ur5e", "--speed", "0.05", "--export", "ros2-yaml",
    "--export", "urscript", "--export", "csv-joints", "-o", out)
robot = json.load(open(out))["robot"]
t, q, names = robot["t"], robot["q"], robot["joint_names"]
check(robot["passed"], "the UR5e should follow the arc")

msg = yaml.safe_load(open(os.path.join(tmp, "t_ros2.yaml")))
check(msg["joint_names"] == names, "YAML joint names")
check(len(msg["points"]) == len(q), "YAML point count")
for p, ti, qi in zip(msg["points"], t, q):
    check(p["positions"] == qi, "YAML positions")
    ns = p["time_from_start"]["sec"] * 10**9 + p["time_from_start"]["nanosec"]
    check(ns == round(ti * 1e9), "YAML time_from_start")
check(all(v == 0 for v in msg["points"][0]["velocities"] + msg["points"][-1]["velocities"]),
      "YAML starts and ends at rest")

# URScript: movej(q0, ...), then servoj(q_i, t=dt_i, ...) per waypoint.
script = open(os.path.join(tmp, "t.script")).read()
vec = r"\[([^\]]*)\]"
movej = re.findall(r"movej\(" + vec, script)
servoj = re.findall(r"servoj\(" + vec + r", t=([0-9.e+-]+)", script)
check(len(movej) == 1 and [float(x) for x in movej[0].split(",")] == q[0], "URScript movej")
check(len(servoj) == len(q) - 1, "URScript servoj count")
for i, (v, dt) in enumerate(servoj, start=1):
    check([float(x) for x in v.split(",")] == q[i], f"URScript servoj {i}")
    check(abs(float(dt) - (t[i] - t[i - 1])) == 0, f"URScript servoj {i} time")
check(script.rstrip().endswith("pbdvr_trajectory()"), "URScript calls its function")

rows = open(os.path.join(tmp, "t_joints.csv")).read().split("\n")
check(rows[0] == "t," + ",".join(names), "joints CSV header")
check([float(x) for x in rows[1].split(",")[1:]] == q[0], "joints CSV first row")

# Too fast for the UR5e's limits: refused, nothing written.
fast = os.path.join(tmp, "fast.json")
r = run("trajectory", curve, "--robot", "ur5e", "--speed", "0.05", "--export", "urscript",
        "--controller.limit_margin", "0.001", "-o", fast, ok=False)
check(r.returncode == 1 and "over its limit" in r.stderr, f"limits not enforced: {r.stderr}")
check(not os.path.exists(os.path.join(tmp, "fast.script")), "a refused program was written")
check(r.stderr.count("\n") == 1, "the error is one line")
print(f"controller_test: {len(q)} waypoints read back from YAML, URScript and CSV")
