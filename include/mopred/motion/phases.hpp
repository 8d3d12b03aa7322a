#pragma once
/// @file phases.hpp
/// Phase extraction: cut a recording into motions from the speed of an end marker (the paper cut
/// its reaches from the right hand). The speed is the central-difference speed smoothed by a
/// centred moving average of `smoothing_s`. A motion starts at the last frame before the speed rises
/// above `start_fraction` x the motion's peak speed and stops at the first frame after it falls
/// below `stop_fraction` x that peak. Movements slower than `min_peak_speed_m_s` or shorter than
/// `min_duration_s` are ignored. Defaults and rationale: docs/cleaning.md.
#include <vector>

#include "mopred/motion/motion.hpp"

namespace mopred {

struct PhaseOptions {
  double start_fraction = 0.05;     ///< of the peak speed of the movement
  double stop_fraction = 0.05;      ///< of the peak speed of the movement
  double min_peak_speed_m_s = 0.10; ///< slower movements are noise (a still hand)
  double min_duration_s = 0.20;     ///< shorter movements are ignored
  double smoothing_s = 0.05;        ///< width of the moving average on the speed
};

struct Phase {
  int first_frame = 0;
  int last_frame = 0;          ///< inclusive
  double peak_speed_m_s = 0.0;
};

/// Speed of marker `marker` at every frame (m/s), smoothed as described above.
[[nodiscard]] std::vector<double> marker_speed(const Motion& motion, int marker, double smoothing_s);

/// Movements of marker `marker`, in time order, non-overlapping. Throws ParameterError for a bad
/// marker index or options.
[[nodiscard]] std::vector<Phase> extract_phases(const Motion& motion, int marker,
                                                const PhaseOptions& options = {});

}  // namespace mopred
