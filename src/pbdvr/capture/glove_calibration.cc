#include "pbdvr/capture/glove_calibration.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>
#include <Eigen/Dense>

#include "pbdvr/core/error.h"
#include "pbdvr/core/json.h"

namespace pbdvr::capture {
namespace cg = devices::cyberglove;
namespace {

// Interquartile mean of sensor i's raw values over the records of one posture: the mean of the
// middle half. Robust like a median to records from a hand still moving into or out of the
// posture (up to a quarter at each end), and, unlike a median of integer bytes, it keeps the
// sub-unit resolution that sensor noise gives the mean of quantised values.
double RobustRaw(const std::vector<std::vector<uint8_t>>& records, int i) {
  std::vector<double> v;
  v.reserve(records.size());
  for (const auto& raw : records) v.push_back(raw[static_cast<size_t>(i)]);
  std::sort(v.begin(), v.end());
  const size_t lo = v.size() / 4, hi = v.size() - v.size() / 4;  // [lo, hi) is never empty
  double sum = 0;
  for (size_t k = lo; k < hi; ++k) sum += v[k];
  return sum / static_cast<double>(hi - lo);
}

}  // namespace

const std::vector<Posture>& StandardPostures() {
  static const std::vector<Posture> postures = [] {
    auto zeros = [] { return std::vector<double>(cg::kNumAngles, 0.0); };
    std::vector<Posture> p;
    p.push_back({"flat", "hand flat on the table, fingers together, thumb alongside", zeros()});
    auto fist = zeros();
    fist[0] = 0.6;  // thumb rotation
    fist[1] = 0.5;  // thumb MCP
    fist[2] = 0.6;  // thumb IP
    fist[3] = 0.2;  // thumb abduction
    for (int mcp : {4, 7, 11, 15}) {
      fist[mcp] = 1.4;
      fist[mcp + 1] = 1.6;
      fist[mcp + 2] = 1.1;
    }
    fist[19] = 0.3;  // palm arch
    p.push_back({"fist", "closed fist, thumb over the middle finger", fist});
    auto thumb = zeros();
    thumb[0] = 0.3;
    thumb[3] = 0.9;
    p.push_back({"thumb out", "hand flat, thumb stretched out to the side", thumb});
    auto spread = zeros();
    for (int abd : {10, 14, 18}) spread[abd] = 0.35;
    p.push_back({"spread", "hand flat, fingers spread as wide as possible", spread});
    auto wrist = zeros();
    wrist[19] = 0.6;
    wrist[20] = 0.8;
    p.push_back({"wrist flexed", "fingers straight, palm cupped, wrist bent down", wrist});
    auto yaw = zeros();
    yaw[21] = 0.35;
    p.push_back({"wrist yaw", "hand flat, wrist turned towards the little finger", yaw});
    return p;
  }();
  return postures;
}

std::string CalibrationFitOptions::Check() const {
  if (!(min_raw_range >= 0)) return "min_raw_range must be >= 0";
  return {};
}

CalibrationFit FitGloveCalibration(int sensors, bool right_handed,
                                   const std::vector<Posture>& postures,
                                   const std::vector<std::vector<std::vector<uint8_t>>>& samples,
                                   const CalibrationFitOptions& options) {
  if (sensors != 18 && sensors != 22)
    Fail("glove calibration: {} sensors (18 or 22 expected)", sensors);
  if (postures.size() != samples.size())
    Fail("glove calibration: postures and samples differ in number");
  if (postures.size() < 2) Fail("glove calibration needs at least two postures");
  for (size_t k = 0; k < samples.size(); ++k) {
    if (samples[k].empty())
      Fail("glove calibration: no records while holding '{}'", postures[k].name);
    for (const auto& raw : samples[k]) {
      if (static_cast<int>(raw.size()) != sensors) {
        Fail("glove calibration: a record of '{}' has {} sensor values, not {}", postures[k].name,
             raw.size(), sensors);
      }
    }
  }
  static const int kMirrored[] = {3, 10, 14, 18, 21};
  CalibrationFit fit;
  fit.calibration.offset.resize(static_cast<size_t>(sensors));
  fit.calibration.gain.resize(static_cast<size_t>(sensors));
  fit.calibration.right_handed = right_handed;
  fit.rms_residual_rad.resize(static_cast<size_t>(sensors));
  double total_sq = 0;
  size_t total_n = 0;
  for (int i = 0; i < sensors; ++i) {
    const int j = cg::SensorToAngleIndex(sensors, i);
    double sign = 1;
    if (!right_handed) {
      for (int m : kMirrored) sign = m == j ? -1 : sign;
    }
    // Postures with the lowest and highest angle: their mean raw values must differ.
    size_t lo = 0, hi = 0;
    for (size_t k = 0; k < postures.size(); ++k) {
      if (postures[k].angles_rad[j] < postures[lo].angles_rad[j]) lo = k;
      if (postures[k].angles_rad[j] > postures[hi].angles_rad[j]) hi = k;
    }
    if (postures[hi].angles_rad[j] - postures[lo].angles_rad[j] < 1e-6) {
      Fail(
          "glove calibration: sensor {} takes the same angle in every posture; add a posture "
          "that moves it",
          i);
    }
    // One row per posture, its interquartile-mean raw value: a hand still moving into a
    // posture, or already leaving it, when the recording window opens or closes spoils a few
    // records and not the line (a mean over all records let those pull the gain by 10%).
    const auto k_count = static_cast<Eigen::Index>(samples.size());
    Eigen::MatrixXd a(k_count, 2);
    Eigen::VectorXd y(k_count);
    for (size_t k = 0; k < samples.size(); ++k) {
      a(static_cast<Eigen::Index>(k), 0) = 1.0;
      a(static_cast<Eigen::Index>(k), 1) = sign * postures[k].angles_rad[j];  // what it sees
      y(static_cast<Eigen::Index>(k)) = RobustRaw(samples[k], i);
    }
    const double mean_lo = y(static_cast<Eigen::Index>(lo));
    const double mean_hi = y(static_cast<Eigen::Index>(hi));
    if (std::abs(mean_hi - mean_lo) < options.min_raw_range) {
      Fail(
          "glove calibration: sensor {} barely changed between '{}' and '{}' (raw {:.1f} vs "
          "{:.1f}): is the glove worn and were the postures held?",
          i, postures[lo].name, postures[hi].name, mean_lo, mean_hi);
    }
    const Eigen::Vector2d coef = a.colPivHouseholderQr().solve(y);
    const double offset = coef(0), slope = coef(1);  // raw = offset + slope * angle
    fit.calibration.offset[i] = offset;
    fit.calibration.gain[i] = 1.0 / slope;
    // The residual is over every sample, so that a posture not held shows in it.
    size_t n = 0;
    double sq = 0;
    for (size_t k = 0; k < samples.size(); ++k) {
      const double predicted = offset + slope * sign * postures[k].angles_rad[j];
      for (const auto& raw : samples[k]) {
        const double r = (raw[i] - predicted) / slope;
        sq += r * r;
        ++n;
      }
    }
    fit.rms_residual_rad[i] = std::sqrt(sq / static_cast<double>(n));
    total_sq += sq;
    total_n += n;
  }
  fit.rms_residual_rad_all = std::sqrt(total_sq / static_cast<double>(total_n));
  fit.summary = fmt::format("fitted {} sensors from {} postures: rms residual {:.2f} deg", sensors,
                            postures.size(), fit.rms_residual_rad_all * 180 / M_PI);
  return fit;
}

std::string GloveCalibrationOptions::Check() const {
  if (!(settle_s >= 0 && settle_s <= 60)) return "settle_s must be in [0, 60]";
  if (!(hold_s > 0 && hold_s <= 60)) return "hold_s must be in (0, 60]";
  return fit.Check();
}

void GloveCalibrationOptions::Describe(OptionRegistry& r, std::string_view section) {
  r.Add(section, "settle_s", &settle_s, "time to settle into each posture before recording, s");
  r.Add(section, "hold_s", &hold_s, "recording time per posture, s");
  r.Add(section, "min_raw_range", &fit.min_raw_range,
        "least change of a sensor's raw value (interquartile mean) between postures that move it");
}

CalibrationFit CalibrateGlove(devices::CyberGloveDriver& driver,
                              const GloveCalibrationOptions& options,
                              const std::vector<Posture>& postures,
                              const std::function<void(const Posture&, size_t)>& prompt) {
  if (const std::string p = options.Check(); !p.empty()) throw Error(p);
  std::vector<std::vector<std::vector<uint8_t>>> samples(postures.size());
  std::vector<cg::Record> records;
  for (size_t k = 0; k < postures.size(); ++k) {
    if (prompt) prompt(postures[k], k);
    const int64_t settle_end =
        devices::MonotonicNs() + static_cast<int64_t>(options.settle_s * 1e9);
    // Reads never wait past a window's end and the hold follows the settle on the clock, so
    // that without prompts (an emulator holding the postures) the windows keep their schedule.
    auto read_until = [&](int64_t end_ns, std::vector<std::vector<uint8_t>>* keep) {
      for (int64_t now = devices::MonotonicNs(); now < end_ns; now = devices::MonotonicNs()) {
        records.clear();
        driver.Read(static_cast<int>(std::min<int64_t>(20, (end_ns - now) / 1'000'000 + 1)),
                    &records);
        if (keep) {
          for (const auto& r : records) keep->push_back(r.raw);
        }
      }
    };
    read_until(settle_end, nullptr);
    read_until(settle_end + static_cast<int64_t>(options.hold_s * 1e9), &samples[k]);
  }
  return FitGloveCalibration(driver.identity().sensors, driver.identity().right_handed, postures,
                             samples, options.fit);
}

void WriteGloveCalibration(const std::string& path, const cg::Calibration& c,
                           const CalibrationFit* fit) {
  Json j;
  j["format"] = "pbdvr-glove-calibration";
  j["version"] = 1;
  j["sensors"] = c.offset.size();
  j["right_handed"] = c.right_handed;
  j["offset"] = c.offset;
  j["gain"] = c.gain;
  if (fit) j["rms_residual_rad"] = fit->rms_residual_rad;
  WriteJsonFile(path, j);
}

cg::Calibration ReadGloveCalibration(const std::string& path) {
  const Json j = ReadJsonFile(path);
  if (!j.is_object()) FailAt(path, -1, "", "not a glove calibration (a JSON object is expected)");
  if (j.value("format", std::string()) != "pbdvr-glove-calibration") {
    FailAt(path, -1, "format", "must be \"pbdvr-glove-calibration\"");
  }
  if (!j.contains("version") || !j["version"].is_number_integer() || j["version"].get<int>() != 1) {
    FailAt(path, -1, "version", "must be 1");
  }
  const Json& s = JsonRequire(j, "sensors", path);
  if (!s.is_number_integer() || (s.get<int>() != 18 && s.get<int>() != 22)) {
    FailAt(path, -1, "sensors", "must be 18 or 22");
  }
  const int sensors = s.get<int>();
  cg::Calibration c;
  c.right_handed = j.value("right_handed", true);
  for (const char* key : {"offset", "gain"}) {
    const Json& a = JsonRequire(j, key, path);
    if (!a.is_array() || static_cast<int>(a.size()) != sensors) {
      FailAt(path, -1, key, fmt::format("must be an array of {} numbers", sensors));
    }
    std::vector<double>& out = std::string(key) == "offset" ? c.offset : c.gain;
    for (size_t i = 0; i < a.size(); ++i) {
      const std::string field = fmt::format("{}[{}]", key, i);
      if (!a[i].is_number()) FailAt(path, -1, field, "must be a number");
      const double v = a[i].get<double>();
      if (!std::isfinite(v)) FailAt(path, -1, field, "must be finite");
      if (std::string(key) == "gain" && v == 0.0) FailAt(path, -1, field, "gain must not be zero");
      out.push_back(v);
    }
  }
  return c;
}

}  // namespace pbdvr::capture
