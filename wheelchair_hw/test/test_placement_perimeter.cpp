#include <gtest/gtest.h>

#include "wheelchair_hw/wheelchair_model.h"

using wheelchair_hw::PerimeterPoint;
using wheelchair_hw::WheelchairModel;

namespace {
constexpr double kDeg = M_PI / 180.0;
// Default rectangle: front x = 0.545, back x = -0.345, sides y = ±0.36.
constexpr double kFront = 0.545, kBack = -0.345, kSide = 0.36;
}  // namespace

TEST(PlacementPerimeter, LengthAndEdgesMatchTheDissertation) {
  const WheelchairModel m;
  EXPECT_NEAR(m.perimeter.length(), 3.22, 1e-12);
  ASSERT_EQ(m.perimeter.edgeCount(), 4);
  EXPECT_NEAR(m.perimeter.edgeEnd(0), 0.72, 1e-12);
  EXPECT_NEAR(m.perimeter.edgeEnd(1), 1.61, 1e-12);
  EXPECT_NEAR(m.perimeter.edgeEnd(2), 2.33, 1e-12);
  EXPECT_NEAR(m.perimeter.edgeEnd(3), 3.22, 1e-12);
}

TEST(PlacementPerimeter, WalksCounterClockwiseFromFrontRightCorner) {
  const WheelchairModel m;
  struct Case {
    double s, x, y;
    int edge;
    double normal_deg;
  } cases[] = {
      {0.0, kFront, -kSide, 0, 0},          {0.36, kFront, 0.0, 0, 0},
      {0.72, kFront, kSide, 0, 0},          {1.0, kFront - 0.28, kSide, 1, 90},
      {1.61, kBack, kSide, 1, 90},          {2.0, kBack, kSide - 0.39, 2, 180},
      {2.33, kBack, -kSide, 2, 180},        {3.0, kBack + 0.67, -kSide, 3, 270},
      {3.22, kFront, -kSide, 0, 0},         {-0.1, kFront - 0.1, -kSide, 3, 270},
  };
  for (const Case& c : cases) {
    const PerimeterPoint p = m.perimeter.at(c.s);
    EXPECT_NEAR(p.x, c.x, 1e-9) << "s=" << c.s;
    EXPECT_NEAR(p.y, c.y, 1e-9) << "s=" << c.s;
    EXPECT_EQ(p.edge, c.edge) << "s=" << c.s;
    EXPECT_NEAR(std::remainder(p.normal_yaw - c.normal_deg * kDeg, 2 * M_PI), 0.0, 1e-9) << "s=" << c.s;
  }
}

TEST(PlacementPerimeter, YawLimitsAreTable41) {
  const WheelchairModel m;
  const double expected[4][3] = {{0.3, -90, 90}, {1.2, 0, 180}, {2.0, 90, 270}, {3.0, 180, 360}};
  for (const auto& e : expected) {
    double lo, hi;
    m.perimeter.yawLimits(e[0], lo, hi);
    EXPECT_NEAR(std::remainder(lo - e[1] * kDeg, 2 * M_PI), 0.0, 1e-9);
    EXPECT_NEAR(hi - lo, M_PI, 1e-9);
  }
}

TEST(PlacementPerimeter, ProjectInvertsAt) {
  const WheelchairModel m;
  for (double s = 0.0; s < 3.22; s += 0.05) {
    const PerimeterPoint p = m.perimeter.at(s);
    EXPECT_NEAR(m.perimeter.project(p.x, p.y), s, 1e-9);
  }
}

TEST(PlacementPerimeter, RejectsClockwisePolygon) {
  using wheelchair_hw::Polygon;
  EXPECT_THROW(wheelchair_hw::PlacementPerimeter(Polygon({{0, 0}, {0, 1}, {1, 1}, {1, 0}})),
               std::invalid_argument);
}
