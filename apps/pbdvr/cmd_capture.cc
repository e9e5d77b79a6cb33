// pbdvr capture: live recording from a CyberGlove and a FASTRAK to a crash-safe session file.

#include <poll.h>
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <memory>
#include <thread>

#include <fmt/format.h>

#include "cli_options.h"
#include "pbdvr/capture/capture.h"
#include "pbdvr/capture/glove_calibration.h"
#include "pbdvr/core/error.h"
#include "pbdvr/core/progress.h"
#include "pbdvr/hand/registration.h"
#include "pbdvr/scene/scene.h"
#include "pbdvr/session/session.h"
#include "pbdvr/viewer/live.h"
#include "pbdvr/viewer/server.h"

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

// The capture's Options are checked in the callback, after the plain flags (--glove-sensors,
// --stations) are applied and the missing-device case has its own message; the fixture task is
// checked only with --fixtures, which names its aid. The others are checked on Resolve().
struct CaptureState : Flags {
  capture::CaptureOptions options;
  std::string out, calibration, scene, registration;
  int glove_sensors = 0;
  int stations = 1;
  std::vector<int> view_port;  // --view [PORT]: given once, empty = a free port
  std::string view_host = "127.0.0.1";
  bool no_open = false;
  std::string fixtures;  // --fixtures FIXTURE: the peg-in-hole task of thesis ch. 6
  guidance::FixtureTaskOptions fixture_task;
  viewer::LiveSetup live;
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
  cmd->add_option("--view", st->view_port,
                  "live view in the browser while recording, on PORT (none or 0: a free one, "
                  "printed with its access token); the recording never waits on it")
      ->expected(0, 1);
  cmd->add_option("--view-host", st->view_host, "address the live view binds (127.0.0.1)");
  cmd->add_flag("--no-open", st->no_open, "with --view: do not launch a browser");
  cmd->add_option("--fixtures", st->fixtures,
                  "run the peg-in-hole task of thesis ch. 6 with this aid (none, vibration, "
                  "color, sound, a+b) on the --scene's peg and container: grasps, releases, "
                  "object poses and trial events are written to the session (needs --scene, "
                  "--subject; --fixtures.* below)");
  st->fixture_task.Describe(st->registry, "fixtures");
  st->registry.Add("view", "head_station", &st->live.head_station,
                   "with --view: the camera follows this tracker station (0: mouse only)");
  st->Alias("view.head_station", "view.head-station");
  st->registry.Add("view", "frame_rate_hz", &st->live.frame_rate_hz,
                   "with --view: most frames per second sent to the page");
  st->Add(st->live.view.hand, "hand");
  st->Add(st->live.view.grasp, "grasp");
  st->options.Describe(st->registry, "capture");
  st->options.glove.Describe(st->registry, "glove");
  st->options.tracker.Describe(st->registry, "tracker");
  st->Bind(cmd);
  SetExamples(
      cmd,
      {"pbdvr emulate cyberglove --link glove --duration 4 & pbdvr emulate fastrak --link "
       "tracker --duration 4 & sleep 1; pbdvr capture --glove glove --tracker tracker "
       "--duration 1 -o take.db",
       "pbdvr validate take.db", "pbdvr synth ch6-devices --seed 2 --subject s01 -o ch6.db",
       "pbdvr emulate cyberglove --link glove6 --replay ch6.db --duration 17 & pbdvr emulate "
       "fastrak --link tracker6 --replay ch6.db --duration 17 & sleep 1; pbdvr capture --glove "
       "glove6 --tracker tracker6 --scene datasets/scenes/ch6-peg-in-hole.json --subject s01 "
       "--fixtures sound --duration 13.9 -o s01.db",
       "pbdvr fixtures trials s01.db -o trials.csv"},
      "The last three rehearse the peg-in-hole task of thesis ch. 6 (one task per capture; "
      "docs/capture.md): a\nrecorded subject replayed by the emulators, grasps and trial events "
      "computed while recording\n(add --view for the live page: zone, colour, tone).",
      "With the emulators on pseudo-terminals (real devices: --glove /dev/ttyUSB0 "
      "--tracker /dev/ttyUSB1):");
  const auto cmd_view_given = [cmd](const std::shared_ptr<CaptureState>&) {
    return cmd->count("--view") > 0;
  };
  cmd->callback([st, &ctx, cmd, cmd_view_given] {
    st->Resolve();
    auto& o = st->options;
    if (o.glove_port.empty() && o.tracker_port.empty()) {
      throw UsageError("give --glove and/or --tracker");
    }
    if (st->glove_sensors != 0) o.glove.sensors = st->glove_sensors;
    o.tracker.stations = st->stations;
    RequireValid(o.Check());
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
    const bool fixtures = cmd->count("--fixtures") > 0;
    if (fixtures) {
      if (st->scene.empty()) throw UsageError("--fixtures needs --scene (the peg and container)");
      if (o.subject.empty())
        throw UsageError("--fixtures needs --subject (fixtures trials reads it)");
      if (o.glove_port.empty() || o.tracker_port.empty())
        throw UsageError("--fixtures needs --glove and --tracker (the virtual hand)");
      st->fixture_task.fixture = st->fixtures;
      RequireValid(st->fixture_task.Check());
      st->live.fixtures = st->fixture_task;
      st->live.record = true;
      // One attempt after another: the peg goes back to its start after each release.
      if (st->live.view.grasp.return_after_release_s == 0)
        st->live.view.grasp.return_after_release_s = 1.0;
      setup.meta["experiment"] = std::to_string(st->fixture_task.experiment);
    }

    // The live view: everything it needs is checked and served before the devices start.
    const bool view = cmd_view_given(st);
    if (view || fixtures) RequireValid(st->live.Check());
    std::unique_ptr<viewer::ViewerServer> server;
    std::unique_ptr<capture::SampleTap> tap;
    std::unique_ptr<viewer::LiveView> live;
    if (view || fixtures) {
      auto& L = st->live;
      if (L.head_station < 0 || L.head_station > st->stations)
        throw UsageError(fmt::format("--view.head-station {}: not one of the {} stations (1..{})",
                                     L.head_station, st->stations, st->stations));
      if (L.head_station > 0 && o.tracker_port.empty())
        throw UsageError("--view.head-station needs --tracker");
      L.stations = o.tracker_port.empty() ? 0 : st->stations;
      if (!st->scene.empty()) {
        L.scene = scene::ReadScene(st->scene);
        L.scene_source = st->scene;
        // The live environment's grasps and releases go into the session with the samples
        // (the events `pbdvr grasping --recompute` finds in them), as a demonstration in the
        // thesis's environment leaves its grasps in the log.
        L.record = true;
      }
      if (!setup.frames.empty()) L.world_from_transmitter = setup.frames.front().parent_from_name;
    }
    if (fixtures) (void)viewer::LiveFixtureTask(st->live);  // refused before the devices start
    if (view) {
      auto& L = st->live;
      viewer::ServerOptions so;
      so.host = st->view_host;
      so.port = st->view_port.empty() ? 0 : st->view_port.front();
      so.token = viewer::RandomToken();
      so.live = true;
      server = std::make_unique<viewer::ViewerServer>(
          so, viewer::ReadBundle(viewer::FindBundleDir()), viewer::LiveSceneDocument(L, so.token));
      server->Start();
      tap = std::make_unique<capture::SampleTap>();
      auto* srv = server.get();
      live = std::make_unique<viewer::LiveView>(
          L, tap.get(), [srv](const std::string& m, bool frame) { srv->Broadcast(m, frame); },
          [srv](Json& status) {
            const viewer::LiveStats ls = srv->live_stats();
            status["clients"] = ls.clients;
            if (ls.acks > 0) {
              status["latency_ms"] = {
                  {"median", ls.Median()}, {"max", ls.Max()}, {"acks", ls.acks}};
            }
          });
      fmt::print("pbdvr capture: live view on port {}\n{}\n", server->port(), server->url());
      std::fflush(stdout);
      if (!st->no_open) viewer::TryOpenBrowser(server->url());
      live->Start();
    } else if (fixtures) {
      tap = std::make_unique<capture::SampleTap>();
      live =
          std::make_unique<viewer::LiveView>(st->live, tap.get(), [](const std::string&, bool) {});
      live->Start();
    }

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
          },
          tap.get());
    } catch (const Error& e) {
      if (drew) std::fputc('\n', stderr);
      throw;
    }
    if (drew) std::fputc('\n', stderr);
    fmt::print("{}\n", r.summary);
    if (live) live->Stop();
    if (fixtures) {
      // The last rows (a release confirmed at the end) after the capture closed its file: one
      // more transaction.
      const capture::DerivedRows rows = tap->TakeDerived(true);
      if (!rows.empty()) {
        auto w = session::SessionWriter::Append(st->out);
        for (const auto& e : rows.events) w->AddEvent(e);
        for (const auto& p : rows.poses) w->AddObjectPose(p);
        w->Close();
      }
      if (tap->dropped() > 0) {
        Warn(fmt::format(
            "{} samples were not seen by the live environment (it fell behind): the grasp and "
            "trial events in {} may differ from what `pbdvr grasping` finds on its samples",
            tap->dropped(), st->out));
      }
      const auto* m = live->fixture_monitor();
      int successes = 0;
      for (const auto& a : m->attempts()) successes += a.success;
      fmt::print("fixtures: {} attempts ({} successes, {} errors) with aid {}\n",
                 m->attempts().size(), successes,
                 static_cast<int>(m->attempts().size()) - successes, m->task().fixture);
    }
    if (live && server) {
      const viewer::LiveStats ls = server->live_stats();
      int grasps = 0;
      const auto events = live->events();
      for (const auto& e : events) grasps += e.kind == "grasp";
      std::string latency = "no frame acknowledged by a page";
      if (ls.acks > 0) {
        latency = fmt::format(
            "latency from sample arrival to frame on screen: median {:.1f} ms, "
            "max {:.1f} ms over {} frames",
            ls.Median(), ls.Max(), ls.acks);
      }
      std::vector<double> sent = live->send_latency_ms();
      if (!sent.empty()) {
        std::sort(sent.begin(), sent.end());
        latency += fmt::format(" (of which arrival to sent: median {:.1f} ms, max {:.1f} ms)",
                               sent[sent.size() / 2], sent.back());
      }
      fmt::print(
          "live view: {} frames sent, {} grasps and {} releases online, {} samples not "
          "shown (viewer behind); {}\n",
          live->frames_sent(), grasps, static_cast<int>(events.size()) - grasps, tap->dropped(),
          latency);
      // The last events and status were handed to the server: a moment for it to write them
      // before it closes the pages' sockets.
      std::this_thread::sleep_for(std::chrono::milliseconds(300));
      server->Stop();
    }
  });
}

}  // namespace pbdvr::cli
