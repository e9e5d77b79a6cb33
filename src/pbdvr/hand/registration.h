#pragma once
// Tracker-to-world registration (thesis section 3.1: the Polhemus frame must be matched with the
// virtual environment's): world_from_transmitter from corresponding points, tracker readings
// (receiver positions in the transmitter frame) taken with the receiver held at known world
// positions. Least squares over rigid transforms (Umeyama's closed form, no scale).

#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Geometry>

namespace pbdvr {
class OptionRegistry;
}

namespace pbdvr::hand {

struct RegistrationOptions {
  int min_points = 3;                // at least 3 non-collinear points are needed
  double max_rms_residual_m = 0.01;  // larger RMS residual: status kPoorFit

  std::string Check() const;
  void Describe(OptionRegistry& registry, std::string_view section);
};

struct PointPair {
  Eigen::Vector3d transmitter_m = Eigen::Vector3d::Zero();  // tracker reading
  Eigen::Vector3d world_m = Eigen::Vector3d::Zero();        // known world position
};

struct RegistrationResult {
  enum class Status { kOk, kPoorFit };
  Status status = Status::kOk;
  std::string message;
  Eigen::Isometry3d world_from_transmitter = Eigen::Isometry3d::Identity();
  std::vector<double> residuals_m;  // |world - world_from_transmitter * transmitter| per point
  double rms_residual_m = 0.0;
  double max_residual_m = 0.0;
  std::string summary;
};
// The status as a name in lower snake case (e.g. "poor_fit"); empty for a value outside the enum.
std::string_view ToString(RegistrationResult::Status status);

// Throws pbdvr::Error for fewer than min_points pairs, non-finite coordinates or degenerate
// (collinear or coincident) points.
RegistrationResult RegisterTransmitter(const RegistrationOptions& options,
                                       const std::vector<PointPair>& pairs);

// Reads point pairs from CSV with columns tracker_x,tracker_y,tracker_z,world_x,world_y,world_z
// (metres); errors name the file, line and column.
std::vector<PointPair> ReadPointPairs(const std::string& path);

// registration.json: {"format": "pbdvr-registration", "world_from_transmitter": pose,
// "rms_residual_m", "max_residual_m", "residuals_m": [...], "status": "ok" | "poor_fit"}.
std::string RegistrationToJsonText(const RegistrationResult& result);
// world_from_transmitter from a registration.json; errors name the file.
Eigen::Isometry3d ReadRegistration(const std::string& path);

}  // namespace pbdvr::hand
