// Tests of the cubic B-spline basis and its least-squares fit (mopred/functional/bspline.hpp).
#include "mopred/functional/bspline.hpp"

#include <cmath>
#include <numbers>
#include <random>

#include <Eigen/Cholesky>
#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

namespace mopred {
namespace {

// A double in [lo, hi] with 1e-6 resolution (rapidcheck's arbitrary<double> also yields NaN/inf).
rc::Gen<double> real_in(double lo, double hi) {
  return rc::gen::map(rc::gen::inRange(0, 1'000'001), [lo, hi](int k) {
    return lo + (hi - lo) * static_cast<double>(k) / 1e6;
  });
}

// Samples of the cubic c0 + c1 t + c2 t^2 + c3 t^3 at t_i = i / (frames - 1).
Eigen::VectorXd cubic_samples(const Eigen::Vector4d& c, int frames) {
  const Eigen::VectorXd t = sample_times(frames);
  Eigen::VectorXd y(frames);
  for (int i = 0; i < frames; ++i) y(i) = c(0) + t(i) * (c(1) + t(i) * (c(2) + t(i) * c(3)));
  return y;
}

TEST(bspline_basis, RejectsTooFewFunctions) {
  EXPECT_THROW(BSplineBasis(3), ParameterError);
  EXPECT_THROW(BSplineBasis(0), ParameterError);
  EXPECT_THROW(BSplineBasis(-8), ParameterError);
  EXPECT_NO_THROW(BSplineBasis(4));
  EXPECT_EQ(BSplineBasis().size(), 8);
}

TEST(bspline_basis, ClampedEquallySpacedKnots) {
  const BSplineBasis b(8);
  ASSERT_EQ(b.knots().size(), 12);
  const double expected[] = {0, 0, 0, 0, 0.2, 0.4, 0.6, 0.8, 1, 1, 1, 1};
  for (int i = 0; i < 12; ++i) EXPECT_NEAR(b.knots()(i), expected[i], 1e-15) << i;
  EXPECT_EQ(b.intervals(), 5);
}

TEST(bspline_basis, PartitionOfUnityAndNonNegativity) {
  for (int m = 4; m <= 20; ++m) {
    const BSplineBasis b(m);
    Eigen::VectorXd v(m);
    for (int k = 0; k <= 1000; ++k) {
      const double t = k / 1000.0;
      b.evaluate(t, v);
      EXPECT_NEAR(v.sum(), 1.0, 1e-14) << "m=" << m << " t=" << t;
      EXPECT_GE(v.minCoeff(), 0.0) << "m=" << m << " t=" << t;
    }
  }
}

TEST(bspline_basis, EndpointsInterpolateTheEndCoefficients) {
  for (int m = 4; m <= 16; ++m) {
    const BSplineBasis b(m);
    Eigen::VectorXd v(m);
    b.evaluate(0.0, v);
    EXPECT_EQ(v(0), 1.0);
    EXPECT_EQ(v.tail(m - 1).cwiseAbs().maxCoeff(), 0.0);
    b.evaluate(1.0, v);
    EXPECT_EQ(v(m - 1), 1.0) << "t = 1 belongs to the last interval";
    EXPECT_EQ(v.head(m - 1).cwiseAbs().maxCoeff(), 0.0);
    // Just below 1 the last function is close to 1, not 0 (continuity at the right end).
    b.evaluate(1.0 - 1e-12, v);
    EXPECT_NEAR(v(m - 1), 1.0, 1e-10);
  }
}

TEST(bspline_basis, ClampsTimeAndRejectsNaN) {
  const BSplineBasis b(8);
  Eigen::VectorXd lo(8), hi(8), v(8);
  b.evaluate(0.0, lo);
  b.evaluate(1.0, hi);
  b.evaluate(-3.0, v);
  EXPECT_EQ(v, lo);
  b.evaluate(7.0, v);
  EXPECT_EQ(v, hi);
  b.evaluate(std::numeric_limits<double>::infinity(), v);
  EXPECT_EQ(v, hi);
  EXPECT_THROW(b.evaluate(std::nan(""), v), ParameterError);
  Eigen::VectorXd wrong(7);
  EXPECT_THROW(b.evaluate(0.5, wrong), ParameterError);
}

TEST(bspline_basis, KnownValuesOfTheBernsteinCase) {
  // m = 4: one interval, the basis is the cubic Bernstein basis.
  const BSplineBasis b(4);
  Eigen::VectorXd v(4);
  for (double t : {0.1, 0.25, 0.5, 0.9}) {
    b.evaluate(t, v);
    const double s = 1.0 - t;
    EXPECT_NEAR(v(0), s * s * s, 1e-15);
    EXPECT_NEAR(v(1), 3 * t * s * s, 1e-15);
    EXPECT_NEAR(v(2), 3 * t * t * s, 1e-15);
    EXPECT_NEAR(v(3), t * t * t, 1e-15);
  }
}

TEST(bspline_basis, DerivativeMatchesFiniteDifferences) {
  for (int m : {4, 5, 8, 13}) {
    const BSplineBasis b(m);
    Eigen::VectorXd d(m), vp(m), vm(m);
    for (int k = 1; k < 200; ++k) {
      const double t = k / 200.0 + 1e-3;  // away from the knots
      if (t >= 1.0) continue;
      const double h = 1e-6;
      b.evaluate_derivative(t, d);
      b.evaluate(t + h, vp);
      b.evaluate(t - h, vm);
      const Eigen::VectorXd fd = (vp - vm) / (2 * h);
      EXPECT_LT((d - fd).cwiseAbs().maxCoeff(), 1e-6) << "m=" << m << " t=" << t;
      EXPECT_NEAR(d.sum(), 0.0, 1e-12);
    }
  }
}

TEST(bspline_basis, DesignMatrixRowsAreBasisValues) {
  const BSplineBasis b(8);
  const Eigen::MatrixXd design = b.design(11);
  ASSERT_EQ(design.rows(), 11);
  ASSERT_EQ(design.cols(), 8);
  Eigen::VectorXd v(8);
  for (int i = 0; i < 11; ++i) {
    b.evaluate(i / 10.0, v);
    EXPECT_LT((design.row(i).transpose() - v).cwiseAbs().maxCoeff(), 1e-15);
  }
  EXPECT_THROW((void)b.design(1), ParameterError);
}

TEST(bspline_basis, ValueAndSampleAgree) {
  const BSplineBasis b(9);
  const Eigen::MatrixXd c = Eigen::MatrixXd::Random(9, 3);
  const Eigen::MatrixXd s = b.sample(c, 25);
  ASSERT_EQ(s.rows(), 25);
  for (int i = 0; i < 25; ++i)
    for (int j = 0; j < 3; ++j) EXPECT_NEAR(s(i, j), b.value(c.col(j), i / 24.0), 1e-14);
  EXPECT_EQ(b.value(c.col(0), 0.0), c(0, 0));
  EXPECT_EQ(b.value(c.col(0), 1.0), c(8, 0));
  EXPECT_THROW((void)b.value(Eigen::VectorXd::Zero(8), 0.5), ParameterError);
  Eigen::MatrixXd bad = c;
  bad(3, 1) = std::nan("");
  EXPECT_THROW((void)b.sample(bad, 10), ParameterError);
}

TEST(bspline_time, MapsStartAndEndToZeroAndOne) {
  EXPECT_DOUBLE_EQ(normalised_time(2.0, 2.0, 1.5), 0.0);
  EXPECT_DOUBLE_EQ(normalised_time(3.5, 2.0, 1.5), 1.0);
  EXPECT_DOUBLE_EQ(normalised_time(2.75, 2.0, 1.5), 0.5);
  EXPECT_THROW((void)normalised_time(1.0, 0.0, 0.0), ParameterError);
  EXPECT_THROW((void)normalised_time(1.0, 0.0, -1.0), ParameterError);
  EXPECT_THROW((void)normalised_time(std::nan(""), 0.0, 1.0), ParameterError);
  const Eigen::VectorXd t = sample_times(7);
  EXPECT_EQ(t(0), 0.0);
  EXPECT_EQ(t(6), 1.0);
  EXPECT_THROW((void)sample_times(1), ParameterError);
}

TEST(bspline_fit, TooFewFramesSaysSo) {
  const BSplineBasis b(8);
  try {
    BSplineFit fit(b, 3);
    FAIL() << "expected ParameterError";
  } catch (const ParameterError& e) {
    EXPECT_STREQ(e.what(), "3 frames; a fit with 8 coefficients needs at least 8");
  }
  EXPECT_THROW(BSplineFit(b, 7), ParameterError);
  EXPECT_THROW(BSplineFit(BSplineBasis(12), 11), ParameterError);
}

TEST(bspline_fit, FramesEqualToCoefficientsInterpolates) {
  for (int m = 4; m <= 16; ++m) {
    const BSplineBasis b(m);
    const BSplineFit fit(b, m);
    const Eigen::MatrixXd y = Eigen::MatrixXd::Random(m, 4);
    const Eigen::MatrixXd c = fit.fit(y);
    EXPECT_LT((fit.design() * c - y).cwiseAbs().maxCoeff(), 1e-10) << "m=" << m;
  }
}

TEST(bspline_fit, ReproducesCubicPolynomialsExactly) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-5.0, 5.0);
  for (int m : {4, 5, 8, 12, 16}) {
    const BSplineBasis b(m);
    for (int frames : {m, m + 1, 2 * m + 3, 100, 1000}) {
      const BSplineFit fit(b, frames);
      const Eigen::Vector4d poly(u(rng), u(rng), u(rng), u(rng));
      const Eigen::VectorXd y = cubic_samples(poly, frames);
      const Eigen::VectorXd c = fit.fit(y);
      for (int k = 0; k <= 200; ++k) {
        const double t = k / 200.0;
        const double exact = poly(0) + t * (poly(1) + t * (poly(2) + t * poly(3)));
        ASSERT_NEAR(b.value(c, t), exact, 1e-10) << "m=" << m << " frames=" << frames;
      }
    }
  }
}

TEST(bspline_fit, MatchesTheNormalEquations) {
  const BSplineBasis b(8);
  const BSplineFit fit(b, 57);
  const Eigen::MatrixXd y = Eigen::MatrixXd::Random(57, 5);
  const Eigen::MatrixXd c = fit.fit(y);
  const Eigen::MatrixXd& design = fit.design();
  const Eigen::MatrixXd normal = (design.transpose() * design).ldlt().solve(design.transpose() * y);
  EXPECT_LT((c - normal).cwiseAbs().maxCoeff(), 1e-10);
  // The residual is orthogonal to every basis column.
  EXPECT_LT((design.transpose() * (y - design * c)).cwiseAbs().maxCoeff(), 1e-10);
}

TEST(bspline_fit, SmoothCurvesAreApproximatedWellAndBetterWithMoreCoefficients) {
  const int frames = 200;
  const Eigen::VectorXd t = sample_times(frames);
  Eigen::VectorXd y(frames);
  for (int i = 0; i < frames; ++i)
    y(i) = std::sin(2 * std::numbers::pi * t(i)) + 0.3 * std::cos(3 * t(i)) + t(i) * t(i);
  double previous = 1e9;
  for (int m : {6, 8, 12, 16}) {
    const BSplineBasis b(m);
    const BSplineFit fit(b, frames);
    const Eigen::VectorXd c = fit.fit(y);
    const double err = (fit.design() * c - y).cwiseAbs().maxCoeff();
    EXPECT_LT(err, previous) << "m=" << m;
    previous = err;
    if (m == 8) {
      EXPECT_LT(err, 5e-3);
    }
    if (m == 16) {
      EXPECT_LT(err, 2e-4);
    }
  }
}

TEST(bspline_fit, FitWithEndsFixesTheEndValuesExactly) {
  const BSplineBasis b(8);
  const BSplineFit fit(b, 40);
  const Eigen::MatrixXd y = Eigen::MatrixXd::Random(40, 3);
  const Eigen::Vector3d s(0.0, -1.5, 2.0), e(1.0, 0.25, 2.0);
  const Eigen::MatrixXd c = fit.fit_with_ends(y, s, e);
  for (int j = 0; j < 3; ++j) {
    EXPECT_EQ(b.value(c.col(j), 0.0), s(j));
    EXPECT_EQ(b.value(c.col(j), 1.0), e(j));
  }
  // Interior coefficients are the least-squares solution given those ends.
  const Eigen::MatrixXd interior = fit.design().middleCols(1, 6);
  EXPECT_LT((interior.transpose() * (y - fit.design() * c)).cwiseAbs().maxCoeff(), 1e-10);
  // A cubic whose ends match is reproduced exactly.
  const Eigen::Vector4d poly(0.0, 0.7, -2.0, 2.3);
  const Eigen::VectorXd yc = cubic_samples(poly, 40);
  const Eigen::VectorXd cc =
      fit.fit_with_ends(yc, Eigen::VectorXd::Constant(1, 0.0), Eigen::VectorXd::Constant(1, 1.0));
  EXPECT_LT((fit.design() * cc - yc).cwiseAbs().maxCoeff(), 1e-10);
  EXPECT_THROW((void)fit.fit_with_ends(y, Eigen::VectorXd::Zero(2), e), ParameterError);
}

TEST(bspline_fit, RejectsBadSamples) {
  const BSplineBasis b(8);
  const BSplineFit fit(b, 20);
  EXPECT_THROW((void)fit.fit(Eigen::MatrixXd::Zero(19, 1)), ParameterError);
  Eigen::MatrixXd y = Eigen::MatrixXd::Zero(20, 2);
  y(4, 1) = std::numeric_limits<double>::infinity();
  EXPECT_THROW((void)fit.fit(y), ParameterError);
  Eigen::MatrixXd out(8, 3);
  EXPECT_THROW(fit.fit(Eigen::MatrixXd::Zero(20, 2), out), ParameterError);
}

TEST(bspline_fit, ArbitraryTimesAndRankCheck) {
  const BSplineBasis b(8);
  // Times all in the first interval cannot determine the later coefficients.
  Eigen::VectorXd bunched = Eigen::VectorXd::LinSpaced(30, 0.0, 0.1);
  EXPECT_THROW(BSplineFit(b, bunched), ParameterError);
  Eigen::VectorXd outside = Eigen::VectorXd::LinSpaced(30, 0.0, 1.1);
  EXPECT_THROW(BSplineFit(b, outside), ParameterError);
  // Uneven but sufficient times reproduce a cubic.
  Eigen::VectorXd times(30);
  for (int i = 0; i < 30; ++i) times(i) = std::pow(i / 29.0, 1.3);
  const BSplineFit fit(b, times);
  Eigen::VectorXd y(30);
  for (int i = 0; i < 30; ++i) y(i) = 1.0 - 2.0 * times(i) + std::pow(times(i), 3);
  const Eigen::VectorXd c = fit.fit(y);
  EXPECT_NEAR(b.value(c, 0.37), 1.0 - 0.74 + std::pow(0.37, 3), 1e-10);
}

TEST(bspline_fit, LongMotionsStayFinite) {
  const BSplineBasis b(16);
  const BSplineFit fit(b, 20000);
  const Eigen::VectorXd c = fit.fit(Eigen::VectorXd::Ones(20000));
  EXPECT_TRUE(c.allFinite());
  EXPECT_LT((c.array() - 1.0).abs().maxCoeff(), 1e-10);
}

TEST(bspline_fit_cache, BuildsOncePerFrameCount) {
  BSplineFitCache cache{BSplineBasis(8)};
  const BSplineFit& a = cache.get(50);
  const BSplineFit& b = cache.get(60);
  EXPECT_EQ(&a, &cache.get(50));
  EXPECT_NE(&a, &b);
  EXPECT_EQ(a.frames(), 50);
  EXPECT_EQ(cache.size(), 2u);
  EXPECT_THROW((void)cache.get(5), ParameterError);
  EXPECT_EQ(cache.size(), 2u);
}

// ---- properties --------------------------------------------------------------------------------

RC_GTEST_PROP(bspline_property, PartitionOfUnityNonNegative, ()) {
  const int m = *rc::gen::inRange(4, 30);
  const double t = *real_in(-0.5, 1.5);
  const BSplineBasis b(m);
  Eigen::VectorXd v(m);
  b.evaluate(t, v);
  RC_ASSERT(std::abs(v.sum() - 1.0) < 1e-13);
  RC_ASSERT(v.minCoeff() >= 0.0);
  RC_ASSERT((v.array() > 0.0).count() <= 4);
}

RC_GTEST_PROP(bspline_property, LeastSquaresReproducesAnyCubic, ()) {
  const int m = *rc::gen::inRange(4, 17);
  const int frames = *rc::gen::inRange(m, 400);
  const Eigen::Vector4d poly(*real_in(-10, 10), *real_in(-10, 10), *real_in(-10, 10),
                             *real_in(-10, 10));
  const BSplineBasis b(m);
  const BSplineFit fit(b, frames);
  const Eigen::VectorXd c = fit.fit(cubic_samples(poly, frames));
  const double t = *real_in(0.0, 1.0);
  const double exact = poly(0) + t * (poly(1) + t * (poly(2) + t * poly(3)));
  RC_ASSERT(std::abs(b.value(c, t) - exact) < 1e-10);
}

RC_GTEST_PROP(bspline_property, FitIsTheLeastSquaresSolution, ()) {
  const int m = *rc::gen::inRange(4, 17);
  const int frames = *rc::gen::inRange(m, 300);
  const BSplineBasis b(m);
  const BSplineFit fit(b, frames);
  Eigen::VectorXd y(frames);
  for (int i = 0; i < frames; ++i) y(i) = *real_in(-1.0, 1.0);
  const Eigen::VectorXd c = fit.fit(y);
  RC_ASSERT(c.allFinite());
  RC_ASSERT((fit.design().transpose() * (y - fit.design() * c)).cwiseAbs().maxCoeff() < 1e-9);
  const Eigen::VectorXd ce = fit.fit_with_ends(y, Eigen::VectorXd::Constant(1, y(0)),
                                               Eigen::VectorXd::Constant(1, y(frames - 1)));
  RC_ASSERT(b.value(ce, 0.0) == y(0));
  RC_ASSERT(b.value(ce, 1.0) == y(frames - 1));
}

}  // namespace
}  // namespace mopred
