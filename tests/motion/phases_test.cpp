// Tests of include/mopred/motion/phases.hpp: cutting a recording into movements.
#include "mopred/motion/phases.hpp"

#include <cmath>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace mopred {
namespace {

// A hand that rests, reaches 0.4 m in 0.8 s (minimum jerk), rests, returns, rests. 100 Hz.
Motion two_reaches() {
  std::vector<double> x;
  auto rest = [&](int n) { for (int i = 0; i < n; ++i) x.push_back(x.empty() ? 0.0 : x.back()); };
  auto reach = [&](double from, double to, int n) {
    for (int i = 1; i <= n; ++i) {
      const double s = static_cast<double>(i) / n;
      x.push_back(from + (to - from) * (10 * std::pow(s, 3) - 15 * std::pow(s, 4) + 6 * std::pow(s, 5)));
    }
  };
  x.push_back(0.0);
  rest(50);
  reach(0.0, 0.4, 80);
  rest(60);
  reach(0.4, 0.0, 80);
  rest(50);
  Eigen::Matrix3Xd d = Eigen::Matrix3Xd::Zero(3, static_cast<Eigen::Index>(x.size()));
  for (std::size_t f = 0; f < x.size(); ++f) d(0, static_cast<Eigen::Index>(f)) = x[f];
  return Motion({"HAND"}, 100.0, d);
}

TEST(Phases, FindsBothReachesWithTheirBoundaries) {
  const Motion m = two_reaches();
  const auto phases = extract_phases(m, 0);
  ASSERT_EQ(phases.size(), 2u);
  // First reach occupies frames 51..130; the 5 % thresholds cut a few frames inside each end.
  EXPECT_NEAR(phases[0].first_frame, 51, 8);
  EXPECT_NEAR(phases[0].last_frame, 130, 8);
  EXPECT_NEAR(phases[1].first_frame, 191, 8);
  EXPECT_NEAR(phases[1].last_frame, 270, 8);
  // Peak speed of a minimum-jerk reach: 1.875 * distance / duration = 0.9375 m/s.
  EXPECT_NEAR(phases[0].peak_speed_m_s, 0.9375, 0.05);
}

TEST(Phases, IgnoresSlowAndShortMovements) {
  PhaseOptions o;
  o.min_peak_speed_m_s = 2.0;
  EXPECT_TRUE(extract_phases(two_reaches(), 0, o).empty());
  o = PhaseOptions{};
  o.min_duration_s = 2.0;
  EXPECT_TRUE(extract_phases(two_reaches(), 0, o).empty());
}

TEST(Phases, RejectsBadMarkerAndOptions) {
  EXPECT_THAT([] { (void)extract_phases(two_reaches(), 3); },
              ::testing::ThrowsMessage<ParameterError>(::testing::HasSubstr("marker index 3 out of range (motion has 1 markers)")));
  PhaseOptions o;
  o.start_fraction = 1.5;
  EXPECT_THAT([&] { (void)extract_phases(two_reaches(), 0, o); }, ::testing::Throws<ParameterError>());
}

}  // namespace
}  // namespace mopred
