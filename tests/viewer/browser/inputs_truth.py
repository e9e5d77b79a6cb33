"""What the viewer's inputs hold, read independently of pbdvr's C++ (sqlite3, json, csv), for
the browser test: objects, grasps, object poses and the hand's tracker station of a session;
demonstrations and clusters of a learn folder; control points of a curve; joints of a
simulation. Usage: inputs_truth.py KIND PATH [TIMES...] -> JSON on stdout."""
import csv
import json
import math
import os
import sqlite3
import struct
import sys
import tomllib


def pose7(blob):
    return list(struct.unpack("<7d", blob))


def quat_mul(a, b):
    aw, ax, ay, az = a
    bw, bx, by, bz = b
    return [aw * bw - ax * bx - ay * by - az * bz, aw * bx + ax * bw + ay * bz - az * by,
            aw * by - ax * bz + ay * bw + az * bx, aw * bz + ax * by - ay * bx + az * bw]


def rotate(q, v):
    w, x, y, z = q
    p = quat_mul(quat_mul(q, [0.0] + list(v)), [w, -x, -y, -z])
    return p[1:]


def compose(a, b):
    """a * b for poses [x, y, z, qw, qx, qy, qz]."""
    t = rotate(a[3:], b[:3])
    return [a[0] + t[0], a[1] + t[1], a[2] + t[2]] + quat_mul(a[3:], b[3:])


def session(path, times):
    db = sqlite3.connect(f"file:{path}?mode=ro", uri=True)
    objects = [r[0] for r in db.execute("SELECT name FROM objects ORDER BY name")]
    events = [{"t_s": t / 1e9, "kind": k, "object": o}
              for t, k, o in db.execute("SELECT t_ns, kind, object FROM events ORDER BY t_ns")]
    world_from_tx = pose7(db.execute(
        "SELECT pose FROM frames WHERE name = 'transmitter' AND parent = 'world'").fetchone()[0])
    device, station = db.execute(
        "SELECT device_id, station FROM tracker_samples GROUP BY device_id, station "
        "ORDER BY count(*) DESC").fetchone()
    samples = db.execute(
        "SELECT t_ns, x, y, z, qw, qx, qy, qz FROM tracker_samples WHERE device_id = ? AND "
        "station = ? AND x IS NOT NULL ORDER BY t_ns", (device, station)).fetchall()

    def receiver_at(t):
        # The latest sample at or before t, in the world frame.
        best = samples[0]
        for s in samples:
            if s[0] / 1e9 > t:
                break
            best = s
        return compose(world_from_tx, list(best[1:]))

    poses = {}
    for obj, t_ns, blob in db.execute("SELECT object, t_ns, pose FROM object_poses ORDER BY t_ns"):
        poses.setdefault(obj, []).append((t_ns / 1e9, pose7(blob)))

    def object_at(obj, t):
        list_ = poses.get(obj, [])
        best = list_[0][1] if list_ else None
        for ts, p in list_:
            if ts > t + 1e-12:
                break
            best = p
        return best

    return {
        "objects": objects,
        "events": events,
        "hand_station": f"{device}_{station}",
        "receiver": {str(t): receiver_at(t) for t in times},
        "object_poses": {obj: {str(t): object_at(obj, t) for t in times} for obj in poses},
    }


def learn(folder):
    clusters = {}
    with open(os.path.join(folder, "clusters.csv")) as f:
        for row in csv.DictReader(f):
            clusters[row["demo"]] = int(row["cluster"])
    selected = {}
    with open(os.path.join(folder, "selection.csv")) as f:
        for row in csv.DictReader(f):
            selected[row["demo"]] = row["selected"] == "1"
    control_points = 0
    curves = 0
    for name in sorted(os.listdir(folder)):
        if name.startswith("trajectory_") and name.endswith(".json"):
            with open(os.path.join(folder, name)) as f:
                control_points += len(json.load(f)["curve"]["control_points"])
            curves += 1
    return {"demos": len(clusters), "clusters": len(set(clusters.values())),
            "selected": sum(selected.values()), "curves": curves,
            "control_points": control_points}


def curve(path):
    with open(path) as f:
        c = json.load(f)
    return {"control_points": len(c["control_points"]), "degree": c["degree"]}


def simulation(folder):
    with open(os.path.join(folder, "joints.json")) as f:
        j = json.load(f)
    with open(os.path.join(folder, "verdict.json")) as f:
        v = json.load(f)
    # The robot's links with a body, from its model file: link i runs from joint i's frame to
    # joint i+1's, so under standard DH parameters its length is hypot(a_i, d_i) (robot
    # library, capsules.h: zero-length or zero-radius links have no capsule).
    robots = os.path.join(os.path.dirname(__file__), "..", "..", "..", "datasets", "robots")
    with open(os.path.join(robots, j["robot"] + ".json")) as f:
        model = json.load(f)
    links = [f"link {i + 1}" for i, q in enumerate(model["joints"])
             if math.hypot(q["a"], q["d"]) > 0 and q.get("link_radius", 0) > 0]
    # A bare arm runs a task program with an on-off gripper stub along the flange (the
    # simulator's tool, `bare_arm_gripper_length_m` in the folder's config.toml): one more link.
    with open(os.path.join(folder, "config.toml"), "rb") as f:
        config = tomllib.load(f)
    stub = next((v["bare_arm_gripper_length_m"] for v in config.values()
                 if isinstance(v, dict) and "bare_arm_gripper_length_m" in v),
                config.get("bare_arm_gripper_length_m", 0))
    if "+" not in j["robot"] and stub > 0:
        links.append(f"link {len(model['joints']) + 1}")
    return {"robot": j["robot"], "joints": len(j["joint_names"]), "samples": len(j["t"]),
            "t_end": j["t"][-1], "passed": v["passed"], "links": links}


def main():
    kind, path = sys.argv[1], sys.argv[2]
    times = [float(x) for x in sys.argv[3:]]
    out = {"session": lambda: session(path, times), "learn": lambda: learn(path),
           "curve": lambda: curve(path), "simulation": lambda: simulation(path)}[kind]()
    json.dump(out, sys.stdout)


if __name__ == "__main__":
    main()
