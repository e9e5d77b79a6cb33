#pragma once
// What the device emulators (`pbdvr emulate`) send: synthetic motion through the device models,
// a replayed session, or the calibration postures of `pbdvr calibrate glove`. Every source runs
// on the time since the device sent its first record, not since the emulator started, so that a
// capture or a calibration started at any moment sees the replay or the posture sequence from
// its beginning (the rehearsal of the capture flow in README.md depends on it).

#include <cstdint>
#include <string>

#include "pbdvr/devices/cyberglove_protocol.h"
#include "pbdvr/devices/emulator.h"

namespace pbdvr::synth {

// The hand closes and opens every 4 s (fist posture), through the synthetic CyberGlove model
// (repeatability noise, quantisation through its default calibration).
devices::GloveSource SyntheticGloveSource(int sensors, uint64_t random_seed);
// Minimum-jerk reaches back and forth between two points (tremor included), through the
// FASTRAK noise model.
devices::TrackerSource SyntheticTrackerSource(uint64_t random_seed);

struct ReplayedGlove {
  devices::GloveSource source;  // the session's raw records, looped
  int sensors = 0;
  devices::cyberglove::Calibration calibration;  // the session's, for the posture source
};
// A session's glove records. `sensors` 0 takes the session's count; another count than the
// session's throws CheckReplaySensors' message. Throws naming the file when it has no usable
// glove samples.
ReplayedGlove ReplayGloveSource(const std::string& session_path, int sensors);
// Empty when `sensors` is 0 or the `session_sensors` of the glove in `session_path`, else the
// one-line message.
std::string CheckReplaySensors(int sensors, const std::string& session_path, int session_sensors);
// A session's tracker records of stations 1..stations, looped; a station the session lacks
// repeats station 1.
devices::TrackerSource ReplayTrackerSource(const std::string& session_path, int stations);

// The standard calibration postures (capture::StandardPostures) held in turn for hold_s each,
// then again from the first, as an ideal glove with `calibration` reports them. A calibration
// run against it (`pbdvr calibrate glove` with settle_s + hold_s = hold_s) recovers
// `calibration` up to the raw byte's quantisation.
devices::GloveSource PostureGloveSource(const devices::cyberglove::Calibration& calibration,
                                        int sensors, double hold_s);
// Empty when PostureGloveSource takes `hold_s` (in (0, 120] s), else the one-line message.
std::string CheckPostureHold(double hold_s);

}  // namespace pbdvr::synth
