#!/usr/bin/env python3
"""Checks what an independent MCAP reader decoded (read_mcap.mjs) against pbdvr's own files.

  compare_mcap.py session SESSION.db DECODED.json
  compare_mcap.py simulate SIM_DIR DECODED.json
  compare_mcap.py trajectory TRAJ.json DECODED.json

The session side is read here with Python's sqlite3 straight from the tables (not through
pbdvr): glove angles and tracker poses must match to the last bit, events exactly, object
poses to 1e-12 (they pass through a rotation matrix in pbdvr's reader). Exit 1 on a mismatch.
"""
import json
import sqlite3
import struct
import sys


def fail(msg):
    sys.stderr.write(f"compare_mcap: {msg}\n")
    sys.exit(1)


def stamp_ns(header):
    return header["stamp"]["sec"] * 1_000_000_000 + header["stamp"]["nanosec"]


def messages(decoded, topic):
    if topic not in decoded["topics"]:
        fail(f"topic {topic} missing (have: {', '.join(sorted(decoded['topics']))})")
    return decoded["topics"][topic]["messages"]


def check_session(db_path, decoded):
    db = sqlite3.connect(f"file:{db_path}?mode=ro", uri=True)
    gloves = db.execute("SELECT COUNT(*) FROM devices WHERE kind = 'glove'").fetchone()[0]
    total = 0
    rows = db.execute("SELECT t_ns, angles FROM glove_samples ORDER BY t_ns, rowid").fetchall()
    if rows:
        if gloves != 1:
            fail("the check handles one glove")
        got = messages(decoded, "/glove/joint_states")
        if len(got) != len(rows):
            fail(f"{len(got)} glove messages for {len(rows)} samples")
        for (t_ns, blob), m in zip(rows, got):
            angles = list(struct.unpack(f"<{len(blob) // 8}d", blob))
            if m["msg"]["position"] != angles or stamp_ns(m["msg"]["header"]) != t_ns:
                fail(f"glove sample at {t_ns} ns differs")
            if len(m["msg"]["name"]) != len(angles):
                fail("joint names and angles differ in count")
        total += len(rows)
    stations = [s for (s,) in db.execute("SELECT DISTINCT station FROM tracker_samples")]
    for st in stations:
        rows = db.execute(
            "SELECT t_ns, x, y, z, qw, qx, qy, qz FROM tracker_samples WHERE station = ? "
            "ORDER BY t_ns, rowid", (st,)).fetchall()
        got = messages(decoded, f"/tracker/station{st}/pose")
        if len(got) != len(rows):
            fail(f"station {st}: {len(got)} messages for {len(rows)} samples")
        for r, m in zip(rows, got):
            p, q = m["msg"]["pose"]["position"], m["msg"]["pose"]["orientation"]
            want = list(r[1:])
            have = [p["x"], p["y"], p["z"], q["w"], q["x"], q["y"], q["z"]]
            if have != want or stamp_ns(m["msg"]["header"]) != r[0]:
                fail(f"station {st} sample at {r[0]} ns: {have} != {want}")
        total += 2 * len(rows)  # the pose and its /tf message
    events = db.execute("SELECT t_ns, kind, object, data_json FROM events ORDER BY t_ns, rowid").fetchall()
    if events:
        got = messages(decoded, "/events")
        if len(got) != len(events):
            fail(f"{len(got)} event messages for {len(events)} events")
        for (t_ns, kind, obj, data), m in zip(events, got):
            e = json.loads(m["msg"]["data"])
            if (e["t_ns"], e["kind"], e["object"], e["data"]) != (t_ns, kind, obj or "", json.loads(data)):
                fail(f"event at {t_ns} ns differs: {e}")
        total += len(events)
    poses = db.execute("SELECT t_ns, object, pose FROM object_poses ORDER BY t_ns, rowid").fetchall()
    by_object = {}
    for t_ns, obj, blob in poses:
        by_object.setdefault(obj, []).append((t_ns, struct.unpack("<7d", blob)))
    for obj, rows in by_object.items():
        got = messages(decoded, f"/objects/{obj}/pose")
        if len(got) != len(rows):
            fail(f"object {obj}: {len(got)} messages for {len(rows)} poses")
        for (t_ns, v), m in zip(rows, got):
            p, q = m["msg"]["pose"]["position"], m["msg"]["pose"]["orientation"]
            if [p["x"], p["y"], p["z"]] != list(v[:3]):
                fail(f"object {obj} at {t_ns} ns: position differs")
            dot = q["w"] * v[3] + q["x"] * v[4] + q["y"] * v[5] + q["z"] * v[6]
            if abs(abs(dot) - 1.0) > 1e-12:
                fail(f"object {obj} at {t_ns} ns: orientation differs (|q.q'| = {dot})")
        total += 2 * len(rows)
    objects = db.execute("SELECT COUNT(*) FROM objects").fetchone()[0]
    if objects:
        markers = messages(decoded, "/scene/markers")[0]["msg"]["markers"]
        if len(markers) != objects:
            fail(f"{len(markers)} markers for {objects} objects")
        total += 1
    frames = db.execute("SELECT COUNT(*) FROM frames").fetchone()[0]
    total += 1 if frames else 0
    gaps = db.execute("SELECT COUNT(*) FROM gaps").fetchone()[0]
    total += gaps
    if int(decoded["statistics"]["messageCount"]) != total:
        fail(f"the file has {decoded['statistics']['messageCount']} messages, the session {total}")
    return total


def check_joints(joints, decoded, prefix):
    traj = messages(decoded, f"{prefix}/joint_trajectory")[0]["msg"]
    states = messages(decoded, f"{prefix}/joint_states")
    if traj["joint_names"] != joints["joint_names"]:
        fail("joint names differ")
    if len(traj["points"]) != len(joints["q"]) or len(states) != len(joints["q"]):
        fail("joint trajectory length differs")
    for p, s, q in zip(traj["points"], states, joints["q"]):
        if p["positions"] != q or s["msg"]["position"] != q:
            fail("joint positions differ")
    return len(traj["points"])


def check_trajectory(path, decoded, prefix="/trajectory"):
    t = json.load(open(path))
    got = messages(decoded, f"{prefix}/path")[0]["msg"]["poses"]
    if len(got) != len(t["waypoints"]):
        fail("path length differs")
    for w, p in zip(t["waypoints"], got):
        pos = p["pose"]["position"]
        if [pos["x"], pos["y"], pos["z"]] != [w["x"], w["y"], w["z"]]:
            fail("path waypoint differs")
    if "robot" in t:
        check_joints(t["robot"], decoded, prefix)
    return len(got)


def main():
    if len(sys.argv) != 4:
        fail(__doc__)
    kind, source, decoded_path = sys.argv[1:]
    decoded = json.load(open(decoded_path))
    if decoded["header"]["profile"] != "ros2":
        fail("profile is not ros2")
    if kind == "session":
        n = check_session(source, decoded)
    elif kind == "simulate":
        n = check_joints(json.load(open(f"{source}/joints.json")), decoded, "/simulate")
    elif kind == "trajectory":
        n = check_trajectory(source, decoded)
    else:
        fail(f"unknown kind {kind}")
    print(f"compare_mcap: {kind} {source}: {n} values match")


main()
