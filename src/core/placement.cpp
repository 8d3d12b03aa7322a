// A motion placed in a body-fixed floor frame. See include/mopred/motion/placement.hpp.
#include "mopred/motion/placement.hpp"

#include <algorithm>
#include <cmath>

#include "mopred/error.hpp"

namespace mopred {
namespace {

int marker_index(const Motion& motion, const std::string& name) {
  const auto& names = motion.markers();
  const auto it = std::find(names.begin(), names.end(), name);
  if (it != names.end()) return static_cast<int>(it - names.begin());
  std::string list;
  for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
  throw ParameterError("placement: the motion has no marker '" + name + "' (markers: " + list + ")");
}

}  // namespace

Motion place_at_origin(const Motion& motion, const std::string& origin, const std::string& left,
                       const std::string& right) {
  const int o = marker_index(motion, origin), l = marker_index(motion, left), r = marker_index(motion, right);
  const Vec3 across = motion.at(0, l) - motion.at(0, r);
  const double horizontal = std::hypot(across.x(), across.y());
  if (!(horizontal >= 1e-3))
    throw ParameterError("placement: markers '" + left + "' and '" + right + "' are " + std::to_string(horizontal) +
                         " m apart horizontally at frame 0; expected at least 1 mm to give a heading");
  // Rotation about z taking the unit horizontal (right -> left) direction c = (cx, cy) to +y.
  const double cx = across.x() / horizontal, cy = across.y() / horizontal;
  Eigen::Matrix3d rot;
  rot << cy, -cx, 0.0, cx, cy, 0.0, 0.0, 0.0, 1.0;
  const Vec3 o0 = motion.at(0, o);
  const Vec3 shift(o0.x(), o0.y(), 0.0);
  Eigen::Matrix3Xd data = rot * (motion.data().colwise() - shift);
  return Motion(motion.markers(), motion.rate_hz(), std::move(data));
}

}  // namespace mopred
