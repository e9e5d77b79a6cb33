#pragma once
// Per-user glove calibration (thesis 2.1.1: gains and offsets of the raw values, "generally
// required for each user"): the user holds a few known postures; for each sensor a
// least-squares line raw = offset + angle / gain through all samples of all postures gives
// angle = (raw - offset) * gain. The calibration file format is in datasets/README.md.

#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "pbdvr/core/options.h"
#include "pbdvr/devices/cyberglove_driver.h"
#include "pbdvr/devices/cyberglove_protocol.h"

namespace pbdvr::capture {

struct Posture {
  std::string name;                // "flat"
  std::string instruction;         // what to tell the user
  std::vector<double> angles_rad;  // 22-sensor order (right hand)
};

// Flat hand, fist, thumb out, fingers spread, wrist flexed, wrist to the side: every sensor
// takes at least two different angles across them.
const std::vector<Posture>& StandardPostures();

struct CalibrationFitOptions {
  double min_raw_range = 3.0;  // a sensor whose typical raw value moves less than this between
                               // postures that should move it is reported (glove not worn?)
  std::string Check() const;
};

struct CalibrationFit {
  devices::cyberglove::Calibration calibration;
  std::vector<double> rms_residual_rad;  // per sensor, over all samples
  double rms_residual_rad_all = 0;
  std::string summary;
};

// samples[k] holds the raw records taken while posture k was held. Throws pbdvr::Error naming
// the sensor and postures when a sensor cannot be fitted.
CalibrationFit FitGloveCalibration(int sensors, bool right_handed,
                                   const std::vector<Posture>& postures,
                                   const std::vector<std::vector<std::vector<uint8_t>>>& samples,
                                   const CalibrationFitOptions& options = {});

struct GloveCalibrationOptions {
  double settle_s = 0.5;  // time to settle into a posture before recording
  double hold_s = 1.0;    // recording time per posture
  CalibrationFitOptions fit;
  std::string Check() const;
  void Describe(OptionRegistry& registry, std::string_view section);
};

// The guided session on an opened glove: for each posture calls prompt(posture, k) (which
// tells the user and returns when the user is ready), waits settle_s, records hold_s, fits.
CalibrationFit CalibrateGlove(devices::CyberGloveDriver& driver,
                              const GloveCalibrationOptions& options,
                              const std::vector<Posture>& postures,
                              const std::function<void(const Posture&, size_t)>& prompt);

// Calibration files (JSON, datasets/README.md). Reading validates every field and names the
// file and field at fault.
void WriteGloveCalibration(const std::string& path, const devices::cyberglove::Calibration& c,
                           const CalibrationFit* fit = nullptr);
devices::cyberglove::Calibration ReadGloveCalibration(const std::string& path);

}  // namespace pbdvr::capture
