// Curve JSON round trips and errors; demonstration point ordering.

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>

#include "pbdvr/core/error.h"
#include "pbdvr/nurbs/curve_io.h"
#include "pbdvr/nurbs/demo_points.h"
#include "test_curves.h"
#include "testing/library_error.h"
#include "testing/temp_dir.h"

namespace pbdvr::nurbs {
namespace {

TEST(CurveJson, RoundTripIsExact) {
  for (bool rational : {false, true}) {
    const Curve c = testing::RandomCurve(3, 7, 4, rational);
    const Json j = CurveToJson(c);
    EXPECT_EQ(j.contains("weights"), rational);
    const Curve d = CurveFromJson(Json::parse(j.dump()), "mem");
    EXPECT_EQ(d.knots(), c.knots());
    EXPECT_EQ(d.control_points(), c.control_points());
    EXPECT_EQ(d.weights(), c.weights());
  }
  const pbdvr::testing::TempDir dir;
  const std::string path = dir.Path("c.json");
  WriteCurveJson(path, testing::FullCircle(1.0));
  EXPECT_NEAR(ReadCurveJson(path).Evaluate(0.3).norm(), 1.0, 1e-13);
}

TEST(CurveJson, ErrorsNameTheKey) {
  auto message = [](const std::string& text) {
    try {
      CurveFromJson(Json::parse(text), "c.json");
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message(R"({"knots": [0,0,1,1], "control_points": [[0,0,0],[1,0,0]]})").find("degree"),
            std::string::npos);
  EXPECT_NE(message(R"({"degree": 1, "knots": [0,0,"x",1], "control_points": [[0,0,0],[1,0,0]]})")
                .find("knots[2]"),
            std::string::npos);
  EXPECT_NE(message(R"({"degree": 1, "knots": [0,0,1,1], "control_points": [[0,0],[1,0,0]]})")
                .find("control_points[0]"),
            std::string::npos);
  EXPECT_NE(message(R"({"degree": 1, "knots": [0,0,1], "control_points": [[0,0,0],[1,0,0]]})")
                .find("c.json"),
            std::string::npos);
}

TEST(DemoPoints, DistanceOrderSortsByDistanceFromTheStart) {
  const Points demo = {{0, 0, 0}, {2, 0, 0}, {1, 0, 0}, {3, 0, 0}};
  const auto o = OrderDemonstrationPoints({demo}, PointOrder::kDistance);
  ASSERT_EQ(o.points.size(), 4u);
  EXPECT_TRUE(o.params.empty());
  for (int i = 0; i < 4; ++i) EXPECT_EQ(o.points[i].x(), i);
}

TEST(DemoPoints, ArcLengthOrderHandlesPathsThatComeBack) {
  // A path out and back: by distance the return leg would interleave with the way out.
  const Points a = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  const Points b = {{0, 0, 0.1}, {1, 0, 0.1}, {1, 1, 0.1}, {0, 1, 0.1}};
  const auto o = OrderDemonstrationPoints({a, b}, PointOrder::kArcLength);
  ASSERT_EQ(o.points.size(), 10u);
  ASSERT_EQ(o.params.size(), 10u);
  EXPECT_EQ(o.params.front(), 0.0);
  EXPECT_EQ(o.params.back(), 1.0);
  EXPECT_TRUE(std::is_sorted(o.params.begin(), o.params.end()));
  EXPECT_NEAR(o.points.front().z(), 0.05, 1e-15);  // mean of the starts
  EXPECT_NEAR(o.points.back().y(), 1.0, 1e-15);
  EXPECT_EQ(pbdvr::testing::LibraryErrorOf(
                [&] { OrderDemonstrationPoints({a}, static_cast<PointOrder>(5)); }),
            "unknown point order 5 (distance or arclength)");
  EXPECT_THROW(OrderDemonstrationPoints({}, PointOrder::kDistance), Error);
  EXPECT_THROW(OrderDemonstrationPoints({Points{{1, 1, 1}, {1, 1, 1}}}, PointOrder::kArcLength),
               Error);
}

}  // namespace
}  // namespace pbdvr::nurbs
