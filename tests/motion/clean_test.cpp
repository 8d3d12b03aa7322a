// Tests of include/mopred/motion/clean.hpp: trimming, gap filling, discarding, resampling.
#include "mopred/motion/clean.hpp"

#include <cmath>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

namespace mopred {
namespace {

using ::testing::HasSubstr;

// Two markers moving on cubic paths in time (so cubic gap filling is exact), 100 Hz.
RawMotion cubic_motion(int frames) {
  RawMotion r;
  r.labels = {"A", "B"};
  r.rate_hz = 100.0;
  r.xyz.resize(frames, 6);
  r.missing.setConstant(frames, 2, false);
  for (int f = 0; f < frames; ++f) {
    const double t = f / 100.0;
    r.xyz.row(f) << t, t * t, t * t * t, 1 - t, 0.5 * t * t, 2 - t * t * t;
  }
  return r;
}

TEST(Clean, FillsInteriorGapsExactlyOnCubicPaths) {
  RawMotion r = cubic_motion(50);
  const Eigen::MatrixXd truth = r.xyz;
  for (int f = 20; f < 27; ++f) r.missing(f, 1) = true;  // 7 frames = 0.07 s <= 0.10 s
  r.xyz.block(20, 3, 7, 3).setZero();
  const CleanResult c = clean_motion(r);
  ASSERT_TRUE(c.motion) << c.report.reason;
  ASSERT_EQ(c.report.filled.size(), 1u);
  EXPECT_EQ(c.report.filled[0].marker, 1);
  EXPECT_EQ(c.report.filled[0].first_frame, 20);
  EXPECT_EQ(c.report.filled[0].frames, 7);
  for (int f = 20; f < 27; ++f)
    for (int a = 0; a < 3; ++a) EXPECT_NEAR(c.motion->at(f, 1)[a], truth(f, 3 + a), 1e-12);
}

TEST(Clean, TrimsLeadingAndTrailingMissingFrames) {
  RawMotion r = cubic_motion(40);
  r.missing(0, 0) = r.missing(1, 1) = r.missing(39, 0) = true;
  const CleanResult c = clean_motion(r);
  ASSERT_TRUE(c.motion);
  EXPECT_EQ(c.report.trimmed_leading, 2);
  EXPECT_EQ(c.report.trimmed_trailing, 1);
  EXPECT_EQ(c.motion->frame_count(), 37);
  EXPECT_NEAR(c.motion->at(0, 0).x(), 0.02, 1e-15);
}

TEST(Clean, DiscardsALongGapWithTheReason) {
  RawMotion r = cubic_motion(60);
  for (int f = 10; f < 25; ++f) r.missing(f, 0) = true;  // 15 frames = 0.15 s
  const CleanResult c = clean_motion(r);
  EXPECT_FALSE(c.motion);
  EXPECT_TRUE(c.report.discarded);
  EXPECT_EQ(c.report.reason, "marker 'A': gap of 15 frames (0.150 s) at frame 10 exceeds 0.100 s");
  CleanOptions o;
  o.max_gap_s = 0.2;
  EXPECT_TRUE(clean_motion(r, o).motion);
}

TEST(Clean, DiscardsTooShortAndEmptyTrials) {
  RawMotion r = cubic_motion(5);
  EXPECT_THAT(clean_motion(r).report.reason, HasSubstr("5 complete frames after trimming; at least 8 needed"));
  r.missing.setConstant(true);
  EXPECT_EQ(clean_motion(r).report.reason, "no frame has every marker");
  r = cubic_motion(20);
  r.rate_hz = 0;
  EXPECT_THAT(clean_motion(r).report.reason, HasSubstr("is not a usable sampling rate"));
}

TEST(Clean, TreatsNonFiniteValuesAsMissing) {
  RawMotion r = cubic_motion(30);
  r.xyz(15, 2) = std::nan("");
  const CleanResult c = clean_motion(r);
  ASSERT_TRUE(c.motion);
  EXPECT_TRUE(c.motion->data().allFinite());
  EXPECT_EQ(c.report.filled.size(), 1u);
}

TEST(Resample, KeepsDurationAndReproducesSamplesAndLinearMotion) {
  const CleanResult c = clean_motion(cubic_motion(101));  // 1.00 s at 100 Hz
  ASSERT_TRUE(c.motion);
  const Motion m = resample(*c.motion, 60.0);
  EXPECT_EQ(m.frame_count(), 61);
  EXPECT_DOUBLE_EQ(m.rate_hz(), 60.0);
  for (int k = 0; k < 61; ++k) EXPECT_NEAR(m.at(k, 0).x(), k / 60.0, 1e-12);  // linear: exact
  EXPECT_NEAR(m.at(60, 0).z(), 1.0, 1e-12);  // the last sample is kept
  const Motion same = resample(*c.motion, 100.0);
  EXPECT_LT((same.data() - c.motion->data()).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_THAT([&] { (void)resample(m, -1); }, ::testing::ThrowsMessage<ParameterError>(HasSubstr("expected a finite rate > 0")));
}

RC_GTEST_PROP(CleanProperty, OutputIsCompleteFiniteOrDiscardedWithAReason, ()) {
  const int frames = *rc::gen::inRange(1, 120);
  RawMotion r = cubic_motion(frames);
  const auto holes = *rc::gen::container<std::vector<std::pair<int, int>>>(
      rc::gen::pair(rc::gen::inRange(0, frames), rc::gen::inRange(0, 2)));
  for (const auto& [f, m] : holes) r.missing(f, m) = true;
  const CleanResult c = clean_motion(r);
  RC_ASSERT(c.motion.has_value() != c.report.discarded);
  if (c.motion) {
    RC_ASSERT(c.motion->data().allFinite());
    RC_ASSERT(c.motion->frame_count() == frames - c.report.trimmed_leading - c.report.trimmed_trailing);
  } else {
    RC_ASSERT(!c.report.reason.empty());
  }
}

}  // namespace
}  // namespace mopred
