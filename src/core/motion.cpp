#include "mopred/motion/motion.hpp"

#include <cmath>

namespace mopred {

Motion::Motion(std::vector<std::string> markers, double rate_hz, Eigen::Matrix3Xd data)
    : markers_(std::move(markers)), rate_hz_(rate_hz), data_(std::move(data)) {
  if (markers_.empty()) throw ParameterError("motion: no markers");
  if (!std::isfinite(rate_hz_) || !(rate_hz_ > 0.0))
    throw ParameterError("motion: rate " + std::to_string(rate_hz_) + " Hz; expected a finite rate > 0");
  if (data_.cols() % marker_count() != 0 || data_.cols() == 0)
    throw ParameterError("motion: " + std::to_string(data_.cols()) + " columns is not a whole number of " +
                         std::to_string(marker_count()) + "-marker frames");
  if (!data_.allFinite()) throw ParameterError("motion: a coordinate is not finite");
}

}  // namespace mopred
