#pragma once
/// @file placement.hpp
/// A motion placed in a body-fixed floor frame at its first frame: recordings made in different
/// places and headings (the CMU clips: subjects up to a metre apart, facing three ways)
/// become comparable, as the paper's subjects were, standing at one place and facing one way.
/// `mopred import --place ORIGIN,LEFT,RIGHT` (docs/database.md). Pure computation.
#include <string>

#include "mopred/motion/motion.hpp"

namespace mopred {

/// The motion rotated about the vertical (z) and shifted horizontally, one rigid motion for all
/// frames, so that at frame 0 marker `origin` is at x = y = 0 (its height unchanged) and the
/// horizontal direction from marker `right` to marker `left` is +y: the body faces +x, its left
/// is +y (mopred's frame). Heights and every distance are unchanged; a placed motion comes back
/// unchanged (to rounding).
/// @throws ParameterError naming a marker the motion lacks (listing its markers), or when `left`
///   and `right` are less than 1 mm apart horizontally at frame 0 (no heading).
[[nodiscard]] Motion place_at_origin(const Motion& motion, const std::string& origin, const std::string& left,
                                     const std::string& right);

}  // namespace mopred
