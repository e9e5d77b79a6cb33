#pragma once
// Test data made with the pbdvr binary's synthetic generators (once per test binary run).

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include <fmt/format.h>

#include "testing/temp_dir.h"

namespace pbdvr::viewer::testing {

// A folder for this test process's data (tests/testing: one per process, so parallel ctest
// runs stay apart), removed when the process exits.
inline const std::string& DataDir() {
  static const std::string dir = [] {
    std::string d = pbdvr::testing::SuiteTempPath("viewer", "data");
    std::filesystem::create_directories(d);
    return d;
  }();
  return dir;
}

// Runs `pbdvr ARGS` (a shell line, outputs to /dev/null); true on exit 0.
inline bool Pbdvr(const std::string& args) {
  const std::string line = fmt::format("'{}' {} >/dev/null 2>&1 </dev/null", PBDVR_BINARY, args);
  return std::system(line.c_str()) == 0;
}

// Makes `name` in DataDir() once with the given command; returns its path.
inline std::string Made(const std::string& name, const std::string& command_with_out) {
  const std::string path = DataDir() + "/" + name;
  if (!std::filesystem::exists(path)) {
    if (!Pbdvr(fmt::format(fmt::runtime(command_with_out), fmt::arg("out", path),
                           fmt::arg("dir", DataDir())))) {
      return "";
    }
  }
  return path;
}

inline std::string Ch3Exp2Session() { return Made("s.db", "synth ch3-exp2 --seed 1 -o {out}"); }
// Stacking with the visual snap fixture (boxes released 1-2 cm above their support).
inline std::string Ch3Exp3Session() { return Made("e3.db", "synth ch3-exp3 --seed 1 -o {out}"); }
// One peg-in-hole task of thesis ch. 6 as glove and tracker samples (seed 2: aid sound, an
// error then a success).
inline std::string Ch6DevicesSession() {
  return Made("ch6.db", "synth ch6-devices --seed 2 -o {out}");
}

// ch3-exp1 -> tasks -> simulate (Puma 560 at the thesis placement).
inline std::string Ch3Exp1Simulation() {
  const std::string db = Made("e1.db", "synth ch3-exp1 --seed 1 -o {out}");
  const std::string prog = Made("prog.json", "tasks " + db +
                                                 " --workspace " PBDVR_SOURCE_DIR
                                                 "/datasets/scenes/ch3-exp1.json -o {out}");
  return Made("sim", "simulate " + prog + " --robot puma560 -o {out}");
}

// ch4-exp4 demonstrations and their learn folder (the experiment's options).
inline std::string Ch4Exp4Demos() { return Made("d.csv", "synth ch4-exp4 --seed 1 -o {out}"); }
inline std::string Ch4Exp4Learn() {
  const std::string csv = Ch4Exp4Demos();
  return Made("learn",
              "learn " + csv + " --config " PBDVR_SOURCE_DIR "/experiments/ch4-exp4.toml -o {out}");
}

// The ch4-exp3 demonstration fitted by least squares (8 control points).
inline std::string Ch4Exp3Curve() {
  const std::string dir = Made("exp3", "synth ch4-exp3 --seed 1 -o {out}");
  return Made("curve.json",
              "nurbs fit " + dir + "/demo.csv --method lsq --control-points 8 -o {out}");
}

// A straight pass of the Puma 560's tool through the ch3-exp1 boxes: a simulation whose arm
// collides (link 4 with red_box).
inline const std::string kCh3Exp1Scene = PBDVR_SOURCE_DIR "/datasets/scenes/ch3-exp1.json";
inline std::string CollidingSimulation() {
  const std::string curve = DataDir() + "/hit.json";
  if (!std::filesystem::exists(curve)) {
    std::ofstream(curve) << R"({"degree":1,"knots":[0,0,1,1],"control_points":)"
                         << R"([[-0.45,-0.12,0.78],[0.0,-0.12,0.78]]})";
  }
  const std::string traj =
      Made("hit_t.json", "trajectory " + curve + " --trajectory.sample_period 0.05 -o {out}");
  // simulate exits 1 for a failing trajectory: the folder is written all the same.
  const std::string out = DataDir() + "/sim_hit";
  Pbdvr("simulate " + traj + " --robot puma560 --scene " + kCh3Exp1Scene +
        " --simulate.base_y_m 0.5 --simulate.base_z_m 0.4 --simulate.base_yaw_deg -90 -o " + out);
  return std::filesystem::exists(out + "/verdict.json") ? out : "";
}

// The ch3-mobile clicks planned on two_rooms (Nomad 200 with the Manus).
inline std::string MobilePlan() {
  const std::string dir = Made("mobile", "synth ch3-mobile --seed 1 -o {out}");
  return Made("plan.json", "mobile plan --map two_rooms --via " + dir +
                               "/approach_via.csv --object blue_cube "
                               "--release-via " +
                               dir + "/release_via.csv --release-table table_a1 -o {out}");
}

}  // namespace pbdvr::viewer::testing
