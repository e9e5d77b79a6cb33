#include "pbdvr/signal/equalize.h"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "pbdvr/core/error.h"
#include "pbdvr/core/parallel.h"
#include "pbdvr/core/random.h"

namespace pbdvr::signal {
namespace {

Eigen::MatrixXd Ramp(int n) {
  Eigen::MatrixXd p(n, 3);
  for (int i = 0; i < n; ++i) p.row(i) << i, 2.0 * i, -i;
  return p;
}

TEST(Equalize, RandomKeepsEndpointsOrderAndLength) {
  std::vector<Eigen::MatrixXd> demos{Ramp(40), Ramp(25), Ramp(31)};
  EqualizeOptions opt;
  const EqualizeResult r = Equalize(opt, demos);
  EXPECT_EQ(r.length, 25);
  ASSERT_EQ(r.demos.size(), 3u);
  for (size_t d = 0; d < 3; ++d) {
    ASSERT_EQ(r.demos[d].rows(), 25);
    const auto& idx = r.kept_indices[d];
    ASSERT_EQ(idx.size(), 25u);
    EXPECT_EQ(idx.front(), 0);
    EXPECT_EQ(idx.back(), demos[d].rows() - 1);
    for (size_t i = 1; i < idx.size(); ++i) EXPECT_LT(idx[i - 1], idx[i]);
    for (int i = 0; i < 25; ++i) EXPECT_EQ(r.demos[d].row(i), demos[d].row(idx[i]));
  }
  // The shortest demo is kept whole.
  EXPECT_EQ(r.demos[1], demos[1]);
  // Same seed, same draw; another seed, another draw.
  EXPECT_EQ(Equalize(opt, demos).kept_indices, r.kept_indices);
  opt.random_seed = 2;
  EXPECT_NE(Equalize(opt, demos).kept_indices[0], r.kept_indices[0]);
}

// The demos are equalized in parallel, each from its own stream: any thread count gives the
// serial loop's draws (one thread), for both methods.
TEST(Equalize, SameDemosForAnyThreadCount) {
  std::vector<Eigen::MatrixXd> demos;
  for (int d = 0; d < 300; ++d) demos.push_back(Ramp(30 + (d * 7) % 50));
  for (const EqualizeMethod method : {EqualizeMethod::kRandom, EqualizeMethod::kArcLength}) {
    EqualizeOptions opt;
    opt.method = method;
    SetDefaultThreads(1);
    const EqualizeResult one = Equalize(opt, demos);
    SetDefaultThreads(3);
    const EqualizeResult three = Equalize(opt, demos);
    SetDefaultThreads(0);
    EXPECT_EQ(one.demos, three.demos);
    EXPECT_EQ(one.kept_indices, three.kept_indices);
    EXPECT_EQ(one.kept_indices.size(), method == EqualizeMethod::kRandom ? demos.size() : 0u);
    EXPECT_EQ(one.status, EqualizeStatus::kOk);
  }
}

TEST(Equalize, RandomUndersamplingIsUniformOverInteriorSamples) {
  // Keeping 5 of 10 samples keeps each of the 8 interior ones with probability 3/8.
  const int trials = 4000;
  std::vector<int> hits(10, 0);
  for (int s = 0; s < trials; ++s) {
    for (int i : RandomUndersampleIndices(10, 5, static_cast<uint64_t>(s) + 1)) ++hits[i];
  }
  EXPECT_EQ(hits[0], trials);
  EXPECT_EQ(hits[9], trials);
  const double sd = std::sqrt(trials * 3.0 / 8.0 * 5.0 / 8.0);
  for (int i = 1; i < 9; ++i) EXPECT_NEAR(hits[i], trials * 3.0 / 8.0, 5 * sd) << i;
}

TEST(Equalize, ArcLengthSpacesSamplesUniformly) {
  // A straight segment sampled unevenly: the resampled points are evenly spaced on it.
  Eigen::MatrixXd p(6, 3);
  const double s[] = {0.0, 0.1, 0.15, 0.5, 0.9, 1.0};
  for (int i = 0; i < 6; ++i) p.row(i) << s[i], 2.0 * s[i], 0.0;
  std::vector<Eigen::MatrixXd> demos{p, Ramp(5) * 0.1};
  EqualizeOptions opt;
  opt.method = EqualizeMethod::kArcLength;
  const EqualizeResult r = Equalize(opt, demos);
  ASSERT_EQ(r.length, 5);
  EXPECT_TRUE(r.kept_indices.empty());
  for (int k = 0; k < 5; ++k) {
    EXPECT_NEAR(r.demos[0](k, 0), k / 4.0, 1e-12);
    EXPECT_NEAR(r.demos[0](k, 1), 2.0 * k / 4.0, 1e-12);
  }
  EXPECT_EQ(r.demos[0].row(0), p.row(0));
  EXPECT_EQ(r.demos[0].row(4), p.row(5));
  // An L-shaped path of total length 2: the midpoint is the corner.
  Eigen::MatrixXd l(3, 2);
  l << 0, 0, 1, 0, 1, 1;
  const Eigen::MatrixXd out = ResampleArcLength(l, 5);
  EXPECT_NEAR((out.row(1) - Eigen::RowVector2d(0.5, 0)).norm(), 0, 1e-12);
  EXPECT_NEAR((out.row(2) - Eigen::RowVector2d(1, 0)).norm(), 0, 1e-12);
  EXPECT_NEAR((out.row(3) - Eigen::RowVector2d(1, 0.5)).norm(), 0, 1e-12);
}

TEST(Equalize, IdenticalAndStationaryDemos) {
  std::vector<Eigen::MatrixXd> same{Ramp(10), Ramp(10)};
  const EqualizeResult r = Equalize(EqualizeOptions{}, same);
  EXPECT_EQ(r.status, EqualizeStatus::kUnchanged);
  EXPECT_EQ(r.demos[0], same[0]);
  EqualizeOptions arc;
  arc.method = EqualizeMethod::kArcLength;
  std::vector<Eigen::MatrixXd> still{Eigen::MatrixXd::Ones(8, 3), Eigen::MatrixXd::Ones(5, 3)};
  const EqualizeResult s = Equalize(arc, still);
  EXPECT_EQ(s.demos[0], Eigen::MatrixXd::Ones(5, 3));
}

TEST(Equalize, NoneRequiresEqualLengths) {
  EqualizeOptions opt;
  opt.method = EqualizeMethod::kNone;
  EXPECT_EQ(Equalize(opt, {Ramp(7), Ramp(7)}).demos[1], Ramp(7));
  EXPECT_THROW(Equalize(opt, {Ramp(7), Ramp(8)}), Error);
}

TEST(Equalize, BadInput) {
  EqualizeOptions opt;
  EXPECT_THROW(Equalize(opt, {}), Error);
  EXPECT_THROW(Equalize(opt, {Ramp(5), Ramp(1)}), Error);
  EXPECT_THROW(Equalize(opt, {Ramp(5), Eigen::MatrixXd::Zero(5, 2)}), Error);
  Eigen::MatrixXd nan = Ramp(5);
  nan(3, 2) = std::numeric_limits<double>::infinity();
  EXPECT_THROW(Equalize(opt, {Ramp(5), nan}), Error);
  opt.target_length = 9;
  EXPECT_THROW(Equalize(opt, {Ramp(5), Ramp(8)}), Error);
  opt.method = static_cast<EqualizeMethod>(9);  // no such method
  EXPECT_FALSE(opt.Check().empty());
}

TEST(Equalize, TargetLength) {
  EqualizeOptions opt;
  opt.target_length = 4;
  const EqualizeResult r = Equalize(opt, {Ramp(10), Ramp(6)});
  EXPECT_EQ(r.demos[0].rows(), 4);
  EXPECT_EQ(r.demos[1].rows(), 4);
}

}  // namespace
}  // namespace pbdvr::signal
