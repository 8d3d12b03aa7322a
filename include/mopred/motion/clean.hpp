#pragma once
/// @file clean.hpp
/// From a RawMotion in a linkage's marker order (after apply_marker_map) to a clean Motion:
///  1. leading and trailing frames where any marker is missing are trimmed (never extrapolated);
///  2. interior gaps of at most `max_gap_s` are filled by cubic interpolation in time through the
///     two valid samples on each side of the gap (fewer where the trial offers fewer: quadratic or
///     linear), per coordinate;
///  3. a longer gap discards the trial, with the reason (marker, first frame, length) in the report;
///  4. optionally the motion is resampled to `resample_hz` by cubic (Catmull-Rom) interpolation.
/// Defaults and the rationale are in docs/cleaning.md.
#include <optional>
#include <string>
#include <vector>

#include "mopred/motion/motion.hpp"
#include "mopred/motion/raw_motion.hpp"

namespace mopred {

struct CleanOptions {
  double max_gap_s = 0.10;   ///< longest interior gap that is filled (seconds)
  double resample_hz = 0.0;  ///< 0: keep the source rate
  int min_frames = 8;        ///< fewer frames after trimming discards the trial
};

struct Gap {
  int marker = 0;       ///< marker index (linkage order)
  int first_frame = 0;  ///< first missing frame (source frame index)
  int frames = 0;       ///< number of missing frames
};

struct CleanReport {
  int source_frames = 0;
  double source_rate_hz = 0.0;
  int trimmed_leading = 0;   ///< frames cut at the start (some marker missing)
  int trimmed_trailing = 0;  ///< frames cut at the end
  std::vector<Gap> filled;   ///< interior gaps filled
  bool discarded = false;
  std::string reason;        ///< why the trial was discarded (empty otherwise)
  double resampled_hz = 0.0; ///< rate after resampling (0: not resampled)
};

struct CleanResult {
  std::optional<Motion> motion;  ///< empty when discarded
  CleanReport report;
};

/// Cleans `raw` (labels = the motion's marker names). Never throws for data problems (those
/// discard the trial with a reason); throws ParameterError for bad options or inconsistent shapes.
[[nodiscard]] CleanResult clean_motion(const RawMotion& raw, const CleanOptions& options = {});

/// Resamples a motion to `rate_hz` by Catmull-Rom interpolation (endpoints kept).
[[nodiscard]] Motion resample(const Motion& motion, double rate_hz);

}  // namespace mopred
