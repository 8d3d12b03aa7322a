#pragma once
/// @file raw_motion.hpp
/// RawMotion: marker trajectories exactly as read from a file, before cleaning. Every reader in
/// mopred::io (C3D, TRC, BVH, ...) produces one, converted to metres and to mopred's frame
/// (Z up; see docs/formats.md for the axis change each reader applies).
#include <string>
#include <vector>

#include <Eigen/Core>

namespace mopred {

struct RawMotion {
  std::vector<std::string> labels;  ///< one per marker, as in the file (trimmed)
  double rate_hz = 0.0;             ///< sampling rate
  /// frames x (3 * markers): row f holds x,y,z of marker 0, then marker 1, ... (metres).
  /// Missing samples hold 0 and are flagged in `missing`.
  Eigen::MatrixXd xyz;
  /// frames x markers: true where the sample is missing (residual < 0, NaN, blank, ...).
  Eigen::Matrix<bool, Eigen::Dynamic, Eigen::Dynamic> missing;
  std::string source;               ///< file the motion was read from
  std::string source_units;         ///< units as declared by the file ("mm", "m", ...)
  /// Time of each frame in seconds as stored in the file (TRC time column), or empty when the
  /// format has none (C3D): then frame f is at f / rate_hz.
  std::vector<double> time_s;
  /// Things the reader tolerated but a user should know (e.g. a header rate that disagrees with
  /// the time column, a parameter section that runs into the data). Empty for a clean file.
  std::vector<std::string> warnings;

  [[nodiscard]] int frame_count() const noexcept { return static_cast<int>(xyz.rows()); }
  [[nodiscard]] int marker_count() const noexcept { return static_cast<int>(labels.size()); }
};

}  // namespace mopred
