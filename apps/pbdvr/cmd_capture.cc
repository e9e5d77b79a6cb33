// pbdvr capture: live recording from a CyberGlove and a FASTRAK to a crash-safe session file.

#include <poll.h>
#include <signal.h>
#include <unistd.h>

#include <cstdio>
#include <memory>

#include <fmt/format.h>

#include "cli_options.h"
#include "pbdvr/capture/capture.h"
#include "pbdvr/capture/glove_calibration.h"
#include "pbdvr/core/error.h"
#include "pbdvr/core/progress.h"
#include "pbdvr/hand/registration.h"
#include "pbdvr/scene/scene.h"

namespace pbdvr::cli {
namespace {

volatile sig_atomic_t g_capture_stop = 0;
void OnCaptureSignal(int) { g_capture_stop = 1; }

// Enter on a terminal stops the capture; end of input (a pipe, /dev/null) is not a stop.
bool EnterPressed() {
  if (::isatty(STDIN_FILENO) != 1) return false;
  pollfd p{STDIN_FILENO, POLLIN, 0};
  if (::poll(&p, 1, 0) <= 0 || !(p.revents & POLLIN)) return false;
  char buf[64];
  const ssize_t n = ::read(STDIN_FILENO, buf, sizeof buf);
  for (ssize_t i = 0; i < n; ++i) {
    if (buf[i] == '\n' || buf[i] == '\r') return true;
  }
  return false;
}

struct CaptureState {
  capture::CaptureOptions options;
  std::string out, calibration, scene, registration;
  int glove_sensors = 0;
  int stations = 1;
  OptionRegistry registry;
  std::unique_ptr<OptionBinding> binding;
};

}  // namespace

void AddCommands_capture(CLI::App& app, Context& ctx) {
  auto st = std::make_shared<CaptureState>();
  auto* cmd = app.add_subcommand(
      "capture",
      "Record a live session from a CyberGlove and a FASTRAK (crash-safe: commits at least "
      "every 100 ms; stops on --duration, Ctrl-C/SIGTERM, or Enter on a terminal)");
  cmd->add_option("--glove", st->options.glove_port, "CyberGlove serial port (/dev/ttyUSB0)");
  cmd->add_option("--glove-sensors", st->glove_sensors, "expected glove sensors, 18 or 22");
  cmd->add_option("--calibration", st->calibration,
                  "glove calibration JSON (pbdvr calibrate glove)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--tracker", st->options.tracker_port, "FASTRAK serial port (/dev/ttyUSB1)");
  cmd->add_option("--stations", st->stations, "FASTRAK receivers to record (1..4)");
  cmd->add_option("--duration", st->options.duration_s, "seconds to record (0: until stopped)");
  cmd->add_option("--scene", st->scene, "scene JSON whose objects go into the session")
      ->check(CLI::ExistingFile);
  cmd->add_option("--registration", st->registration,
                  "registration.json (pbdvr calibrate registration): world_from_transmitter "
                  "stored in the session's frames")
      ->check(CLI::ExistingFile);
  cmd->add_option("--subject", st->options.subject, "subject name stored in the session");
  cmd->add_option("-o,--output", st->out, "session file to write")->required();
  cmd->add_flag("--overwrite", st->options.overwrite, "replace an existing session file");
  st->options.Describe(st->registry, "capture");
  st->options.glove.Describe(st->registry, "glove");
  st->options.tracker.Describe(st->registry, "tracker");
  st->binding = std::make_unique<OptionBinding>(cmd, &st->registry);
  SetExamples(cmd,
              {"pbdvr emulate cyberglove --link glove --duration 4 & pbdvr emulate fastrak --link "
               "tracker --duration 4 & sleep 1; pbdvr capture --glove glove --tracker tracker "
               "--duration 1 -o take.db",
               "pbdvr validate take.db"},
              "",
              "With the emulators on pseudo-terminals (real devices: --glove /dev/ttyUSB0 "
              "--tracker /dev/ttyUSB1):");
  cmd->callback([st, &ctx] {
    st->binding->Resolve();
    auto& o = st->options;
    if (o.glove_port.empty() && o.tracker_port.empty()) {
      throw UsageError("give --glove and/or --tracker");
    }
    if (st->glove_sensors != 0) o.glove.sensors = st->glove_sensors;
    o.tracker.stations = st->stations;
    if (const std::string p = o.Check(); !p.empty()) throw UsageError(p);
    capture::CaptureSetup setup;
    if (!st->calibration.empty())
      setup.calibration = capture::ReadGloveCalibration(st->calibration);
    if (!st->scene.empty()) {
      setup.objects = scene::ToSessionObjects(scene::ReadScene(st->scene));
      setup.meta["scene"] = st->scene;
    }
    if (!st->registration.empty()) {
      setup.frames.push_back({"transmitter", "world", hand::ReadRegistration(st->registration)});
      setup.meta["registration"] = st->registration;
    }
    setup.meta["command"] = ctx.argv_line;

    g_capture_stop = 0;
    struct sigaction sa {};
    sa.sa_handler = OnCaptureSignal;
    ::sigaction(SIGINT, &sa, nullptr);
    ::sigaction(SIGTERM, &sa, nullptr);
    // A file-size limit must surface as a write error ("disk full"), not kill the process.
    ::signal(SIGXFSZ, SIG_IGN);
    const bool tty = Progress::Enabled();
    if (tty && ::isatty(STDIN_FILENO) == 1) Note("recording; press Enter or Ctrl-C to stop");
    bool drew = false;
    capture::CaptureResult r;
    try {
      r = capture::RunCapture(
          o, setup, st->out, [] { return g_capture_stop != 0 || EnterPressed(); },
          [&](const capture::CaptureStatus& s) {
            if (!tty) return;
            std::fprintf(stderr, "\r\033[K%s", s.Line().c_str());
            std::fflush(stderr);
            drew = true;
          });
    } catch (const Error& e) {
      if (drew) std::fputc('\n', stderr);
      throw;
    }
    if (drew) std::fputc('\n', stderr);
    fmt::print("{}\n", r.summary);
  });
}

}  // namespace pbdvr::cli
