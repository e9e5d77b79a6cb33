#include "pbdvr/hand/registration.h"

#include <cmath>

#include <fmt/format.h>
#include <Eigen/SVD>

#include "pbdvr/core/csv.h"
#include "pbdvr/core/error.h"
#include "pbdvr/core/json.h"
#include "pbdvr/core/options.h"

namespace pbdvr::hand {

std::string RegistrationOptions::Check() const {
  if (min_points < 3) return "registration.min_points must be at least 3";
  if (!(max_rms_residual_m > 0.0)) return "registration.max_rms_residual_m must be positive";
  return {};
}

void RegistrationOptions::Describe(OptionRegistry& r, std::string_view section) {
  r.Add(section, "min_points", &min_points, "fewest point pairs accepted (at least 3)");
  r.Add(section, "max_rms_residual_m", &max_rms_residual_m,
        "RMS residual above which the fit is reported as poor (m)");
}

RegistrationResult RegisterTransmitter(const RegistrationOptions& options,
                                       const std::vector<PointPair>& pairs) {
  if (auto why = options.Check(); !why.empty()) throw Error(why);
  const int n = static_cast<int>(pairs.size());
  if (n < options.min_points) {
    Fail("registration needs at least {} point pairs, got {}", options.min_points, n);
  }
  Eigen::Matrix3Xd src(3, n), dst(3, n);
  for (int i = 0; i < n; ++i) {
    if (!pairs[i].transmitter_m.allFinite() || !pairs[i].world_m.allFinite()) {
      Fail("registration: point pair {} is not finite", i + 1);
    }
    src.col(i) = pairs[i].transmitter_m;
    dst.col(i) = pairs[i].world_m;
  }
  // Degenerate sets leave the rotation undetermined: need two independent directions in both.
  for (const Eigen::Matrix3Xd* m : {&src, &dst}) {
    const Eigen::Matrix3Xd centred = m->colwise() - m->rowwise().mean();
    Eigen::JacobiSVD<Eigen::Matrix3Xd> svd(centred);
    const auto sv = svd.singularValues();
    if (!(sv(0) > 1e-9) || sv(1) < 1e-6 * sv(0)) {
      Fail("registration: the {} points are collinear or coincident",
           m == &src ? "tracker" : "world");
    }
  }
  RegistrationResult result;
  result.world_from_transmitter.matrix() = Eigen::umeyama(src, dst, false);
  double sum2 = 0.0;
  for (int i = 0; i < n; ++i) {
    const double r =
        (dst.col(i) - result.world_from_transmitter * Eigen::Vector3d(src.col(i))).norm();
    result.residuals_m.push_back(r);
    sum2 += r * r;
    result.max_residual_m = std::max(result.max_residual_m, r);
  }
  result.rms_residual_m = std::sqrt(sum2 / n);
  if (result.rms_residual_m > options.max_rms_residual_m) {
    result.status = RegistrationResult::Status::kPoorFit;
    result.message = fmt::format("RMS residual {:.4f} m exceeds {:.4f} m: check the point pairs",
                                 result.rms_residual_m, options.max_rms_residual_m);
  }
  result.summary = fmt::format(
      "{} point pairs, RMS residual {:.5f} m, max {:.5f} m{}", n, result.rms_residual_m,
      result.max_residual_m, result.status == RegistrationResult::Status::kOk ? "" : " (poor fit)");
  return result;
}

std::vector<PointPair> ReadPointPairs(const std::string& path) {
  const CsvTable t = ReadCsv(path);
  const char* names[] = {"tracker_x", "tracker_y", "tracker_z", "world_x", "world_y", "world_z"};
  int col[6];
  for (int k = 0; k < 6; ++k) col[k] = t.RequireColumn(names[k]);
  std::vector<PointPair> pairs;
  for (size_t r = 0; r < t.num_rows(); ++r) {
    PointPair p;
    for (int k = 0; k < 3; ++k) {
      p.transmitter_m(k) = t.Number(r, col[k]);
      p.world_m(k) = t.Number(r, col[3 + k]);
    }
    pairs.push_back(p);
  }
  if (pairs.empty()) Fail("{}: no point pairs", path);
  return pairs;
}

std::string RegistrationToJsonText(const RegistrationResult& r) {
  const Json j = {{"format", "pbdvr-registration"},
                  {"version", 1},
                  {"world_from_transmitter", PoseToJson(r.world_from_transmitter)},
                  {"points", r.residuals_m.size()},
                  {"rms_residual_m", r.rms_residual_m},
                  {"max_residual_m", r.max_residual_m},
                  {"residuals_m", r.residuals_m},
                  {"status", ToString(r.status)}};
  return j.dump(2) + "\n";
}

Eigen::Isometry3d ReadRegistration(const std::string& path) {
  const Json j = ReadJsonFile(path);
  return PoseFromJson(JsonRequire(j, "world_from_transmitter", path), path);
}

std::string_view ToString(RegistrationResult::Status status) {
  switch (status) {
    case RegistrationResult::Status::kOk:
      return "ok";
    case RegistrationResult::Status::kPoorFit:
      return "poor_fit";
  }
  return {};
}

}  // namespace pbdvr::hand
