// Tests of include/mopred/chain/feasible_range.hpp: the exact ranges against brute force, and
// against the paper's appendix (as printed, and corrected).
#include "mopred/chain/feasible_range.hpp"

#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include "random_chain.hpp"

namespace mopred {
namespace {

struct Config {
  HalfChain p, d;
  double D;
};

// A half-chain of 2..5 random links (one sometimes dominant) and a reachable distance.
HalfChain random_half(testing::Rng& r) {
  const int links = r.integer(2, 5);
  const auto l = testing::random_lengths(r, links);
  double sum = 0, longest = 0;
  for (double x : l) { sum += x; longest = std::max(longest, x); }
  return {sum, min_reach(sum, longest)};
}

Config random_config(testing::Rng& r) {
  Config c{random_half(r), random_half(r), 0.0};
  // The whole sub-chain's reach: [max(0, r_p - m_d, r_d - m_p), m_p + m_d].
  const double lo = std::max({0.0, c.p.min_reach_m - c.d.total_m, c.d.min_reach_m - c.p.total_m});
  c.D = r.uniform(lo, c.p.total_m + c.d.total_m);
  return c;
}

bool feasible_lengths(const Config& c, double lp, double ld, double tol = 0.0) {
  return lp >= c.p.min_reach_m - tol && lp <= c.p.total_m + tol && ld >= c.d.min_reach_m - tol &&
         ld <= c.d.total_m + tol && lp + ld >= c.D - tol && lp - ld <= c.D + tol && ld - lp <= c.D + tol;
}

bool feasible_sd(const Config& c, double s, double d) {
  return feasible_lengths(c, 0.5 * (s - d) * c.p.total_m, 0.5 * (s + d) * c.d.total_m);
}

// Brute force: a 600 x 600 grid over the box of (l_p, l_d).
Interval brute_sum_range(const Config& c, int& feasible_count) {
  Interval out{1e300, -1e300};
  feasible_count = 0;
  const int n = 600;
  for (int i = 0; i <= n; ++i)
    for (int j = 0; j <= n; ++j) {
      const double lp = c.p.min_reach_m + (c.p.total_m - c.p.min_reach_m) * i / n;
      const double ld = c.d.min_reach_m + (c.d.total_m - c.d.min_reach_m) * j / n;
      if (!feasible_lengths(c, lp, ld)) continue;
      ++feasible_count;
      const double s = lp / c.p.total_m + ld / c.d.total_m;
      out.lo = std::min(out.lo, s);
      out.hi = std::max(out.hi, s);
    }
  return out;
}

// Brute force on the line of fixed s: d sampled over [-2, 2].
Interval brute_difference_range(const Config& c, double s, int n = 40000) {
  Interval out{1e300, -1e300};
  for (int i = 0; i <= n; ++i) {
    const double d = -2.0 + 4.0 * i / n;
    if (!feasible_sd(c, s, d)) continue;
    out.lo = std::min(out.lo, d);
    out.hi = std::max(out.hi, d);
  }
  return out;
}

RC_GTEST_PROP(FeasibleRangeProperty, SumRangeAgreesWithBruteForceSampling, ()) {
  testing::Rng r(*rc::gen::arbitrary<std::uint64_t>());
  const Config c = random_config(r);
  int count = 0;
  const Interval brute = brute_sum_range(c, count);
  RC_PRE(count > 50);  // a grid cannot resolve a sliver; other tests cover the boundaries
  const Interval exact = sum_range(c.p, c.d, c.D);
  // Grid resolution in s: one step in each length.
  const double step = (c.p.total_m - c.p.min_reach_m) / 600 / c.p.total_m +
                      (c.d.total_m - c.d.min_reach_m) / 600 / c.d.total_m;
  RC_ASSERT(exact.lo <= brute.lo + 1e-12);
  RC_ASSERT(exact.hi >= brute.hi - 1e-12);
  RC_ASSERT(brute.lo - exact.lo <= 2 * step);
  RC_ASSERT(exact.hi - brute.hi <= 2 * step);
}

RC_GTEST_PROP(FeasibleRangeProperty, DifferenceRangeAgreesWithBruteForceSampling, ()) {
  testing::Rng r(*rc::gen::arbitrary<std::uint64_t>());
  const Config c = random_config(r);
  const Interval sr = sum_range(c.p, c.d, c.D);
  RC_PRE(sr.width() > 1e-6);
  const double s = from_unit(r.uniform(0.02, 0.98), sr);
  const Interval brute = brute_difference_range(c, s);
  RC_PRE(brute.hi > brute.lo);
  const Interval exact = difference_range(s, c.p, c.d, c.D);
  RC_ASSERT(std::abs(exact.lo - brute.lo) <= 1e-4 + 1e-12);
  RC_ASSERT(std::abs(exact.hi - brute.hi) <= 1e-4 + 1e-12);
  // The exact ends are themselves feasible (to rounding).
  RC_ASSERT(feasible_lengths(c, 0.5 * (s - exact.lo) * c.p.total_m, 0.5 * (s + exact.lo) * c.d.total_m, 1e-12));
  RC_ASSERT(feasible_lengths(c, 0.5 * (s - exact.hi) * c.p.total_m, 0.5 * (s + exact.hi) * c.d.total_m, 1e-12));
}

RC_GTEST_PROP(FeasibleRangeProperty, EveryUnitSquarePointMapsToFeasibleLengths, ()) {
  testing::Rng r(*rc::gen::arbitrary<std::uint64_t>());
  const Config c = random_config(r);
  const double qs = r.uniform(0, 1), qd = r.uniform(0, 1);
  const double s = from_unit(qs, sum_range(c.p, c.d, c.D));
  const double d = from_unit(qd, difference_range(s, c.p, c.d, c.D));
  RC_ASSERT(feasible_lengths(c, 0.5 * (s - d) * c.p.total_m, 0.5 * (s + d) * c.d.total_m, 1e-12));
}

RC_GTEST_PROP(FeasibleRangeProperty, OneSidedRangeIsExact, ()) {
  testing::Rng r(*rc::gen::arbitrary<std::uint64_t>());
  const HalfChain var = random_half(r);
  const double fixed = r.uniform(0.05, 0.8);
  const double lo = std::max({0.0, var.min_reach_m - fixed, fixed - var.total_m});
  const double D = r.uniform(lo, fixed + var.total_m);
  const Interval exact = one_sided_range(fixed, var, D);
  const Config c{{fixed, fixed}, var, D};
  Interval brute{1e300, -1e300};
  for (int i = 0; i <= 100000; ++i) {
    const double l = var.min_reach_m + (var.total_m - var.min_reach_m) * i / 100000;
    if (!feasible_lengths(c, fixed, l)) continue;
    brute.lo = std::min(brute.lo, l);
    brute.hi = std::max(brute.hi, l);
  }
  RC_PRE(brute.hi >= brute.lo);
  const double step = (var.total_m - var.min_reach_m) / 100000;
  RC_ASSERT(std::abs(exact.lo - brute.lo) <= step + 1e-12);
  RC_ASSERT(std::abs(exact.hi - brute.hi) <= step + 1e-12);
}

// ---- The paper's appendix, exactly as printed (Faraway 2003, APPENDIX), for comparison -------
namespace appendix {
Interval sum_range(double mp, double md, double mpd) {
  double hi = 2.0;
  if (md - mp >= mpd) hi = (mpd + mp + md) / md;
  if (mp - md >= mpd) hi = (mpd + mp + md) / mp;
  const double a = mpd < md ? mpd / md : (mpd - md + mp) / mp;
  const double b = mpd < mp ? mpd / mp : (mpd - mp + md) / md;
  return {std::min(a, b), hi};
}
double dmax(double x, double mp, double md, double mpd) {
  const double a = 2 * (mpd + x * mp) / (mp + md) - x;
  const double b = mp > md ? x - 2 * (mpd - x * md) / (mp - md) : 2.0;
  return std::min({x, 2 - x, a, b});
}
// printed_min = true: the appendix's "q_dmin = min(...)"; false: the corrected max(...).
double dmin(double x, double mp, double md, double mpd, bool printed_min) {
  const double a = x - 2 * (mpd + x * md) / (mp + md);
  const double b = mp < md ? x - 2 * (mpd - x * md) / (mp - md) : -2.0;
  return printed_min ? std::min({-x, x - 2, a, b}) : std::max({-x, x - 2, a, b});
}
}  // namespace appendix

RC_GTEST_PROP(AppendixProperty, WithoutMinimumReachCorrectedAppendixEqualsExactRanges, ()) {
  testing::Rng r(*rc::gen::arbitrary<std::uint64_t>());
  const double mp = r.uniform(0.1, 1.0), md = r.uniform(0.1, 1.0);
  const double mpd = r.uniform(0.0, mp + md);  // halves with no minimum reach span any distance
  const HalfChain p{mp, 0.0}, d{md, 0.0};
  const Interval ours = sum_range(p, d, mpd);
  const Interval paper = appendix::sum_range(mp, md, mpd);
  RC_ASSERT(std::abs(ours.lo - paper.lo) < 1e-12);
  RC_ASSERT(std::abs(ours.hi - paper.hi) < 1e-12);
  const double x = from_unit(r.uniform(0, 1), ours);
  const Interval dr = difference_range(x, p, d, mpd);
  RC_ASSERT(std::abs(dr.hi - appendix::dmax(x, mp, md, mpd)) < 1e-12);
  RC_ASSERT(std::abs(dr.lo - appendix::dmin(x, mp, md, mpd, false)) < 1e-12);
}

TEST(Appendix, PrintedDMinIsBelowTheFeasibleRangeAndTheMaxIsRight) {
  // The paper's first panel of Figure 4: m_p = m_d = 4, proximal (0,0,0), distal (1,1,1).
  const double mp = 4, md = 4, mpd = std::sqrt(3.0);
  const Config c{{mp, 0.0}, {md, 0.0}, mpd};
  const double x = 1.0;  // p_p + p_d = 1
  const Interval brute = brute_difference_range(c, x);
  const double printed = appendix::dmin(x, mp, md, mpd, true);
  const double corrected = appendix::dmin(x, mp, md, mpd, false);
  EXPECT_NEAR(corrected, brute.lo, 1e-4);
  EXPECT_LT(printed, brute.lo - 0.1) << "min() of the lower bounds admits infeasible d";
  EXPECT_FALSE(feasible_sd(c, x, printed));
}

TEST(Appendix, IgnoringMinimumReachAdmitsInfeasibleStretch) {
  // Proximal half of two links 0.8 + 0.2 m: it cannot span less than 0.6 m.
  const HalfChain p{1.0, min_reach(1.0, 0.8)}, d{0.5, 0.0};
  ASSERT_DOUBLE_EQ(p.min_reach_m, 0.6);
  const double mpd = 0.3;
  const Config c{p, d, mpd};
  const Interval paper = appendix::sum_range(p.total_m, d.total_m, mpd);
  const Interval ours = sum_range(p, d, mpd);
  int count = 0;
  const Interval brute = brute_sum_range(c, count);
  EXPECT_NEAR(ours.lo, brute.lo, 1e-2);
  EXPECT_LT(paper.lo, brute.lo - 0.1);  // the appendix's q_s = 0 would need l_p < 0.6 m
}

TEST(UnitMaps, DegenerateRangeGivesTheMiddleAndClamps) {
  EXPECT_DOUBLE_EQ(to_unit(1.0, {1.0, 1.0}), 0.5);
  EXPECT_DOUBLE_EQ(from_unit(0.3, {1.0, 1.0}), 1.0);
  EXPECT_DOUBLE_EQ(to_unit(3.0, {1.0, 2.0}), 1.0);
  EXPECT_DOUBLE_EQ(from_unit(-1.0, {1.0, 2.0}), 1.0);
  EXPECT_DOUBLE_EQ(from_unit(0.25, {1.0, 2.0}), 1.25);
}

TEST(MinReach, IsTwiceTheLongestMinusTheTotal) {
  EXPECT_DOUBLE_EQ(min_reach(1.0, 0.8), 0.6);
  EXPECT_DOUBLE_EQ(min_reach(1.0, 0.4), 0.0);
}

}  // namespace
}  // namespace mopred
