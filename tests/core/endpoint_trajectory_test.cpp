// Tests of the endpoint trajectory coordinates (mopred/trajectory/endpoint_trajectory.hpp).
#include "mopred/trajectory/endpoint_trajectory.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

namespace mopred {
namespace {

using Eigen::MatrixXd;

rc::Gen<double> real_in(double lo, double hi) {
  return rc::gen::map(rc::gen::inRange(0, 1'000'001), [lo, hi](int k) {
    return lo + (hi - lo) * static_cast<double>(k) / 1e6;
  });
}

rc::Gen<Vec3> point_in(double lo, double hi) {
  return rc::gen::apply([](double x, double y, double z) { return Vec3(x, y, z); },
                        real_in(lo, hi), real_in(lo, hi), real_in(lo, hi));
}

// A smooth path from s to e: the straight line plus bumps sin(k pi t) b_k that vanish at both ends.
MatrixXd smooth_path(const Vec3& s, const Vec3& e, const std::vector<Vec3>& bumps, int frames) {
  MatrixXd x(frames, 3);
  const Eigen::VectorXd t = sample_times(frames);
  for (int i = 0; i < frames; ++i) {
    Vec3 p = (1.0 - t(i)) * s + t(i) * e;
    for (std::size_t k = 0; k < bumps.size(); ++k)
      p += std::sin(static_cast<double>(k + 1) * std::numbers::pi * t(i)) * bumps[k];
    x.row(i) = p.transpose();
  }
  return x;
}

double max_distance(const MatrixXd& a, const MatrixXd& b) {
  return (a - b).rowwise().norm().maxCoeff();
}

void expect_orthonormal(const AxisFrame& f) {
  EXPECT_NEAR(f.axis.norm(), 1.0, 1e-12);
  EXPECT_NEAR(f.zero.norm(), 1.0, 1e-12);
  EXPECT_NEAR(f.quarter.norm(), 1.0, 1e-12);
  EXPECT_NEAR(f.axis.dot(f.zero), 0.0, 1e-12);
  EXPECT_NEAR(f.axis.dot(f.quarter), 0.0, 1e-12);
  EXPECT_NEAR((f.axis.cross(f.zero) - f.quarter).norm(), 0.0, 1e-12);
}

TEST(trajectory_axis_frame, ZeroOfPhiIsTheProjectedVertical) {
  const AxisFrame f = axis_frame(Vec3(0, 0, 0), Vec3(0.3, 0.4, 0.0));
  expect_orthonormal(f);
  EXPECT_FALSE(f.degenerate);
  EXPECT_NEAR(f.length_m, 0.5, 1e-15);
  EXPECT_NEAR((f.zero - Vec3::UnitZ()).norm(), 0.0, 1e-15);  // horizontal axis: phi = 0 is up
  // An oblique axis 45 degrees from vertical (outside the blend cone): the exact projection.
  const AxisFrame g = axis_frame(Vec3(1, 1, 1), Vec3(2, 1, 2));
  const Vec3 u = Vec3(1, 0, 1).normalized();
  const Vec3 zp = (Vec3::UnitZ() - u.z() * u).normalized();
  EXPECT_NEAR((g.zero - zp).norm(), 0.0, 1e-15);
  expect_orthonormal(g);
}

TEST(trajectory_axis_frame, VerticalAxisUsesTheHorizontalFallback) {
  const AxisFrame up = axis_frame(Vec3(0, 0, 0), Vec3(0, 0, 0.8));
  expect_orthonormal(up);
  EXPECT_NEAR((up.zero - Vec3::UnitX()).norm(), 0.0, 1e-15);
  EXPECT_NEAR((up.quarter - Vec3::UnitY()).norm(), 0.0, 1e-15);
  const AxisFrame down = axis_frame(Vec3(0, 0, 0.8), Vec3(0, 0, 0));
  expect_orthonormal(down);
  EXPECT_NEAR((down.zero - Vec3::UnitX()).norm(), 0.0, 1e-15);
  // Tiny tilts in any direction barely move the frame (the blend is continuous at vertical).
  for (int k = 0; k < 16; ++k) {
    const double az = k * std::numbers::pi / 8;
    const Vec3 e(1e-7 * std::cos(az), 1e-7 * std::sin(az), 0.8);
    const AxisFrame f = axis_frame(Vec3::Zero(), e);
    EXPECT_LT((f.zero - up.zero).norm(), 1e-6) << "azimuth " << az;
  }
}

TEST(trajectory_axis_frame, BlendIsContinuousAcrossTheCone) {
  // Tilting away from vertical toward -Y (or -X), the phi = 0 direction changes smoothly and
  // equals the paper's projected vertical beyond the cone (10 degrees).
  for (const Vec3& dir : {Vec3(0, -1, 0), Vec3(-1, 0, 0), Vec3(0, 1, 0)}) {
    Vec3 previous = axis_frame(Vec3::Zero(), Vec3::UnitZ()).zero;
    for (int k = 1; k <= 300; ++k) {
      const double theta = k * 0.1 * std::numbers::pi / 180.0;  // 0.1 degree steps to 30 degrees
      const Vec3 e = std::cos(theta) * Vec3::UnitZ() + std::sin(theta) * dir;
      const AxisFrame f = axis_frame(Vec3::Zero(), e);
      expect_orthonormal(f);
      EXPECT_LT((f.zero - previous).norm(), 0.05) << "theta " << theta << " dir " << dir.transpose();
      previous = f.zero;
      if (k > 100) {
        const Vec3 zp = (Vec3::UnitZ() - e.z() * e).normalized();
        EXPECT_NEAR((f.zero - zp).norm(), 0.0, 1e-12);
      }
    }
  }
}

TEST(trajectory_axis_frame, DegenerateAxisFallsBackToX) {
  const Vec3 s(0.2, 0.1, 1.0);
  for (const Vec3& e : {s, Vec3(s + Vec3(1e-4, -2e-4, 3e-4))}) {
    const AxisFrame f = axis_frame(s, e);
    EXPECT_TRUE(f.degenerate);
    EXPECT_EQ(f.axis, Vec3::UnitX());
    EXPECT_NEAR((f.zero - Vec3::UnitZ()).norm(), 0.0, 1e-15);
    expect_orthonormal(f);
  }
}

TEST(trajectory_axis_frame, RejectsBadInput) {
  EXPECT_THROW((void)axis_frame(Vec3(std::nan(""), 0, 0), Vec3::Zero()), ParameterError);
  EndpointTrajectoryOptions o;
  o.vertical_cone_deg = 90;
  EXPECT_THROW((void)axis_frame(Vec3::Zero(), Vec3::UnitX(), o), ParameterError);
  o = {};
  o.min_axis_length_m = 0;
  EXPECT_THROW(o.validate(), ParameterError);
}

TEST(trajectory_endpoint, CurvesOfAKnownPath) {
  // Reach along +X of length 2 with a bump straight up: p = t, r = bump, phi = 0.
  const Vec3 s(1, 2, 3), e(3, 2, 3);
  const MatrixXd x = smooth_path(s, e, {Vec3(0, 0, 0.1)}, 21);
  const MatrixXd c = encode_endpoint_samples(x, s, e);
  ASSERT_EQ(c.rows(), 21);
  ASSERT_EQ(c.cols(), 4);
  for (int i = 0; i < 21; ++i) {
    const double t = i / 20.0;
    EXPECT_NEAR(c(i, EndpointCurve::progress), t, 1e-14);
    EXPECT_NEAR(c(i, EndpointCurve::radial), 0.1 * std::sin(std::numbers::pi * t), 1e-14);
    EXPECT_NEAR(c(i, EndpointCurve::cos_phi), 1.0, 1e-14);
    EXPECT_NEAR(c(i, EndpointCurve::sin_phi), 0.0, 1e-14);
  }
  // With u = +X and e1 = +Z, e2 = u x e1 = -Y, so a bump toward +Y is phi = -pi/2.
  const MatrixXd y = smooth_path(s, e, {Vec3(0, 0.1, 0)}, 21);
  const MatrixXd cy = encode_endpoint_samples(y, s, e);
  EXPECT_NEAR(cy(10, EndpointCurve::cos_phi), 0.0, 1e-14);
  EXPECT_NEAR(cy(10, EndpointCurve::sin_phi), -1.0, 1e-14);
}

TEST(trajectory_endpoint, SampleRoundTripIsExact) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 50; ++trial) {
    const Vec3 s(u(rng), u(rng), u(rng) + 1), e(u(rng), u(rng), u(rng) + 1);
    std::vector<Vec3> bumps;
    for (int k = 0; k < 4; ++k) bumps.push_back(0.3 * Vec3(u(rng), u(rng), u(rng)) / (k + 1));
    const MatrixXd x = smooth_path(s, e, bumps, 120);
    const MatrixXd c = encode_endpoint_samples(x, s, e);
    ASSERT_TRUE(c.allFinite());
    const MatrixXd back = decode_endpoint_samples(c, s, e);
    EXPECT_LT(max_distance(back, x), 1e-9) << "trial " << trial;
    EXPECT_EQ(Vec3(back.row(0).transpose()), s);
    EXPECT_EQ(Vec3(back.row(119).transpose()), e);
  }
}

TEST(trajectory_endpoint, NewStartAndTargetAreImposedExactly) {
  const Vec3 s(0, 0, 1), e(0.5, 0.2, 1.2);
  const MatrixXd x = smooth_path(s, e, {Vec3(0.05, -0.1, 0.08), Vec3(0, 0.02, 0.01)}, 80);
  const BSplineBasis basis(8);
  const BSplineFit fit(basis, 80);
  const MatrixXd coeffs = encode_endpoint_coefficients(x, s, e, fit);
  EXPECT_EQ(coeffs(0, EndpointCurve::progress), 0.0);
  EXPECT_EQ(coeffs(7, EndpointCurve::progress), 1.0);
  EXPECT_EQ(coeffs(0, EndpointCurve::radial), 0.0);
  EXPECT_EQ(coeffs(7, EndpointCurve::radial), 0.0);
  const Vec3 s2(0.1, -0.3, 0.9), e2(-0.2, 0.6, 1.5);
  for (int frames : {2, 3, 50, 333}) {
    const MatrixXd y = decode_endpoint_coefficients(coeffs, basis, s2, e2, frames);
    ASSERT_TRUE(y.allFinite());
    EXPECT_EQ(Vec3(y.row(0).transpose()), s2);
    EXPECT_EQ(Vec3(y.row(frames - 1).transpose()), e2);
  }
  EXPECT_EQ(decode_endpoint_at(coeffs, basis, s2, e2, 0.0), s2);
  EXPECT_EQ(decode_endpoint_at(coeffs, basis, s2, e2, 1.0), e2);
  EXPECT_EQ(decode_endpoint_at(coeffs, basis, s2, e2, -1.0), s2);
  // The shape is retargeted: radial deviation and phi are carried to the new axis.
  const MatrixXd y = decode_endpoint_coefficients(coeffs, basis, s2, e2, 80);
  const MatrixXd c2 = encode_endpoint_samples(y, s2, e2);
  const MatrixXd c1 = encode_endpoint_samples(decode_endpoint_coefficients(coeffs, basis, s, e, 80), s, e);
  EXPECT_LT((c2.col(EndpointCurve::radial) - c1.col(EndpointCurve::radial)).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((c2.col(EndpointCurve::progress) - c1.col(EndpointCurve::progress)).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(trajectory_endpoint, CoefficientRoundTripOfARepresentablePathIsExact) {
  // p and r cubic splines with the right ends and a constant phi are reproduced exactly.
  const BSplineBasis basis(8);
  MatrixXd coeffs(8, 4);
  coeffs.col(0) << 0, 0.02, 0.1, 0.3, 0.6, 0.85, 0.97, 1;
  coeffs.col(1) << 0, 0.05, 0.12, 0.15, 0.11, 0.06, 0.02, 0;
  coeffs.col(2).setConstant(std::cos(0.7));
  coeffs.col(3).setConstant(std::sin(0.7));
  const Vec3 s(0.3, -0.2, 1.1), e(-0.1, 0.4, 1.4);
  const MatrixXd x = decode_endpoint_coefficients(coeffs, basis, s, e, 64);
  const BSplineFit fit(basis, 64);
  const MatrixXd back = encode_endpoint_coefficients(x, s, e, fit);
  EXPECT_LT((back - coeffs).cwiseAbs().maxCoeff(), 1e-10);
  EXPECT_LT(max_distance(decode_endpoint_coefficients(back, basis, s, e, 64), x), 1e-10);
}

TEST(trajectory_endpoint_vector, CoefficientRoundTripOfARepresentablePathIsExact) {
  // p, w1, w2 cubic splines with the right ends are reproduced exactly, and the decoded path is
  // the polar form's for the same deviation: w = r (cos phi, sin phi).
  const BSplineBasis basis(8);
  MatrixXd coeffs(8, 3);
  coeffs.col(0) << 0, 0.02, 0.1, 0.3, 0.6, 0.85, 0.97, 1;
  coeffs.col(1) << 0, 0.05, 0.12, 0.15, 0.11, 0.06, 0.02, 0;
  coeffs.col(2) = -0.5 * coeffs.col(1);
  const Vec3 s(0.3, -0.2, 1.1), e(-0.1, 0.4, 1.4);
  const MatrixXd x = decode_endpoint_vector_coefficients(coeffs, basis, s, e, 64);
  const BSplineFit fit(basis, 64);
  const MatrixXd back = encode_endpoint_vector_coefficients(x, s, e, fit);
  EXPECT_LT((back - coeffs).cwiseAbs().maxCoeff(), 1e-10);
  MatrixXd polar(8, 4);
  polar.col(0) = coeffs.col(0);
  polar.col(1) = coeffs.col(1) * std::hypot(1.0, 0.5);
  polar.col(2).setConstant(1.0 / std::hypot(1.0, 0.5));
  polar.col(3).setConstant(-0.5 / std::hypot(1.0, 0.5));
  EXPECT_LT(max_distance(decode_endpoint_coefficients(polar, basis, s, e, 64), x), 1e-12);
}

TEST(trajectory_endpoint_vector, AverageIsTheAverageDeviationVector) {
  // Two paths deviating in opposite directions from the same axis: the mean of their vector
  // coefficients is the straight line (the mean deviation), the polar mean is not.
  const BSplineBasis basis(8);
  const BSplineFit fit(basis, 80);
  const Vec3 s(0.2, -0.2, 1.0), e(0.5, 0.1, 1.3);
  const AxisFrame f = axis_frame(s, e);
  const MatrixXd a = smooth_path(s, e, {0.1 * f.zero}, 80), b = smooth_path(s, e, {-0.1 * f.zero}, 80);
  const MatrixXd mean = 0.5 * (encode_endpoint_vector_coefficients(a, s, e, fit) +
                               encode_endpoint_vector_coefficients(b, s, e, fit));
  const MatrixXd y = decode_endpoint_vector_coefficients(mean, basis, s, e, 80);
  EXPECT_LT(max_distance(y, smooth_path(s, e, {}, 80)), 1e-3);
  const MatrixXd polar_mean =
      0.5 * (encode_endpoint_coefficients(a, s, e, fit) + encode_endpoint_coefficients(b, s, e, fit));
  EXPECT_GT(max_distance(decode_endpoint_coefficients(polar_mean, basis, s, e, 80), smooth_path(s, e, {}, 80)), 0.05);
}

TEST(trajectory_endpoint_vector, RejectsBadShapes) {
  const BSplineBasis basis(8);
  EXPECT_THROW((void)decode_endpoint_vector_coefficients(MatrixXd::Zero(8, 4), basis, Vec3::Zero(), Vec3::UnitX(), 10),
               ParameterError);
  MatrixXd nan = MatrixXd::Zero(8, 3);
  nan(3, 1) = std::nan("");
  EXPECT_THROW((void)decode_endpoint_vector_coefficients(nan, basis, Vec3::Zero(), Vec3::UnitX(), 10), ParameterError);
  EXPECT_THROW((void)decode_endpoint_vector_coefficients(MatrixXd::Zero(8, 3), basis, Vec3::Zero(), Vec3::UnitX(), 1),
               ParameterError);
  const BSplineFit fit(basis, 20);
  EXPECT_THROW((void)encode_endpoint_vector_coefficients(MatrixXd::Zero(19, 3), Vec3::Zero(), Vec3::UnitX(), fit),
               ParameterError);
}

TEST(trajectory_endpoint, SmoothPathsAreWellApproximatedByEightCoefficients) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const BSplineBasis basis(8);
  const BSplineFit fit(basis, 150);
  for (int trial = 0; trial < 20; ++trial) {
    const Vec3 s(u(rng), u(rng), 1 + u(rng)), e(u(rng), u(rng), 1 + u(rng));
    const MatrixXd x = smooth_path(s, e, {0.1 * Vec3(u(rng), u(rng), u(rng)),
                                          0.02 * Vec3(u(rng), u(rng), u(rng))}, 150);
    const MatrixXd c = encode_endpoint_coefficients(x, s, e, fit);
    const MatrixXd y = decode_endpoint_coefficients(c, basis, s, e, 150);
    // The bumps reach 0.17 m; a 1 cm error bound rules out gross failures (phi wrapping etc.).
    EXPECT_LT((y - x).rowwise().norm().mean(), 1e-2) << "trial " << trial;
  }
}

TEST(trajectory_endpoint, AxialVelocityIsTheDerivativeOfProgress) {
  const BSplineBasis basis(8);
  MatrixXd coeffs = MatrixXd::Random(8, 4);
  for (double t : {0.05, 0.3, 0.55, 0.9}) {
    const double h = 1e-6;
    Eigen::VectorXd p = coeffs.col(0);
    p(0) = 0.0;
    p(7) = 1.0;
    const double fd = (basis.value(p, t + h) - basis.value(p, t - h)) / (2 * h);
    EXPECT_NEAR(axial_velocity_at(coeffs, basis, t), fd, 1e-6);
  }
  // A straight, uniform reach: p = t, v = 1.
  MatrixXd lin = MatrixXd::Zero(8, 4);
  const BSplineFit fit(basis, 30);
  lin.col(0) = fit.fit(sample_times(30));
  EXPECT_NEAR(axial_velocity_at(lin, basis, 0.4), 1.0, 1e-10);
}

TEST(trajectory_endpoint, VerticalAxisRoundTrip) {
  const Vec3 s(0.1, 0.2, 0.5), e(0.1, 0.2, 1.5);
  const MatrixXd x = smooth_path(s, e, {Vec3(0.1, 0.05, 0.02), Vec3(-0.03, 0.04, 0)}, 90);
  const MatrixXd c = encode_endpoint_samples(x, s, e);
  ASSERT_TRUE(c.allFinite());
  EXPECT_LT(max_distance(decode_endpoint_samples(c, s, e), x), 1e-12);
  // Axes near the singular direction of the blend (tilted toward +X inside the cone) too.
  for (int k = 0; k <= 200; ++k) {
    const double theta = k * 0.05 * std::numbers::pi / 180.0;
    const Vec3 e2 = s + Vec3(std::sin(theta), 0, std::cos(theta));
    const MatrixXd x2 = smooth_path(s, e2, {Vec3(0.1, 0.05, 0.02)}, 30);
    const MatrixXd c2 = encode_endpoint_samples(x2, s, e2);
    ASSERT_TRUE(c2.allFinite());
    EXPECT_LT(max_distance(decode_endpoint_samples(c2, s, e2), x2), 1e-12) << theta;
    expect_orthonormal(axis_frame(s, e2));
  }
}

TEST(trajectory_endpoint, NearZeroAxisLosesOnlyTheFallbackAxisComponent) {
  const Vec3 s(0.3, 0.0, 1.0);
  // A loop that returns to its start: only the displacement along +X (the fallback axis) is lost.
  const MatrixXd x = smooth_path(s, s, {Vec3(0.1, 0.2, 0.15), Vec3(0.02, -0.05, 0.03)}, 60);
  const MatrixXd c = encode_endpoint_samples(x, s, s);
  ASSERT_TRUE(c.allFinite());
  EXPECT_NEAR(c(30, EndpointCurve::progress), 30.0 / 59.0, 1e-15);  // p(t) = t, not measured
  const MatrixXd back = decode_endpoint_samples(c, s, s);
  ASSERT_TRUE(back.allFinite());
  EXPECT_LT((back.rightCols(2) - x.rightCols(2)).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((back.col(0).array() - s.x()).abs().maxCoeff(), 1e-15);
  // A tiny but nonzero axis: endpoints still exact, nothing NaN.
  const Vec3 e = s + Vec3(1e-9, -1e-9, 5e-10);
  const BSplineBasis basis(8);
  const BSplineFit fit(basis, 60);
  const MatrixXd coeffs = encode_endpoint_coefficients(x, s, e, fit);
  ASSERT_TRUE(coeffs.allFinite());
  const MatrixXd y = decode_endpoint_coefficients(coeffs, basis, s, e, 60);
  ASSERT_TRUE(y.allFinite());
  EXPECT_EQ(Vec3(y.row(0).transpose()), s);
  EXPECT_EQ(Vec3(y.row(59).transpose()), e);
  // Decoding the loop onto a real axis gives a finite reach.
  const MatrixXd z = decode_endpoint_coefficients(coeffs, basis, s, s + Vec3(0.4, 0.1, 0.2), 60);
  EXPECT_TRUE(z.allFinite());
}

TEST(trajectory_endpoint, PathOnTheAxisCarriesPhi) {
  const Vec3 s(0, 0, 0), e(1, 0, 0);
  // Straight line: r = 0 everywhere, phi undefined -> 0.
  const MatrixXd line = smooth_path(s, e, {}, 20);
  const MatrixXd c = encode_endpoint_samples(line, s, e);
  EXPECT_EQ(c.col(EndpointCurve::radial).maxCoeff(), 0.0);
  EXPECT_TRUE((c.col(EndpointCurve::cos_phi).array() == 1.0).all());
  EXPECT_TRUE((c.col(EndpointCurve::sin_phi).array() == 0.0).all());
  EXPECT_EQ(max_distance(decode_endpoint_samples(c, s, e), line), 0.0);
  // Off the axis in the middle only: leading frames take the first defined phi, later on-axis
  // frames carry the last one.
  MatrixXd x = line;
  for (int i = 5; i < 10; ++i) x(i, 1) = -0.01 * (i - 4);  // -Y is phi = +pi/2
  x.row(10) << 0.5, 0.0, 0.02;                            // +Z is phi = 0
  const MatrixXd cx = encode_endpoint_samples(x, s, e);
  for (int i = 0; i < 10; ++i) {
    EXPECT_NEAR(cx(i, EndpointCurve::cos_phi), 0.0, 1e-15) << i;
    EXPECT_NEAR(cx(i, EndpointCurve::sin_phi), 1.0, 1e-15) << i;
  }
  for (int i = 10; i < 20; ++i) EXPECT_NEAR(cx(i, EndpointCurve::cos_phi), 1.0, 1e-15) << i;
  EXPECT_LT(max_distance(decode_endpoint_samples(cx, s, e), x), 1e-15);
}

TEST(trajectory_endpoint, VanishingDirectionDecodesToPhiZero) {
  const BSplineBasis basis(8);
  MatrixXd coeffs = MatrixXd::Zero(8, 4);
  coeffs.col(1).setConstant(0.1);  // r = 0.1 inside, (cos, sin) = (0, 0): direction e1
  const Vec3 s(0, 0, 0), e(1, 0, 0);
  const Vec3 mid = decode_endpoint_at(coeffs, basis, s, e, 0.5);
  ASSERT_TRUE(mid.allFinite());
  EXPECT_NEAR(mid.y(), 0.0, 1e-15);
  EXPECT_GT(mid.z(), 0.0);
}

TEST(trajectory_endpoint, RejectsBadShapes) {
  const BSplineBasis basis(8);
  const Vec3 s = Vec3::Zero(), e = Vec3::UnitX();
  EXPECT_THROW((void)encode_endpoint_samples(MatrixXd::Zero(10, 2), s, e), ParameterError);
  EXPECT_THROW((void)encode_endpoint_samples(MatrixXd::Zero(1, 3), s, e), ParameterError);
  MatrixXd nan = MatrixXd::Zero(10, 3);
  nan(3, 2) = std::nan("");
  EXPECT_THROW((void)encode_endpoint_samples(nan, s, e), ParameterError);
  EXPECT_THROW((void)decode_endpoint_samples(MatrixXd::Zero(10, 3), s, e), ParameterError);
  EXPECT_THROW((void)decode_endpoint_coefficients(MatrixXd::Zero(7, 4), basis, s, e, 10),
               ParameterError);
  MatrixXd inf = MatrixXd::Zero(8, 4);
  inf(2, 2) = std::numeric_limits<double>::infinity();
  EXPECT_THROW((void)decode_endpoint_at(inf, basis, s, e, 0.5), ParameterError);
  const BSplineFit fit(basis, 20);
  EXPECT_THROW((void)encode_endpoint_coefficients(MatrixXd::Zero(21, 3), s, e, fit),
               ParameterError);
}

// ---- properties ----------------------------------------------------------------------------------

RC_GTEST_PROP(trajectory_property, SampleRoundTrip, ()) {
  const Vec3 s = *point_in(-2, 2);
  // Include near-vertical and tiny axes.
  const int kind = *rc::gen::inRange(0, 4);
  Vec3 e = *point_in(-2, 2);
  if (kind == 1) e = s + Vec3(*real_in(-1e-3, 1e-3), *real_in(-1e-3, 1e-3), *real_in(0.1, 1.0));
  if (kind == 2) e = s + *point_in(-1e-4, 1e-4);
  std::vector<Vec3> bumps;
  const int nb = *rc::gen::inRange(0, 4);
  for (int k = 0; k < nb; ++k) bumps.push_back(*point_in(-0.3, 0.3));
  const int frames = *rc::gen::inRange(2, 200);
  const MatrixXd x = smooth_path(s, e, bumps, frames);
  const AxisFrame f = axis_frame(s, e);
  const MatrixXd c = encode_endpoint_samples(x, s, e);
  RC_ASSERT(c.allFinite());
  const MatrixXd back = decode_endpoint_samples(c, s, e);
  RC_ASSERT(back.allFinite());
  RC_ASSERT(Vec3(back.row(0).transpose()) == s);
  RC_ASSERT(Vec3(back.row(frames - 1).transpose()) == e);
  if (!f.degenerate) {
    RC_ASSERT(max_distance(back, x) < 1e-9);
  } else {
    // Only the displacement along the fallback axis +X is lost.
    const MatrixXd d = back - x;
    RC_ASSERT((d.rightCols(2).rowwise().norm().array() < 1e-9 + 2 * f.length_m).all());
  }
}

RC_GTEST_PROP(trajectory_property, DecodeOfAnyCoefficientsHasExactEndsAndNoNaN, ()) {
  const int m = *rc::gen::inRange(4, 17);
  const BSplineBasis basis(m);
  MatrixXd coeffs(m, 4);
  for (int i = 0; i < m; ++i)
    for (int j = 0; j < 4; ++j) coeffs(i, j) = *real_in(-5, 5);
  if (*rc::gen::inRange(0, 4) == 0) coeffs.rightCols(2).setZero();  // vanishing direction
  const Vec3 s = *point_in(-2, 2);
  const int kind = *rc::gen::inRange(0, 4);
  Vec3 e = *point_in(-2, 2);
  if (kind == 1) e = s + Vec3(0, 0, *real_in(-1.0, 1.0));  // vertical (or zero) axis
  if (kind == 2) e = s;                                     // zero axis
  const int frames = *rc::gen::inRange(2, 100);
  const MatrixXd y = decode_endpoint_coefficients(coeffs, basis, s, e, frames);
  RC_ASSERT(y.allFinite());
  RC_ASSERT(Vec3(y.row(0).transpose()) == s);
  RC_ASSERT(Vec3(y.row(frames - 1).transpose()) == e);
  const double t = *real_in(0, 1);
  RC_ASSERT(decode_endpoint_at(coeffs, basis, s, e, t).allFinite());
  RC_ASSERT(std::isfinite(axial_velocity_at(coeffs, basis, t)));
}

RC_GTEST_PROP(trajectory_property, VectorDecodeOfAnyCoefficientsHasExactEndsAndNoNaN, ()) {
  const int m = *rc::gen::inRange(4, 17);
  const BSplineBasis basis(m);
  MatrixXd coeffs(m, 3);
  for (int i = 0; i < m; ++i)
    for (int j = 0; j < 3; ++j) coeffs(i, j) = *real_in(-5, 5);
  const Vec3 s = *point_in(-2, 2);
  const int kind = *rc::gen::inRange(0, 4);
  Vec3 e = *point_in(-2, 2);
  if (kind == 1) e = s + Vec3(0, 0, *real_in(-1.0, 1.0));  // vertical (or zero) axis
  if (kind == 2) e = s;                                     // zero axis
  const int frames = *rc::gen::inRange(2, 100);
  const MatrixXd y = decode_endpoint_vector_coefficients(coeffs, basis, s, e, frames);
  RC_ASSERT(y.allFinite());
  RC_ASSERT(Vec3(y.row(0).transpose()) == s);
  RC_ASSERT(Vec3(y.row(frames - 1).transpose()) == e);
}

RC_GTEST_PROP(trajectory_property, VectorCoefficientRoundTripOfSmoothPaths, ()) {
  // The vector fit of a smooth path is as close as the basis allows: a path that is itself a
  // combination of the (end-fixed) basis in the axis frame comes back to 1e-9 m.
  const Vec3 s = *point_in(-1, 1);
  const Vec3 e = s + *point_in(0.05, 0.8);
  const int m = *rc::gen::inRange(4, 13);
  const BSplineBasis basis(m);
  MatrixXd coeffs(m, 3);
  for (int i = 0; i < m; ++i) {
    coeffs(i, 0) = *real_in(-0.5, 1.5);
    coeffs(i, 1) = *real_in(-0.3, 0.3);
    coeffs(i, 2) = *real_in(-0.3, 0.3);
  }
  coeffs.row(0) << 0, 0, 0;
  coeffs.row(m - 1) << 1, 0, 0;
  const int frames = *rc::gen::inRange(m, 200);
  const MatrixXd x = decode_endpoint_vector_coefficients(coeffs, basis, s, e, frames);
  const BSplineFit fit(basis, frames);
  const MatrixXd back = encode_endpoint_vector_coefficients(x, s, e, fit);
  RC_ASSERT(back.allFinite());
  RC_ASSERT(max_distance(decode_endpoint_vector_coefficients(back, basis, s, e, frames), x) < 1e-9);
}

RC_GTEST_PROP(trajectory_property, FrameIsOrthonormalForAnyAxis, ()) {
  const Vec3 s = *point_in(-2, 2);
  Vec3 e = *point_in(-2, 2);
  const int kind = *rc::gen::inRange(0, 3);
  if (kind == 1) e = s + Vec3(*real_in(-0.2, 0.2), *real_in(-0.2, 0.2), *real_in(-1, 1));
  if (kind == 2) e = s + Vec3(0, 0, *real_in(-1, 1)) + *point_in(-1e-9, 1e-9);
  const AxisFrame f = axis_frame(s, e);
  RC_ASSERT(f.zero.allFinite());
  RC_ASSERT(std::abs(f.zero.norm() - 1) < 1e-12);
  RC_ASSERT(std::abs(f.quarter.norm() - 1) < 1e-12);
  RC_ASSERT(std::abs(f.zero.dot(f.axis)) < 1e-12);
  RC_ASSERT((f.axis.cross(f.zero) - f.quarter).norm() < 1e-12);
}

// ---- real data -----------------------------------------------------------------------------------

// RWrist positions (frames x 3, metres) of an OpenSim TRC file, or an empty matrix.
MatrixXd read_trc_marker(const std::filesystem::path& path, const std::string& marker) {
  std::ifstream in(path);
  std::string line;
  std::vector<std::string> lines;
  while (std::getline(in, line)) lines.push_back(line);
  if (lines.size() < 6) return {};
  auto split = [](const std::string& l) {
    std::vector<std::string> out;
    std::stringstream ss(l);
    std::string tok;
    while (std::getline(ss, tok, '\t')) out.push_back(tok);
    return out;
  };
  const auto names = split(lines[3]);
  std::size_t col = 0;
  for (std::size_t i = 0; i < names.size(); ++i)
    if (names[i] == marker) col = i;
  if (col == 0) return {};
  std::vector<Vec3> rows;
  for (std::size_t i = 5; i < lines.size(); ++i) {
    const auto tok = split(lines[i]);
    if (tok.size() < col + 3) continue;
    rows.emplace_back(std::stod(tok[col]), std::stod(tok[col + 1]), std::stod(tok[col + 2]));
  }
  MatrixXd x(static_cast<Eigen::Index>(rows.size()), 3);
  for (std::size_t i = 0; i < rows.size(); ++i) x.row(static_cast<Eigen::Index>(i)) = rows[i].transpose();
  return x;
}

TEST(trajectory_data, RealReachesRoundTrip) {
  const std::filesystem::path root = std::filesystem::path(MOPRED_SHARED_DATA) / "hugmp-reach";
  if (!std::filesystem::is_directory(root))
    GTEST_SKIP() << "shared data folder " << root << " not found (set MOPRED_SHARED_DATA)";
  std::vector<std::filesystem::path> files;
  for (const char* name : {"S01/S01_rep01_task1_m1.trc", "S01/S01_rep01_task1_m2.trc",
                           "S02/S02_rep01_task1_m3.trc", "S03/S03_rep01_task1_m4.trc"})
    if (std::filesystem::exists(root / name)) files.push_back(root / name);
  if (files.empty()) GTEST_SKIP() << "no hugmp-reach trial found under " << root;
  const BSplineBasis basis(8);
  BSplineFitCache cache(basis);
  for (const auto& file : files) {
    const MatrixXd x = read_trc_marker(file, "RWrist");
    ASSERT_GE(x.rows(), 8) << file;
    const Vec3 s = x.row(0).transpose();
    const Vec3 e = x.row(x.rows() - 1).transpose();
    const MatrixXd c = encode_endpoint_samples(x, s, e);
    ASSERT_TRUE(c.allFinite()) << file;
    EXPECT_LT(max_distance(decode_endpoint_samples(c, s, e), x), 1e-9) << file;
    const MatrixXd coeffs = encode_endpoint_coefficients(x, s, e, cache.get(static_cast<int>(x.rows())));
    const MatrixXd y = decode_endpoint_coefficients(coeffs, basis, s, e, static_cast<int>(x.rows()));
    const double mean = (y - x).rowwise().norm().mean();
    RecordProperty(file.filename().string() + "_mean_error_m", std::to_string(mean));
    EXPECT_LT(mean, 5e-3) << file << ": mean marker distance of the m = 8 round trip";
    EXPECT_EQ(Vec3(y.row(0).transpose()), s);
    EXPECT_EQ(Vec3(y.row(y.rows() - 1).transpose()), e);
  }
}

}  // namespace
}  // namespace mopred
