// Tests of include/mopred/motion/frame_range.hpp.
#include "mopred/motion/frame_range.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "mopred/error.hpp"

namespace mopred {
namespace {

using ::testing::HasSubstr;

// 6 frames of 2 markers; sample value = 10 frame + coordinate; marker 1 missing at frame 2.
RawMotion six_frames(bool with_time) {
  RawMotion r;
  r.labels = {"A", "B"};
  r.rate_hz = 30.0;
  r.xyz.resize(6, 6);
  for (int f = 0; f < 6; ++f)
    for (int c = 0; c < 6; ++c) r.xyz(f, c) = 10.0 * f + c;
  r.missing = Eigen::Matrix<bool, Eigen::Dynamic, Eigen::Dynamic>::Constant(6, 2, false);
  r.missing(2, 1) = true;
  r.source = "six.bvh";
  if (with_time)
    for (int f = 0; f < 6; ++f) r.time_s.push_back(f / 30.0);
  return r;
}

TEST(FrameRange, KeepsTheFramesOfTheRange) {
  const RawMotion cut = cut_frames(six_frames(true), 1, 3, "six.bvh");
  ASSERT_EQ(cut.frame_count(), 3);
  EXPECT_EQ(cut.labels, six_frames(true).labels);
  EXPECT_EQ(cut.rate_hz, 30.0);
  EXPECT_EQ(cut.source, "six.bvh");
  for (int f = 0; f < 3; ++f)
    for (int c = 0; c < 6; ++c) EXPECT_EQ(cut.xyz(f, c), 10.0 * (f + 1) + c);
  EXPECT_TRUE(cut.missing(1, 1));  // source frame 2
  EXPECT_FALSE(cut.missing(0, 1));
  EXPECT_EQ(cut.missing.count(), 1);
  ASSERT_EQ(cut.time_s.size(), 3U);
  EXPECT_DOUBLE_EQ(cut.time_s[0], 1.0 / 30.0);  // as stored
}

TEST(FrameRange, OpenEndsAreTheFirstAndLastFrames) {
  EXPECT_EQ(cut_frames(six_frames(false), std::nullopt, std::nullopt, "x").xyz, six_frames(false).xyz);
  const RawMotion from1 = cut_frames(six_frames(false), 1, std::nullopt, "x");
  EXPECT_EQ(from1.frame_count(), 5);
  EXPECT_EQ(from1.xyz(4, 0), 50.0);
  EXPECT_TRUE(from1.time_s.empty());
  EXPECT_EQ(cut_frames(six_frames(false), std::nullopt, 0, "x").frame_count(), 1);
}

TEST(FrameRange, BadRangesAreNamed) {
  const RawMotion r = six_frames(false);
  EXPECT_THAT([&] { (void)cut_frames(r, -1, 3, "six.bvh"); },
              ::testing::ThrowsMessage<ParameterError>(HasSubstr("first_frame -1 is negative")));
  EXPECT_THAT([&] { (void)cut_frames(r, 6, std::nullopt, "six.bvh"); },
              ::testing::ThrowsMessage<ParameterError>(HasSubstr("first_frame 6 is beyond the 6 frames (0..5) of six.bvh")));
  EXPECT_THAT([&] { (void)cut_frames(r, 0, 200, "six.bvh"); },
              ::testing::ThrowsMessage<ParameterError>(HasSubstr("last_frame 200 is beyond the 6 frames (0..5) of six.bvh")));
  EXPECT_THAT([&] { (void)cut_frames(r, 4, 2, "six.bvh"); },
              ::testing::ThrowsMessage<ParameterError>(HasSubstr("last_frame 2 is before first_frame 4 (six.bvh)")));
}

}  // namespace
}  // namespace mopred
