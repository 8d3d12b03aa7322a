#pragma once
/// @file marker_map.hpp
/// Marker maps: from the labels (or skeleton joints) of a source file to a linkage's markers, with
/// a unit factor and an axis change; a linkage marker may be a weighted combination of several
/// sources (a "virtual marker", e.g. a hip centre from two pelvis markers). The JSON file format is
/// read by mopred::io (marker_map_json.hpp) and documented in docs/marker-maps.md.
#include <string>
#include <vector>

#include <Eigen/Core>

#include "mopred/linkage/linkage.hpp"
#include "mopred/motion/raw_motion.hpp"

namespace mopred {

struct MarkerSource {
  std::vector<std::string> labels;  ///< source labels
  std::vector<double> weights;      ///< one per label; sum to 1 (checked)
};

struct MarkerMap {
  std::string id;
  std::string linkage_id;           ///< the linkage whose markers this map produces
  std::string description;
  double unit_to_m = 1.0;           ///< source coordinate * unit_to_m = metres
  /// Axis change: mopred = axes * (unit_to_m * source). A signed permutation or any rotation
  /// (orthonormal, det +1; checked).
  Eigen::Matrix3d axes = Eigen::Matrix3d::Identity();
  /// For each mapped linkage marker: its name and sources. Every linkage marker must be mapped.
  std::vector<std::pair<std::string, MarkerSource>> markers;
};

/// Checks a map against a linkage: linkage id matches, every linkage marker mapped once and only
/// linkage markers, weights positive-length, finite, summing to 1, axes a rotation.
/// Throws Error naming the marker or field.
void validate_marker_map(const MarkerMap& map, const Linkage& linkage);

/// Applies a map: returns a RawMotion whose labels are the linkage's markers in linkage order.
/// A target sample is missing when any of its sources is missing. Throws Error naming the source
/// labels the motion lacks (all of them, so a user can fix a map at once).
[[nodiscard]] RawMotion apply_marker_map(const RawMotion& motion, const MarkerMap& map,
                                         const Linkage& linkage);

}  // namespace mopred
