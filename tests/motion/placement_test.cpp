// Tests of include/mopred/motion/placement.hpp.
#include "mopred/motion/placement.hpp"

#include <cmath>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "mopred/error.hpp"

namespace mopred {
namespace {

// A person facing direction `yaw` (rad, from +x) at (px, py): pelvis P, left hip L, right hip R
// (0.1 m to either side), hand H 0.4 m in front and 0.2 m to the left at 0.9 m; 3 frames, the hand
// moving forward.
Motion person(double yaw, double px, double py) {
  const Vec3 forward(std::cos(yaw), std::sin(yaw), 0.0), leftward(-std::sin(yaw), std::cos(yaw), 0.0);
  const Vec3 at(px, py, 0.0);
  Eigen::Matrix3Xd d(3, 12);
  for (int f = 0; f < 3; ++f) {
    d.col(4 * f + 0) = at + Vec3(0, 0, 1.0);
    d.col(4 * f + 1) = at + 0.1 * leftward + Vec3(0, 0, 0.95);
    d.col(4 * f + 2) = at - 0.1 * leftward + Vec3(0, 0, 0.95);
    d.col(4 * f + 3) = at + (0.4 + 0.1 * f) * forward + 0.2 * leftward + Vec3(0, 0, 0.9);
  }
  return Motion({"P", "L", "R", "H"}, 30.0, std::move(d));
}

TEST(Placement, PutsTheOriginMarkerAtTheOriginFacingX) {
  for (const double yaw : {0.0, 1.0, 2.5, -2.0, 3.14159}) {
    const Motion placed = place_at_origin(person(yaw, 3.0, -1.5), "P", "L", "R");
    // The same person at the origin facing +x, to rounding.
    const Motion expected = person(0.0, 0.0, 0.0);
    EXPECT_LT((placed.data() - expected.data()).cwiseAbs().maxCoeff(), 1e-12) << "yaw " << yaw;
    EXPECT_EQ(placed.markers(), expected.markers());
    EXPECT_EQ(placed.rate_hz(), 30.0);
  }
}

TEST(Placement, KeepsDistancesAndHeightsAndIsIdempotent) {
  const Motion m = person(0.7, -0.4, 2.0);
  const Motion once = place_at_origin(m, "H", "L", "R");
  EXPECT_NEAR(once.at(0, 3).x(), 0.0, 1e-12);
  EXPECT_NEAR(once.at(0, 3).y(), 0.0, 1e-12);
  for (int f = 0; f < 3; ++f)
    for (int k = 0; k < 4; ++k) {
      EXPECT_NEAR(once.at(f, k).z(), m.at(f, k).z(), 1e-12);
      EXPECT_NEAR((once.at(f, k) - once.at(f, 0)).norm(), (m.at(f, k) - m.at(f, 0)).norm(), 1e-12);
    }
  const Motion twice = place_at_origin(once, "H", "L", "R");
  EXPECT_LT((twice.data() - once.data()).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(Placement, BadMarkersAreNamed) {
  const Motion m = person(0.0, 0.0, 0.0);
  EXPECT_THAT([&] { (void)place_at_origin(m, "L5S1", "L", "R"); },
              ::testing::ThrowsMessage<ParameterError>(
                  ::testing::HasSubstr("placement: the motion has no marker 'L5S1' (markers: P, L, R, H)")));
  EXPECT_THAT([&] { (void)place_at_origin(m, "P", "P", "P"); },
              ::testing::ThrowsMessage<ParameterError>(::testing::HasSubstr("expected at least 1 mm to give a heading")));
}

}  // namespace
}  // namespace mopred
