#pragma once
/// @file endpoint_trajectory.hpp
/// Endpoint trajectory coordinates of one marker moving from a start s to a target e (Faraway
/// 2003, TRAJECTORY REPRESENTATION; every decision is in docs/functional.md).
///
/// With the axis a = e - s, unit axis u and an orthonormal frame (e1, e2) of the plane
/// orthogonal to u (e1 = the phi = 0 direction, e2 = u x e1), a position x is
///   x = (1 - p) s + p e + r (cos(phi) e1 + sin(phi) e2)
/// with four curves over normalised time t in [0, 1] (columns of a "curves" matrix):
///   p(t)        progress along the axis, (x - s) . u / |a| (dimensionless; 0 at s, 1 at e),
///   r(t)        radial deviation from the axis, metres, >= 0 on encode,
///   cos(phi(t)), sin(phi(t))  the angle about the axis, right-handed about u, zero at the
///               projection of the vertical +Z onto the plane (blended with +X near vertical).
/// The paper's axial velocity is v(t) = p'(t); p is stored (not v) so that v is the exact
/// derivative of the B-spline and p(0) = 0, p(1) = 1 are the end coefficients.
///
/// Decoding takes the curves and a NEW start and target and imposes the endpoints exactly: the
/// position at t = 0 is the start and at t = 1 the target (bit for bit).
///
/// Positions are in metres; a trajectory of `frames` samples is a frames x 3 matrix (one row per
/// frame, columns x, y, z), sampled at t_i = i / (frames - 1). Pure computation, no allocation in
/// decode_endpoint_at / axial_velocity_at; all functions are thread safe.
#include <Eigen/Core>

#include "mopred/error.hpp"
#include "mopred/functional/bspline.hpp"
#include "mopred/geometry/vec.hpp"

namespace mopred {

/// Column indices of the curves matrix (samples frames x 4 or coefficients m x 4).
struct EndpointCurve {
  static constexpr int progress = 0;  ///< p(t), dimensionless
  static constexpr int radial = 1;    ///< r(t), metres
  static constexpr int cos_phi = 2;   ///< cos(phi(t))
  static constexpr int sin_phi = 3;   ///< sin(phi(t))
  static constexpr int count = 4;
};

/// Column indices of the radial-vector form (coefficients m x 3): the radial deviation kept as
/// the 2-D vector w = r (cos phi, sin phi) in the frame (e1, e2) instead of its length and
/// direction, x = (1 - p) s + p e + w1 e1 + w2 e2. An average of such curves is the average
/// deviation vector; the polar mean averages lengths and directions apart (two paths bowing to
/// opposite sides average to a path bowed by their mean r, not to the straight line between
/// them). Used by the descriptor's RadialCoding::Vector (docs/functional.md, section 4).
struct EndpointVectorCurve {
  static constexpr int progress = 0;  ///< p(t), dimensionless
  static constexpr int zero = 1;      ///< w1(t) = r cos phi, metres, along e1
  static constexpr int quarter = 2;   ///< w2(t) = r sin phi, metres, along e2
  static constexpr int count = 3;
};

/// Tolerances of the degenerate cases. The same options must be used to encode and decode.
struct EndpointTrajectoryOptions {
  /// Axes shorter than this (metres) are degenerate: the unit axis falls back to +X, the
  /// progress curve is not measured (p(t) = t) and the displacement along +X is lost.
  double min_axis_length_m = 1e-3;
  /// Half-angle (degrees, in (0, 90)) of the cone about the vertical inside which the phi = 0
  /// reference is the projection of +Z blended with the projection of +X (see axis_frame).
  double vertical_cone_deg = 10.0;
  /// A radial deviation at or below this (metres) leaves phi undefined; the encoder carries the
  /// nearest defined phi (the last one; before the first defined frame, the first one; 0 if the
  /// whole path lies on the axis).
  double min_radius_m = 1e-12;
  /// Throws ParameterError if a tolerance is not finite or out of range.
  void validate() const;
};

/// The coordinate frame of an axis from start to target.
struct AxisFrame {
  Vec3 axis = Vec3::UnitX();   ///< unit axis u: (e - s)/|e - s|, or +X when degenerate
  Vec3 zero = Vec3::UnitZ();   ///< unit e1, orthogonal to u: the phi = 0 direction
  Vec3 quarter = -Vec3::UnitY();  ///< unit e2 = u x e1: the phi = pi/2 direction
  double length_m = 0.0;       ///< |e - s|, metres
  bool degenerate = true;      ///< length_m < options.min_axis_length_m
};

/// The frame of the axis s -> e. A pure function of (start, target, options), used identically
/// by encode and decode (so a round trip is exact). The phi = 0 reference is
///   ref = Z_perp + lambda(|Z_perp|) X_perp,   lambda(s) = max(0, 1 - s / sin(cone))^2,
/// with Z_perp, X_perp the projections of +Z and +X onto the plane orthogonal to u: exactly the
/// paper's projection of the vertical when the axis is at least `vertical_cone_deg` from
/// vertical, +X_perp for an exactly vertical axis, a C1 blend in between. If ref vanishes (one
/// axis direction per hemisphere inside the cone) the frame uses perpendicular_towards(u, +Y).
/// Throws ParameterError if start or target is not finite, or on bad options.
[[nodiscard]] AxisFrame axis_frame(const Vec3& start, const Vec3& target,
                                   const EndpointTrajectoryOptions& options = {});

/// Encodes sampled positions (frames x 3, frames >= 2, metres) into the curves (frames x 4:
/// p, r, cos phi, sin phi) about the axis start -> target. The samples need not start at
/// `start` nor end at `target` (the curves then do not vanish at the ends; decode still imposes
/// the endpoints). Throws ParameterError on a wrong shape, fewer than 2 frames or non-finite
/// values.
[[nodiscard]] Eigen::MatrixXd encode_endpoint_samples(
    const Eigen::Ref<const Eigen::MatrixXd>& positions, const Vec3& start, const Vec3& target,
    const EndpointTrajectoryOptions& options = {});

/// Decodes curves (frames x 4, frames >= 2) about a new start and target into positions
/// (frames x 3). (cos phi, sin phi) is renormalised (direction e1 if both are ~0, below 1e-12);
/// the first row is exactly `start` and the last exactly `target`, whatever the curve values
/// there. Throws ParameterError on a wrong shape or non-finite values.
[[nodiscard]] Eigen::MatrixXd decode_endpoint_samples(
    const Eigen::Ref<const Eigen::MatrixXd>& curves, const Vec3& start, const Vec3& target,
    const EndpointTrajectoryOptions& options = {});

/// B-spline-coded form: encodes positions (fit.frames() x 3) into coefficients (m x 4,
/// columns as EndpointCurve). p and r are fitted with their end coefficients fixed (p: 0 and 1,
/// r: 0 and 0; so decoding reproduces the endpoints without any correction), cos phi and sin phi
/// by the plain least-squares fit. Throws ParameterError as encode_endpoint_samples, or if
/// positions.rows() != fit.frames().
[[nodiscard]] Eigen::MatrixXd encode_endpoint_coefficients(
    const Eigen::Ref<const Eigen::MatrixXd>& positions, const Vec3& start, const Vec3& target,
    const BSplineFit& fit, const EndpointTrajectoryOptions& options = {});

/// Position at normalised time t (clamped to [0, 1]) of the trajectory with coefficients
/// (m x 4, m = basis.size()) about a new start and target. The end coefficients of p and r are
/// imposed (p: 0, 1; r: 0, 0) whatever their stored values, so the result at t = 0 is exactly
/// `start` and at t = 1 exactly `target`, for any finite coefficients. No allocation.
/// A negative r (possible for free or fitted coefficients) mirrors the point through the axis.
/// Throws ParameterError on a wrong shape, non-finite coefficients or a NaN t.
[[nodiscard]] Vec3 decode_endpoint_at(const Eigen::Ref<const Eigen::MatrixXd>& coefficients,
                                      const BSplineBasis& basis, const Vec3& start,
                                      const Vec3& target, double t,
                                      const EndpointTrajectoryOptions& options = {});

/// Positions (frames x 3, frames >= 2) at t_i = i / (frames - 1) decoded from coefficients, as
/// decode_endpoint_at at every frame (the frame is computed once).
[[nodiscard]] Eigen::MatrixXd decode_endpoint_coefficients(
    const Eigen::Ref<const Eigen::MatrixXd>& coefficients, const BSplineBasis& basis,
    const Vec3& start, const Vec3& target, int frames,
    const EndpointTrajectoryOptions& options = {});

/// Radial-vector form (EndpointVectorCurve): encodes positions (fit.frames() x 3) into
/// coefficients (m x 3: p, w1, w2), every curve fitted with its end coefficients fixed (p: 0
/// and 1, w1 and w2: 0 and 0). The frame and the degenerate cases are those of
/// encode_endpoint_samples (a degenerate axis: p(t) = t). Throws as encode_endpoint_coefficients.
[[nodiscard]] Eigen::MatrixXd encode_endpoint_vector_coefficients(
    const Eigen::Ref<const Eigen::MatrixXd>& positions, const Vec3& start, const Vec3& target,
    const BSplineFit& fit, const EndpointTrajectoryOptions& options = {});

/// Positions (frames x 3, frames >= 2) at t_i = i / (frames - 1) decoded from radial-vector
/// coefficients (m x 3) about a new start and target, x = (1 - p) s + p e + w1 e1 + w2 e2 with
/// the end coefficients of every curve imposed (p: 0, 1; w: 0, 0), so the first row is exactly
/// `start` and the last exactly `target` for any finite coefficients; never NaN. Throws
/// ParameterError on a wrong shape or non-finite coefficients.
[[nodiscard]] Eigen::MatrixXd decode_endpoint_vector_coefficients(
    const Eigen::Ref<const Eigen::MatrixXd>& coefficients, const BSplineBasis& basis,
    const Vec3& start, const Vec3& target, int frames,
    const EndpointTrajectoryOptions& options = {});

/// The paper's relative axial velocity v(t) = p'(t) (per unit normalised time; multiply by
/// |a| / duration for metres per second along the axis), with the end coefficients of p
/// imposed as in decode_endpoint_at. No allocation. Throws ParameterError as decode_endpoint_at.
[[nodiscard]] double axial_velocity_at(const Eigen::Ref<const Eigen::MatrixXd>& coefficients,
                                       const BSplineBasis& basis, double t);

}  // namespace mopred
