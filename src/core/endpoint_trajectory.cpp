// Endpoint trajectory coordinates. See include/mopred/trajectory/endpoint_trajectory.hpp and
// docs/functional.md.
#include "mopred/trajectory/endpoint_trajectory.hpp"

#include <array>
#include <cmath>
#include <numbers>
#include <string>

namespace mopred {
namespace {

constexpr double kMinDirectionNorm = 1e-12;  // (cos, sin) below this: phi undefined on decode

void require_finite_point(const Vec3& v, const char* what) {
  if (!v.allFinite()) throw ParameterError(std::string(what) + " is not finite");
}

void require_positions(const Eigen::Ref<const Eigen::MatrixXd>& positions) {
  if (positions.cols() != 3)
    throw ParameterError("endpoint trajectory positions must be frames x 3, got " +
                         std::to_string(positions.rows()) + " x " +
                         std::to_string(positions.cols()));
  if (positions.rows() < 2)
    throw ParameterError(std::to_string(positions.rows()) +
                         " frames; an endpoint trajectory needs at least 2");
  if (!positions.allFinite())
    throw ParameterError("endpoint trajectory positions hold a non-finite value");
}

// require_positions, and as many frames as the fit was built for (both coefficient encoders).
void require_positions_for(const Eigen::Ref<const Eigen::MatrixXd>& positions, const BSplineFit& fit) {
  require_positions(positions);
  if (positions.rows() != fit.frames())
    throw ParameterError("positions have " + std::to_string(positions.rows()) +
                         " frames; the fit was built for " + std::to_string(fit.frames()));
}

// m x `curves` finite coefficients; `what` names the coding in the message.
void require_coefficients(const Eigen::Ref<const Eigen::MatrixXd>& c, const BSplineBasis& basis,
                          int curves = EndpointCurve::count, const char* what = "endpoint trajectory") {
  if (c.rows() != basis.size() || c.cols() != curves)
    throw ParameterError(std::string(what) + " coefficients must be " + std::to_string(basis.size()) + " x " +
                         std::to_string(curves) + ", got " + std::to_string(c.rows()) + " x " +
                         std::to_string(c.cols()));
  if (!c.allFinite())
    throw ParameterError("endpoint trajectory coefficients hold a non-finite value");
}

// Unit direction of (c, s), or (1, 0) when both vanish.
inline void unit_direction(double c, double s, double& uc, double& us) noexcept {
  const double n = std::hypot(c, s);
  if (n > kMinDirectionNorm) {
    uc = c / n;
    us = s / n;
  } else {
    uc = 1.0;
    us = 0.0;
  }
}

// Value of one curve from the local basis values, with coefficient 0 replaced by `first_value`
// and coefficient m-1 by `last_value` (the imposed ends).
inline double imposed_value(const Eigen::Ref<const Eigen::MatrixXd>& c, int col, int first,
                            const std::array<double, 4>& v, double first_value,
                            double last_value) noexcept {
  const Eigen::Index last = c.rows() - 1;
  double y = 0.0;
  for (int k = 0; k < 4; ++k) {
    const Eigen::Index j = first + k;
    const double cj = j == 0 ? first_value : (j == last ? last_value : c(j, col));
    y += v[static_cast<std::size_t>(k)] * cj;
  }
  return y;
}

inline double free_value(const Eigen::Ref<const Eigen::MatrixXd>& c, int col, int first,
                         const std::array<double, 4>& v) noexcept {
  double y = 0.0;
  for (int k = 0; k < 4; ++k) y += v[static_cast<std::size_t>(k)] * c(first + k, col);
  return y;
}

// x = (1 - p) s + p e + r (cos e1 + sin e2): exactly s for p = r = 0 and exactly e for p = 1,
// r = 0.
inline Vec3 compose(const AxisFrame& f, const Vec3& start, const Vec3& target, double p, double r,
                    double c, double s) noexcept {
  double uc = 1.0, us = 0.0;
  unit_direction(c, s, uc, us);
  return (1.0 - p) * start + p * target + r * (uc * f.zero + us * f.quarter);
}

}  // namespace

void EndpointTrajectoryOptions::validate() const {
  if (!std::isfinite(min_axis_length_m) || !(min_axis_length_m > 0.0))
    throw ParameterError("min_axis_length_m must be finite and > 0, got " +
                         std::to_string(min_axis_length_m));
  if (!std::isfinite(vertical_cone_deg) || !(vertical_cone_deg > 0.0) ||
      !(vertical_cone_deg < 90.0))
    throw ParameterError("vertical_cone_deg must lie in (0, 90), got " +
                         std::to_string(vertical_cone_deg));
  if (!std::isfinite(min_radius_m) || min_radius_m < 0.0)
    throw ParameterError("min_radius_m must be finite and >= 0, got " +
                         std::to_string(min_radius_m));
}

AxisFrame axis_frame(const Vec3& start, const Vec3& target, const EndpointTrajectoryOptions& options) {
  options.validate();
  require_finite_point(start, "trajectory start");
  require_finite_point(target, "trajectory target");
  AxisFrame f;
  const Vec3 a = target - start;
  f.length_m = a.norm();
  f.degenerate = !(f.length_m >= options.min_axis_length_m);
  f.axis = f.degenerate ? Vec3::UnitX() : Vec3(a / f.length_m);
  const Vec3& u = f.axis;

  const Vec3 zp = Vec3::UnitZ() - u.z() * u;
  const Vec3 xp = Vec3::UnitX() - u.x() * u;
  const double s = zp.norm();
  const double s0 = std::sin(options.vertical_cone_deg * std::numbers::pi / 180.0);
  const double w = s >= s0 ? 0.0 : (1.0 - s / s0) * (1.0 - s / s0);
  Vec3 ref = zp + w * xp;
  ref -= ref.dot(u) * u;  // re-orthogonalise against rounding
  const double n = ref.norm();
  f.zero = n > 1e-9 ? Vec3(ref / n) : perpendicular_towards(u, Vec3::UnitY());
  f.quarter = u.cross(f.zero).normalized();
  return f;
}

Eigen::MatrixXd encode_endpoint_samples(const Eigen::Ref<const Eigen::MatrixXd>& positions,
                                        const Vec3& start, const Vec3& target,
                                        const EndpointTrajectoryOptions& options) {
  require_positions(positions);
  const AxisFrame f = axis_frame(start, target, options);
  const Eigen::Index frames = positions.rows();
  Eigen::MatrixXd curves(frames, EndpointCurve::count);
  Eigen::Index first_defined = -1;
  const double last_index = static_cast<double>(frames - 1);
  for (Eigen::Index i = 0; i < frames; ++i) {
    const Vec3 d = positions.row(i).transpose() - start;
    const double along = d.dot(f.axis);
    const Vec3 w = d - along * f.axis;
    const double r = w.norm();
    curves(i, EndpointCurve::progress) =
        f.degenerate ? static_cast<double>(i) / last_index : along / f.length_m;
    curves(i, EndpointCurve::radial) = r;
    if (r > options.min_radius_m) {
      double uc = 1.0, us = 0.0;
      unit_direction(w.dot(f.zero), w.dot(f.quarter), uc, us);
      curves(i, EndpointCurve::cos_phi) = uc;
      curves(i, EndpointCurve::sin_phi) = us;
      if (first_defined < 0) first_defined = i;
    } else if (first_defined >= 0) {  // carry the last defined phi
      curves(i, EndpointCurve::cos_phi) = curves(i - 1, EndpointCurve::cos_phi);
      curves(i, EndpointCurve::sin_phi) = curves(i - 1, EndpointCurve::sin_phi);
    }
  }
  if (f.degenerate) curves(frames - 1, EndpointCurve::progress) = 1.0;
  // Frames before the first defined phi take that phi (phi = 0 if none is defined).
  const double c0 = first_defined >= 0 ? curves(first_defined, EndpointCurve::cos_phi) : 1.0;
  const double s0 = first_defined >= 0 ? curves(first_defined, EndpointCurve::sin_phi) : 0.0;
  const Eigen::Index lead = first_defined >= 0 ? first_defined : frames;
  for (Eigen::Index i = 0; i < lead; ++i) {
    curves(i, EndpointCurve::cos_phi) = c0;
    curves(i, EndpointCurve::sin_phi) = s0;
  }
  return curves;
}

Eigen::MatrixXd decode_endpoint_samples(const Eigen::Ref<const Eigen::MatrixXd>& curves,
                                        const Vec3& start, const Vec3& target,
                                        const EndpointTrajectoryOptions& options) {
  if (curves.cols() != EndpointCurve::count)
    throw ParameterError("endpoint trajectory curves must be frames x 4, got " +
                         std::to_string(curves.rows()) + " x " + std::to_string(curves.cols()));
  if (curves.rows() < 2)
    throw ParameterError(std::to_string(curves.rows()) +
                         " frames; an endpoint trajectory needs at least 2");
  if (!curves.allFinite()) throw ParameterError("endpoint trajectory curves hold a non-finite value");
  const AxisFrame f = axis_frame(start, target, options);
  const Eigen::Index frames = curves.rows();
  Eigen::MatrixXd positions(frames, 3);
  for (Eigen::Index i = 0; i < frames; ++i)
    positions.row(i) = compose(f, start, target, curves(i, EndpointCurve::progress),
                               curves(i, EndpointCurve::radial),
                               curves(i, EndpointCurve::cos_phi),
                               curves(i, EndpointCurve::sin_phi))
                           .transpose();
  positions.row(0) = start.transpose();
  positions.row(frames - 1) = target.transpose();
  return positions;
}

Eigen::MatrixXd encode_endpoint_coefficients(const Eigen::Ref<const Eigen::MatrixXd>& positions,
                                             const Vec3& start, const Vec3& target,
                                             const BSplineFit& fit,
                                             const EndpointTrajectoryOptions& options) {
  require_positions_for(positions, fit);
  const Eigen::MatrixXd curves = encode_endpoint_samples(positions, start, target, options);
  const int m = fit.basis().size();
  Eigen::MatrixXd c(m, EndpointCurve::count);
  const Eigen::Vector2d ends_start(0.0, 0.0);  // p(0) = 0, r(0) = 0
  const Eigen::Vector2d ends_end(1.0, 0.0);    // p(1) = 1, r(1) = 0
  c.leftCols(2) = fit.fit_with_ends(curves.leftCols(2), ends_start, ends_end);
  fit.fit(curves.rightCols(2), c.rightCols(2));
  return c;
}

Vec3 decode_endpoint_at(const Eigen::Ref<const Eigen::MatrixXd>& coefficients,
                        const BSplineBasis& basis, const Vec3& start, const Vec3& target,
                        double t, const EndpointTrajectoryOptions& options) {
  require_coefficients(coefficients, basis);
  const AxisFrame f = axis_frame(start, target, options);
  std::array<double, 4> v{};
  const int first = basis.evaluate_local(t, v);
  const double p = imposed_value(coefficients, EndpointCurve::progress, first, v, 0.0, 1.0);
  const double r = imposed_value(coefficients, EndpointCurve::radial, first, v, 0.0, 0.0);
  const double c = free_value(coefficients, EndpointCurve::cos_phi, first, v);
  const double s = free_value(coefficients, EndpointCurve::sin_phi, first, v);
  return compose(f, start, target, p, r, c, s);
}

Eigen::MatrixXd decode_endpoint_coefficients(const Eigen::Ref<const Eigen::MatrixXd>& coefficients,
                                             const BSplineBasis& basis, const Vec3& start,
                                             const Vec3& target, int frames,
                                             const EndpointTrajectoryOptions& options) {
  require_coefficients(coefficients, basis);
  const Eigen::VectorXd times = sample_times(frames);
  const AxisFrame f = axis_frame(start, target, options);
  Eigen::MatrixXd positions(frames, 3);
  std::array<double, 4> v{};
  for (int i = 0; i < frames; ++i) {
    const int first = basis.evaluate_local(times(i), v);
    const double p = imposed_value(coefficients, EndpointCurve::progress, first, v, 0.0, 1.0);
    const double r = imposed_value(coefficients, EndpointCurve::radial, first, v, 0.0, 0.0);
    const double c = free_value(coefficients, EndpointCurve::cos_phi, first, v);
    const double s = free_value(coefficients, EndpointCurve::sin_phi, first, v);
    positions.row(i) = compose(f, start, target, p, r, c, s).transpose();
  }
  return positions;
}

Eigen::MatrixXd encode_endpoint_vector_coefficients(const Eigen::Ref<const Eigen::MatrixXd>& positions,
                                                    const Vec3& start, const Vec3& target,
                                                    const BSplineFit& fit,
                                                    const EndpointTrajectoryOptions& options) {
  require_positions_for(positions, fit);
  const AxisFrame f = axis_frame(start, target, options);
  const Eigen::Index frames = positions.rows();
  const double last_index = static_cast<double>(frames - 1);
  Eigen::MatrixXd curves(frames, EndpointVectorCurve::count);
  for (Eigen::Index i = 0; i < frames; ++i) {
    const Vec3 d = positions.row(i).transpose() - start;
    const double along = d.dot(f.axis);
    const Vec3 w = d - along * f.axis;
    curves(i, EndpointVectorCurve::progress) =
        f.degenerate ? static_cast<double>(i) / last_index : along / f.length_m;
    curves(i, EndpointVectorCurve::zero) = w.dot(f.zero);
    curves(i, EndpointVectorCurve::quarter) = w.dot(f.quarter);
  }
  const Eigen::Vector3d ends_start(0.0, 0.0, 0.0);  // p(0) = 0, w(0) = 0
  const Eigen::Vector3d ends_end(1.0, 0.0, 0.0);    // p(1) = 1, w(1) = 0
  return fit.fit_with_ends(curves, ends_start, ends_end);
}

Eigen::MatrixXd decode_endpoint_vector_coefficients(const Eigen::Ref<const Eigen::MatrixXd>& coefficients,
                                                    const BSplineBasis& basis, const Vec3& start,
                                                    const Vec3& target, int frames,
                                                    const EndpointTrajectoryOptions& options) {
  require_coefficients(coefficients, basis, EndpointVectorCurve::count, "endpoint trajectory (radial vector)");
  if (frames < 2)
    throw ParameterError(std::to_string(frames) + " frames; an endpoint trajectory needs at least 2");
  const Eigen::VectorXd times = sample_times(frames);
  const AxisFrame f = axis_frame(start, target, options);
  Eigen::MatrixXd positions(frames, 3);
  std::array<double, 4> v{};
  for (int i = 0; i < frames; ++i) {
    const int first = basis.evaluate_local(times(i), v);
    const double p = imposed_value(coefficients, EndpointVectorCurve::progress, first, v, 0.0, 1.0);
    const double w1 = imposed_value(coefficients, EndpointVectorCurve::zero, first, v, 0.0, 0.0);
    const double w2 = imposed_value(coefficients, EndpointVectorCurve::quarter, first, v, 0.0, 0.0);
    // Exactly start at p = w = 0 and exactly target at p = 1, w = 0, as compose().
    positions.row(i) = ((1.0 - p) * start + p * target + (w1 * f.zero + w2 * f.quarter)).transpose();
  }
  return positions;
}

double axial_velocity_at(const Eigen::Ref<const Eigen::MatrixXd>& coefficients,
                         const BSplineBasis& basis, double t) {
  require_coefficients(coefficients, basis);
  std::array<double, 4> v{};
  const int first = basis.evaluate_derivative_local(t, v);
  return imposed_value(coefficients, EndpointCurve::progress, first, v, 0.0, 1.0);
}

}  // namespace mopred
