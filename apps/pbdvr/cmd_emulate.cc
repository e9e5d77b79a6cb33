// pbdvr emulate cyberglove|fastrak: a protocol-faithful device on a pseudo-terminal, with
// records from a replayed session or from the synthetic device models, and faults on demand.

#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <memory>
#include <thread>

#include <fmt/format.h>

#include "cli_options.h"
#include "pbdvr/core/error.h"
#include "pbdvr/core/progress.h"
#include "pbdvr/devices/emulator.h"
#include "pbdvr/session/session.h"
#include "pbdvr/synth/device_noise.h"
#include "pbdvr/synth/motion.h"

namespace pbdvr::cli {
namespace {

volatile sig_atomic_t g_emulate_stop = 0;
void OnEmulateSignal(int) { g_emulate_stop = 1; }

struct EmulateArgs {
  std::string link;
  std::string replay;
  int sensors = 0;  // 0: 22, or the replayed glove's count
  int stations = 1;
  bool left = false;
  bool glove_unplugged = false;
  double garbage_rate = 0;
  double drop_rate = 0;
  std::vector<std::string> variants;
  uint64_t seed = 1;
  double duration_s = 0;
  double silence_at_s = -1;
  double silence_for_s = 0;
  double unplug_at_s = -1;
  double reboot_delay_s = 2.5;
};

devices::EmulatorFaults Faults(const EmulateArgs& a) {
  devices::EmulatorFaults f;
  f.garbage_rate = a.garbage_rate;
  f.drop_rate = a.drop_rate;
  f.random_seed = a.seed;
  if (const std::string p = f.Check(); !p.empty()) throw UsageError(p);
  return f;
}

// Synthetic glove: the hand closes and opens every 4 s (fist posture), through the synth
// CyberGlove model (repeatability noise, quantisation through its default calibration).
devices::GloveSource SyntheticGlove(int sensors, uint64_t seed) {
  auto rng = std::make_shared<Rng>(Rng::Derive(seed, 71));
  synth::CyberGloveModel model;
  model.sensors = sensors;
  const auto calib = synth::DefaultGloveCalibration(1, sensors);
  return [rng, model, calib, sensors](int64_t t_ns) {
    const double t = static_cast<double>(t_ns) * 1e-9;
    const double closure = 0.5 - 0.5 * std::cos(2 * 3.141592653589793 * t / 4.0);
    std::vector<double> angles(static_cast<size_t>(sensors));
    for (int i = 0; i < sensors; ++i) {
      const int j = devices::cyberglove::SensorToAngleIndex(sensors, i);
      const bool flexion =
          (j >= 4 && j <= 9) || (j >= 11 && j <= 13) || (j >= 15 && j <= 17) || j == 1 || j == 2;
      angles[i] = flexion ? 1.2 * closure : 0.1 * closure;
    }
    return synth::MeasureGlove(angles, t_ns, 1, calib, model, *rng).raw;
  };
}

// Synthetic tracker: minimum-jerk reaches back and forth between two points (synth human
// motion model, tremor included), through the FASTRAK noise model.
devices::TrackerSource SyntheticTracker(uint64_t seed) {
  Rng rng = Rng::Derive(seed, 72);
  synth::MotionOptions mo;
  mo.dwell_s = 0.3;
  const std::vector<Eigen::Vector3d> out = {
      {0.30, -0.15, 0.10}, {0.40, 0.00, 0.25}, {0.30, 0.15, 0.10}};
  const std::vector<Eigen::Vector3d> back(out.rbegin(), out.rend());
  auto path =
      std::make_shared<std::vector<synth::MotionSample>>(synth::HumanMotion(out, 120.0, mo, rng));
  const auto ret = synth::HumanMotion(back, 120.0, mo, rng);
  path->insert(path->end(), ret.begin(), ret.end());
  auto noise = std::make_shared<Rng>(Rng::Derive(seed, 73));
  return [path, noise](int station, int64_t t_ns) {
    const size_t i = static_cast<size_t>(static_cast<double>(t_ns) * 1e-9 * 120.0) % path->size();
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    pose.translation() = (*path)[i].position_m + Eigen::Vector3d(0, 0.05 * (station - 1), 0);
    pose.linear() = (*path)[i].orientation.toRotationMatrix();
    const auto m = synth::MeasureTracker(pose, t_ns, station, synth::FastrakModel{}, *noise);
    return m.transmitter_from_receiver();
  };
}

devices::GloveSource ReplayGlove(const std::string& path, int* sensors) {
  const session::SessionReader r(path);
  auto samples = std::make_shared<std::vector<session::GloveSample>>(r.GloveSamples());
  if (samples->empty()) Fail("{}: no glove samples to replay", path);
  const int n = static_cast<int>(samples->front().raw.size());
  if (n != 18 && n != 22) Fail("{}: glove samples have {} raw values (18 or 22 expected)", path, n);
  if (*sensors != 0 && *sensors != n) {
    throw UsageError(fmt::format("--sensors {} but {} holds a {}-sensor glove", *sensors, path, n));
  }
  *sensors = n;
  const int64_t t0 = samples->front().t_ns;
  const int64_t span = std::max<int64_t>(samples->back().t_ns - t0, 1);
  return [samples, t0, span](int64_t t_ns) {
    const int64_t t = t0 + t_ns % span;
    auto it = std::lower_bound(samples->begin(), samples->end(), t,
                               [](const session::GloveSample& s, int64_t v) { return s.t_ns < v; });
    if (it == samples->end()) --it;
    return it->raw;
  };
}

devices::TrackerSource ReplayTracker(const std::string& path, int stations) {
  const session::SessionReader r(path);
  auto per = std::make_shared<std::vector<std::vector<session::TrackerSample>>>();
  for (int st = 1; st <= stations; ++st) {
    per->push_back(r.TrackerSamples({}, std::nullopt, st));
    if (per->back().empty()) {
      if (st == 1) Fail("{}: no tracker samples to replay", path);
      per->back() = per->front();  // more stations than recorded: repeat station 1
    }
  }
  return [per](int station, int64_t t_ns) {
    const auto& s = (*per)[static_cast<size_t>(station - 1)];
    const int64_t t0 = s.front().t_ns;
    const int64_t span = std::max<int64_t>(s.back().t_ns - t0, 1);
    const int64_t t = t0 + t_ns % span;
    auto it =
        std::lower_bound(s.begin(), s.end(), t,
                         [](const session::TrackerSample& x, int64_t v) { return x.t_ns < v; });
    if (it == s.end()) --it;
    return it->transmitter_from_receiver();
  };
}

void AddCommonOptions(CLI::App* cmd, EmulateArgs& a) {
  cmd->add_option("--link", a.link, "symlink to create at this path for the pseudo-terminal")
      ->required();
  cmd->add_option("--replay", a.replay, "session file whose samples the device replays (looped)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--garbage-rate", a.garbage_rate,
                  "probability per record of a burst of garbage bytes before it");
  cmd->add_option("--drop-rate", a.drop_rate, "probability per record of losing some of its bytes");
  cmd->add_option("--seed", a.seed, "random seed of faults and synthetic motion");
  cmd->add_option("--duration", a.duration_s, "stop after this many seconds (0: until Ctrl-C)");
  cmd->add_option("--silence-at", a.silence_at_s, "stop answering at this time, s");
  cmd->add_option("--silence-for", a.silence_for_s,
                  "answer again after this many seconds of silence (0: never)");
  cmd->add_option("--unplug-at", a.unplug_at_s, "disconnect for good at this time, s");
}

void Run(devices::Emulator& emu, const EmulateArgs& a, const std::string& what) {
  g_emulate_stop = 0;
  struct sigaction sa {};
  sa.sa_handler = OnEmulateSignal;
  ::sigaction(SIGINT, &sa, nullptr);
  ::sigaction(SIGTERM, &sa, nullptr);
  emu.Start();
  Note(fmt::format("emulating {} at {} ({}); Ctrl-C to stop", what, a.link, emu.port()));
  const auto t0 = std::chrono::steady_clock::now();
  bool silenced = false, resumed = false, unplugged = false;
  while (!g_emulate_stop) {
    const double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (a.duration_s > 0 && t >= a.duration_s) break;
    if (a.silence_at_s >= 0 && !silenced && t >= a.silence_at_s) {
      emu.SetSilent(true);
      silenced = true;
    }
    if (silenced && !resumed && a.silence_for_s > 0 && t >= a.silence_at_s + a.silence_for_s) {
      emu.SetSilent(false);
      resumed = true;
    }
    if (a.unplug_at_s >= 0 && !unplugged && t >= a.unplug_at_s) {
      emu.Unplug();
      unplugged = true;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  emu.Stop();
  const auto s = emu.stats();
  fmt::print("{}: sent {} records ({} damaged, {} garbage bursts), {} commands{}\n", what,
             s.records_sent, s.records_damaged, s.garbage_bursts, s.commands,
             s.forbidden.empty() ? "" : ", forbidden commands received: " + s.forbidden);
}

}  // namespace

void AddCommands_emulate(CLI::App& app, Context& ctx) {
  CLI::App* group = GetOrAddGroup(
      app, "emulate",
      "Emulate a CyberGlove or FASTRAK on a pseudo-terminal (real protocol, rates and faults)");
  SetExamples(group,
              {"pbdvr emulate cyberglove --link glove --duration 4 --garbage-rate 0.01 & pbdvr "
               "emulate fastrak --link tracker --duration 4 --drop-rate 0.01 & sleep 1; pbdvr "
               "capture --glove glove --tracker tracker --duration 1 -o faulty.db",
               "pbdvr info faulty.db"},
              "Without --duration an emulator runs until Ctrl-C.");
  {
    auto a = std::make_shared<EmulateArgs>();
    auto* cmd = group->add_subcommand("cyberglove", "Emulate a CyberGlove / CyberTouch");
    AddCommonOptions(cmd, *a);
    cmd->add_option("--sensors", a->sensors, "18 or 22 sensors (default 22 or the replay's)");
    cmd->add_flag("--left", a->left, "a left-handed glove");
    cmd->add_flag("--glove-unplugged", a->glove_unplugged,
                  "the glove is not connected to its interface unit");
    cmd->add_option("--variant", a->variants,
                    "protocol variants: ack3 (3-byte acknowledgements), caret-stop (stops on the "
                    "text ^c), caret-reboot (answers a reboot with the text ^R)");
    cmd->add_option("--reboot-delay", a->reboot_delay_s, "time a reboot takes, s");
    SetExamples(
        cmd,
        {"pbdvr emulate cyberglove --link glove --sensors 18 --garbage-rate 0.01 --duration 3 & "
         "sleep 1; pbdvr capture --glove glove --glove-sensors 18 --duration 1 -o glove.db"},
        "Without --duration it runs until Ctrl-C.");
    cmd->callback([a] {
      devices::CyberGloveEmulatorOptions o;
      devices::GloveSource source;
      int sensors = a->sensors;
      if (sensors != 0 && sensors != 18 && sensors != 22)
        throw UsageError("--sensors must be 18 or 22");
      if (!a->replay.empty()) source = ReplayGlove(a->replay, &sensors);
      o.sensors = sensors == 0 ? 22 : sensors;
      if (!source) source = SyntheticGlove(o.sensors, a->seed);
      o.right_handed = !a->left;
      o.glove_connected = !a->glove_unplugged;
      o.reboot_delay_s = a->reboot_delay_s;
      for (const auto& v : a->variants) {
        if (v == "ack3")
          o.ack_three_bytes = true;
        else if (v == "caret-stop")
          o.caret_stop = true;
        else if (v == "caret-reboot")
          o.caret_reboot = true;
        else
          throw UsageError(
              fmt::format("unknown --variant '{}' (ack3, caret-stop, caret-reboot)", v));
      }
      if (const std::string p = o.Check(); !p.empty()) throw UsageError(p);
      devices::CyberGloveEmulator emu(a->link, o, Faults(*a), source);
      Run(emu, *a, fmt::format("CyberGlove ({} sensors)", o.sensors));
    });
  }
  {
    auto a = std::make_shared<EmulateArgs>();
    auto* cmd = group->add_subcommand("fastrak", "Emulate a Polhemus FASTRAK");
    AddCommonOptions(cmd, *a);
    cmd->add_option("--stations", a->stations, "receivers plugged in (1..4)");
    cmd->add_option("--variant", a->variants, "protocol variants (none for the FASTRAK)");
    SetExamples(cmd,
                {"pbdvr emulate fastrak --link tracker --stations 2 --duration 3 & sleep 1; pbdvr "
                 "capture --tracker tracker --stations 2 --duration 1 -o tracker.db"},
                "Without --duration it runs until Ctrl-C.");
    cmd->callback([a] {
      if (!a->variants.empty()) throw UsageError("the FASTRAK emulator has no protocol variants");
      devices::FastrakEmulatorOptions o;
      o.stations = a->stations;
      if (const std::string p = o.Check(); !p.empty()) throw UsageError(p);
      devices::TrackerSource source =
          a->replay.empty() ? SyntheticTracker(a->seed) : ReplayTracker(a->replay, a->stations);
      devices::FastrakEmulator emu(a->link, o, Faults(*a), source);
      Run(emu, *a, fmt::format("FASTRAK ({} station{})", o.stations, o.stations > 1 ? "s" : ""));
    });
  }
  (void)ctx;
}

}  // namespace pbdvr::cli
