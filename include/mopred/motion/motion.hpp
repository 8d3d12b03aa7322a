#pragma once
/// @file motion.hpp
/// Motion: a clean trial in a linkage's marker order — every frame complete (no gaps), metres,
/// mopred's frame (Z up), a fixed rate. Built from a RawMotion by clean_motion() (clean.hpp).
#include <string>
#include <vector>

#include "mopred/error.hpp"
#include "mopred/geometry/vec.hpp"

namespace mopred {

class Motion {
 public:
  /// @param markers  marker names, one per column of a frame
  /// @param rate_hz  sampling rate, finite and > 0
  /// @param data     3 x (markers * frames): frame f is columns [f * markers, (f + 1) * markers)
  /// Throws ParameterError for a shape that does not match, a bad rate, or a non-finite value.
  Motion(std::vector<std::string> markers, double rate_hz, Eigen::Matrix3Xd data);

  [[nodiscard]] int marker_count() const noexcept { return static_cast<int>(markers_.size()); }
  [[nodiscard]] int frame_count() const noexcept {
    return markers_.empty() ? 0 : static_cast<int>(data_.cols()) / marker_count();
  }
  [[nodiscard]] double rate_hz() const noexcept { return rate_hz_; }
  /// Time from the first to the last frame, (frames - 1) / rate_hz seconds.
  [[nodiscard]] double duration_s() const noexcept {
    return frame_count() > 1 ? (frame_count() - 1) / rate_hz_ : 0.0;
  }
  [[nodiscard]] const std::vector<std::string>& markers() const noexcept { return markers_; }
  /// Positions of frame f (3 x markers), a view into data().
  [[nodiscard]] auto frame(int f) const { return data_.middleCols(f * marker_count(), marker_count()); }
  /// Position of marker m at frame f.
  [[nodiscard]] Vec3 at(int f, int m) const { return data_.col(f * marker_count() + m); }
  [[nodiscard]] const Eigen::Matrix3Xd& data() const noexcept { return data_; }

 private:
  std::vector<std::string> markers_;
  double rate_hz_;
  Eigen::Matrix3Xd data_;
};

}  // namespace mopred
