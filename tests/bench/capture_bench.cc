// Sustained capture rates against the emulators on pseudo-terminals: the CyberGlove at 150
// records/s and a two-station FASTRAK at 120 measurement cycles/s (60 Hz per station), as in
// the thesis's rig. The rates depend on the machine's load (a loaded machine delays the
// emulators' own clocks), so they are measured here and never asserted in a test; the tests
// compare what was stored with what was sent (tests/capture/capture_faults_test.cc).
//
//   build/bench/capture_bench --benchmark_filter=Capture/5
//
// Counters: glove_hz and tracker_hz (per station) over the capture, measured from the stored
// sample times; dropped (records lost on the line) and gaps.

#include <unistd.h>

#include <filesystem>

#include <benchmark/benchmark.h>

#include "pbdvr/capture/capture.h"
#include "pbdvr/devices/emulator.h"
#include "pbdvr/session/session.h"

namespace {

using namespace pbdvr;

template <class S>
double RateHz(const std::vector<S>& s) {
  if (s.size() < 2) return 0;
  return static_cast<double>(s.size() - 1) /
         (static_cast<double>(s.back().t_ns - s.front().t_ns) * 1e-9);
}

void BM_Capture(benchmark::State& state) {
  const std::string dir = "/tmp/pbdvr-capture-bench-" + std::to_string(::getpid());
  std::filesystem::create_directories(dir);
  double glove_hz = 0, tracker_hz = 0, dropped = 0, gaps = 0;
  for (auto _ : state) {
    std::filesystem::remove(dir + "/s.db");
    devices::CyberGloveEmulator glove(dir + "/glove", {});
    devices::FastrakEmulatorOptions two;
    two.stations = 2;
    devices::FastrakEmulator tracker(dir + "/tracker", two);
    glove.Start();
    tracker.Start();
    capture::CaptureOptions o;
    o.glove_port = glove.port();
    o.tracker_port = tracker.port();
    o.tracker.stations = 2;
    o.duration_s = static_cast<double>(state.range(0));
    const auto r = capture::RunCapture(o, {}, dir + "/s.db", [] { return false; });
    const session::SessionReader s(dir + "/s.db");
    glove_hz = RateHz(s.GloveSamples());
    tracker_hz = 0.5 * (RateHz(s.TrackerSamples({}, std::nullopt, 1)) +
                        RateHz(s.TrackerSamples({}, std::nullopt, 2)));
    dropped = static_cast<double>(r.devices[0].stats.dropped_records +
                                  r.devices[1].stats.dropped_records);
    gaps = static_cast<double>(r.gaps.size());
  }
  state.counters["glove_hz"] = glove_hz;
  state.counters["tracker_hz"] = tracker_hz;
  state.counters["dropped"] = dropped;
  state.counters["gaps"] = gaps;
  std::filesystem::remove_all(dir);
}
BENCHMARK(BM_Capture)->Arg(5)->Arg(30)->Iterations(1)->Unit(benchmark::kSecond)->UseRealTime();

}  // namespace
