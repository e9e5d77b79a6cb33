#pragma once
// Test data made with the pbdvr binary's synthetic generators (once per test binary run).

#include <cstdlib>
#include <filesystem>
#include <string>

#include <unistd.h>

#include <fmt/format.h>

namespace pbdvr::viewer::testing {

// A folder for this test process's data (the pid keeps parallel ctest runs apart), removed
// when the process exits.
inline const std::string& DataDir() {
  struct Dir {
    std::string path;
    Dir() {
      path =
          (std::filesystem::temp_directory_path() / fmt::format("pbdvr_viewer_test_{}", getpid()))
              .string();
      std::filesystem::create_directories(path);
    }
    ~Dir() {
      std::error_code ec;
      std::filesystem::remove_all(path, ec);
    }
  };
  static const Dir dir;
  return dir.path;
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

}  // namespace pbdvr::viewer::testing
