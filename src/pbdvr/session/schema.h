#pragma once
// Schema version 1 of the session file (datasets/README.md documents each table).

namespace pbdvr::session::internal {

inline constexpr const char* kSchemaSql = R"sql(
CREATE TABLE meta(key TEXT PRIMARY KEY, value TEXT NOT NULL);
CREATE TABLE devices(id INTEGER PRIMARY KEY, kind TEXT NOT NULL, model TEXT NOT NULL,
                     port TEXT NOT NULL, rate_hz REAL NOT NULL, config_json TEXT NOT NULL);
CREATE TABLE glove_samples(device_id INTEGER NOT NULL, t_ns INTEGER NOT NULL, raw BLOB,
                           angles BLOB NOT NULL);
CREATE INDEX glove_samples_t ON glove_samples(t_ns);
CREATE TABLE tracker_samples(device_id INTEGER NOT NULL, station INTEGER NOT NULL,
                             t_ns INTEGER NOT NULL, x REAL, y REAL, z REAL,
                             qw REAL, qx REAL, qy REAL, qz REAL);
CREATE INDEX tracker_samples_t ON tracker_samples(t_ns);
CREATE TABLE frames(name TEXT NOT NULL, parent TEXT NOT NULL, pose BLOB NOT NULL,
                    PRIMARY KEY(name, parent));
CREATE TABLE objects(name TEXT PRIMARY KEY, role TEXT NOT NULL, shape TEXT NOT NULL,
                     size_json TEXT NOT NULL, initial_pose BLOB NOT NULL);
CREATE TABLE object_poses(t_ns INTEGER NOT NULL, object TEXT NOT NULL, pose BLOB NOT NULL);
CREATE INDEX object_poses_t ON object_poses(t_ns);
CREATE TABLE events(t_ns INTEGER NOT NULL, kind TEXT NOT NULL, object TEXT NOT NULL,
                    data_json TEXT NOT NULL);
CREATE INDEX events_t ON events(t_ns);
CREATE TABLE contacts(t_ns INTEGER NOT NULL, object TEXT NOT NULL, hand_part TEXT NOT NULL,
                      point BLOB NOT NULL, normal BLOB NOT NULL);
CREATE INDEX contacts_t ON contacts(t_ns);
CREATE TABLE calibration(device_id INTEGER NOT NULL, sensor INTEGER NOT NULL,
                         offset REAL NOT NULL, gain REAL NOT NULL);
CREATE TABLE gaps(device_id INTEGER NOT NULL, t_start_ns INTEGER NOT NULL,
                  t_end_ns INTEGER NOT NULL, reason TEXT NOT NULL);
)sql";

}  // namespace pbdvr::session::internal
