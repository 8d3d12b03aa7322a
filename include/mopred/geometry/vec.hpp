#pragma once
/// @file vec.hpp
/// Small vector helpers on Eigen types used by the chain coding. All positions are in metres.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>

namespace mopred {

using Vec3 = Eigen::Vector3d;
/// 3 x N matrix of marker positions, one column per marker (metres).
using Positions = Eigen::Matrix3Xd;

/// A unit vector perpendicular to the unit vector `u`, as close as possible to `ref`.
/// If `ref` is (nearly) parallel to `u`, the world axis least aligned with `u` is used instead, so
/// the result is always finite and unit. Deterministic.
inline Vec3 perpendicular_towards(const Vec3& u, const Vec3& ref) noexcept {
  Vec3 p = ref - ref.dot(u) * u;
  double n = p.norm();
  if (n > 1e-9 * (ref.norm() + 1e-300) && n > 1e-300) return p / n;
  const Vec3 a = u.cwiseAbs();
  Vec3 axis = Vec3::UnitX();
  if (a.y() <= a.x() && a.y() <= a.z()) axis = Vec3::UnitY();
  else if (a.z() <= a.x() && a.z() <= a.y()) axis = Vec3::UnitZ();
  p = axis - axis.dot(u) * u;
  return p.normalized();
}

/// True when every coefficient is finite.
template <typename Derived>
inline bool all_finite(const Eigen::MatrixBase<Derived>& m) noexcept {
  return m.allFinite();
}

}  // namespace mopred
