#include "pbdvr/hand/registration.h"

#include <cstdio>
#include <fstream>
#include <limits>

#include <gtest/gtest.h>

#include "pbdvr/core/error.h"
#include "pbdvr/core/random.h"
#include "testing/temp_dir.h"

namespace pbdvr::hand {
namespace {

Eigen::Isometry3d Truth() {
  return Eigen::Translation3d(0.3, -0.1, 0.75) *
         Eigen::AngleAxisd(2.1, Eigen::Vector3d(0.2, -0.5, 1.0).normalized());
}

std::vector<PointPair> Pairs(int n, double noise_m, uint64_t seed) {
  Rng rng(seed);
  std::vector<PointPair> pairs;
  for (int i = 0; i < n; ++i) {
    PointPair p;
    const double z = rng.Uniform(-0.3, 0.3);  // z, y, x as Rng's vectors
    const double y = rng.Uniform(-0.5, 0.5);
    const double x = rng.Uniform(-0.5, 0.5);
    p.transmitter_m = Eigen::Vector3d(x, y, z);
    p.world_m = Truth() * p.transmitter_m + noise_m * rng.NormalVector3();
    pairs.push_back(p);
  }
  return pairs;
}

TEST(Registration, ExactPointsRecoverTheTransform) {
  const auto r = RegisterTransmitter({}, Pairs(6, 0.0, 3));
  EXPECT_TRUE(r.world_from_transmitter.isApprox(Truth(), 1e-10));
  EXPECT_LT(r.rms_residual_m, 1e-12);
  EXPECT_EQ(r.status, RegistrationResult::Status::kOk);
  EXPECT_EQ(r.residuals_m.size(), 6u);
}

TEST(Registration, NoisyPointsGiveResidualsOfTheNoiseLevel) {
  const auto r = RegisterTransmitter({}, Pairs(200, 0.001, 4));
  EXPECT_LT((r.world_from_transmitter.translation() - Truth().translation()).norm(), 0.001);
  // RMS of 3-D Gaussian noise with 1 mm per axis is sqrt(3) mm, less the 6 fitted dofs.
  EXPECT_NEAR(r.rms_residual_m, std::sqrt(3.0) * 0.001, 0.0003);
}

TEST(Registration, PoorFitIsReported) {
  auto pairs = Pairs(5, 0.0, 5);
  pairs[2].world_m.x() += 0.2;
  const auto r = RegisterTransmitter({}, pairs);
  EXPECT_EQ(r.status, RegistrationResult::Status::kPoorFit);
  EXPECT_FALSE(r.message.empty());
}

TEST(Registration, DegenerateInputThrows) {
  EXPECT_THROW(RegisterTransmitter({}, Pairs(2, 0.0, 1)), Error);
  std::vector<PointPair> line;
  for (int i = 0; i < 5; ++i) {
    PointPair p;
    p.transmitter_m = Eigen::Vector3d(i, 2.0 * i, 0);
    p.world_m = Truth() * p.transmitter_m;
    line.push_back(p);
  }
  EXPECT_THROW(RegisterTransmitter({}, line), Error);
  auto nan = Pairs(4, 0.0, 2);
  nan[1].world_m.y() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(RegisterTransmitter({}, nan), Error);
}

TEST(Registration, CsvColumnsAreChecked) {
  const pbdvr::testing::TempDir dir;
  const std::string path = dir.Path("pairs_bad.csv");
  std::ofstream(path) << "tracker_x,tracker_y,tracker_z,world_x,world_y\n1,2,3,4,5\n";
  EXPECT_THROW(ReadPointPairs(path), Error);
  std::ofstream(path) << "tracker_x,tracker_y,tracker_z,world_x,world_y,world_z\n1,2,3,4,5,6\n";
  EXPECT_EQ(ReadPointPairs(path).size(), 1u);
  std::remove(path.c_str());
}

}  // namespace
}  // namespace pbdvr::hand
