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
#include "pbdvr/synth/emulator_sources.h"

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
  double postures_hold_s = 1.5;  // with --postures: hold each calibration posture this long
};

devices::EmulatorFaults Faults(const EmulateArgs& a) {
  devices::EmulatorFaults f;
  f.garbage_rate = a.garbage_rate;
  f.drop_rate = a.drop_rate;
  f.random_seed = a.seed;
  if (const std::string p = f.Check(); !p.empty()) throw UsageError(p);
  return f;
}

void AddCommonOptions(CLI::App* cmd, EmulateArgs& a) {
  cmd->add_option("--link", a.link, "symlink to create at this path for the pseudo-terminal")
      ->required();
  cmd->add_option("--replay", a.replay,
                  "session file whose samples the device replays (looped, from its first record)")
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

void RunEmulator(devices::Emulator& emu, const EmulateArgs& a, const std::string& what) {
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
    CLI::Option* postures =
        cmd->add_option(
               "--postures", a->postures_hold_s,
               "hold the postures of `pbdvr calibrate glove` in turn, this many seconds each "
               "(its settle_s + hold_s, 1.5 by default), through the --replay session's "
               "glove calibration or the nominal one")
            ->expected(0, 1)
            ->default_str("1.5");
    SetExamples(
        cmd,
        {"pbdvr emulate cyberglove --link glove --sensors 18 --garbage-rate 0.01 --duration 3 & "
         "sleep 1; pbdvr capture --glove glove --glove-sensors 18 --duration 1 -o glove.db"},
        "Without --duration it runs until Ctrl-C.");
    cmd->callback([a, postures] {
      devices::CyberGloveEmulatorOptions o;
      devices::GloveSource source;
      int sensors = a->sensors;
      if (sensors != 0 && sensors != 18 && sensors != 22)
        throw UsageError("--sensors must be 18 or 22");
      devices::cyberglove::Calibration calibration;
      if (!a->replay.empty()) {
        // Read with any count, then compared here: the count was typed (a usage error).
        auto replayed = synth::ReplayGloveSource(a->replay, 0);
        RequireValid(synth::CheckReplaySensors(sensors, a->replay, replayed.sensors));
        sensors = replayed.sensors;
        source = std::move(replayed.source);
        calibration = replayed.calibration;
      }
      o.sensors = sensors == 0 ? 22 : sensors;
      if (a->replay.empty()) {
        calibration = devices::cyberglove::Calibration::Default(o.sensors);
        calibration.right_handed = !a->left;
      }
      if (postures->count() > 0) {  // the source refuses a hold time that is not positive
        RequireValid(synth::CheckPostureHold(a->postures_hold_s));
        source = synth::PostureGloveSource(calibration, o.sensors, a->postures_hold_s);
      } else if (!source) {
        source = synth::SyntheticGloveSource(o.sensors, a->seed);
      }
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
      RunEmulator(emu, *a, fmt::format("CyberGlove ({} sensors)", o.sensors));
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
      devices::TrackerSource source = a->replay.empty()
                                          ? synth::SyntheticTrackerSource(a->seed)
                                          : synth::ReplayTrackerSource(a->replay, a->stations);
      devices::FastrakEmulator emu(a->link, o, Faults(*a), source);
      RunEmulator(emu, *a,
                  fmt::format("FASTRAK ({} station{})", o.stations, o.stations > 1 ? "s" : ""));
    });
  }
  (void)ctx;
}

}  // namespace pbdvr::cli
