#include "pbdvr/nurbs/curve_split.h"

#include <gtest/gtest.h>

#include "pbdvr/nurbs/fit.h"

namespace pbdvr::nurbs {
namespace {

TEST(CurveSplit, SplitAndJoinGiveTheSameCurve) {
  const Curve c = Interpolate({}, {{0.5, -0.25, 0.1},
                                   {0.52, -0.12, 0.11},
                                   {0.5, 0.0, 0.1},
                                   {0.48, 0.12, 0.11},
                                   {0.5, 0.25, 0.1}});
  const auto [left, right] = SplitCurve(c, 0.37);
  EXPECT_DOUBLE_EQ(left.u_max(), 0.37);
  EXPECT_DOUBLE_EQ(right.u_min(), 0.37);
  const Curve joined = JoinCurves({left, right});
  for (int k = 0; k <= 100; ++k) {
    const double u = k / 100.0;
    EXPECT_LT((joined.Evaluate(u) - c.Evaluate(u)).norm(), 1e-12) << u;
    const Curve& piece = u <= 0.37 ? left : right;
    EXPECT_LT((piece.Evaluate(u) - c.Evaluate(u)).norm(), 1e-12) << u;
  }
}

}  // namespace
}  // namespace pbdvr::nurbs
