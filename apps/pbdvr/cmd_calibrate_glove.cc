// pbdvr calibrate glove: guided per-user calibration of a CyberGlove from known postures.

#include <unistd.h>

#include <filesystem>
#include <iostream>
#include <memory>
#include <string>

#include <fmt/format.h>

#include "cli_options.h"
#include "pbdvr/capture/glove_calibration.h"
#include "pbdvr/core/error.h"
#include "pbdvr/devices/cyberglove_driver.h"

namespace pbdvr::cli {

void AddCommands_calibrate_glove(CLI::App& app, Context& ctx) {
  CLI::App* group = GetOrAddGroup(app, "calibrate", "Calibrate devices");
  struct State : StageFlags<capture::GloveCalibrationOptions> {
    std::string port, out;
    int sensors = 0;
    bool overwrite = false;
    devices::CyberGloveOptions glove;  // from --glove-sensors, checked once it is set
  };
  auto st = std::make_shared<State>();
  auto* cmd = group->add_subcommand(
      "glove",
      "Per-user CyberGlove calibration: hold each known posture (flat hand, fist, thumb out, "
      "spread, wrist flexed, wrist yaw); least-squares offsets and gains per sensor");
  cmd->add_option("--glove", st->port, "CyberGlove serial port")->required();
  cmd->add_option("--glove-sensors", st->sensors, "expected glove sensors, 18 or 22");
  cmd->add_option("-o,--output", st->out, "calibration JSON to write")->required();
  cmd->add_flag("--overwrite", st->overwrite, "replace an existing calibration file");
  st->Bind(cmd, "calibrate");
  SetExamples(cmd,
              {"pbdvr emulate cyberglove --link glove --postures --duration 12 & sleep 1; "
               "pbdvr calibrate glove --glove glove -o me.json"},
              "With a real glove: --glove /dev/ttyUSB0, and press Enter once each posture is "
              "held. The emulator's --postures holds them for 1.5 s each, this command's "
              "settle_s + hold_s (docs/capture.md).");
  cmd->callback([st] {
    st->Resolve();
    if (std::filesystem::exists(st->out) && !st->overwrite) {
      Fail("{}: already exists (use --overwrite to replace it)", st->out);
    }
    st->glove.sensors = st->sensors;
    if (const std::string p = st->glove.Check(); !p.empty()) throw UsageError(p);
    devices::CyberGloveDriver driver(st->port, st->glove);
    driver.Open();
    const bool interactive = ::isatty(STDIN_FILENO) == 1;
    const auto& postures = capture::StandardPostures();
    const auto fit = capture::CalibrateGlove(
        driver, st->options, postures, [&](const capture::Posture& p, size_t k) {
          fmt::print(stderr, "pbdvr: posture {}/{} '{}': {}{}\n", k + 1, postures.size(), p.name,
                     p.instruction, interactive ? " -- press Enter when ready" : "");
          if (interactive) {
            std::string line;
            std::getline(std::cin, line);
          }
        });
    driver.Close();
    capture::WriteGloveCalibration(st->out, fit.calibration, &fit);
    fmt::print("{} -> {}\n", fit.summary, st->out);
  });
  (void)ctx;
}

}  // namespace pbdvr::cli
