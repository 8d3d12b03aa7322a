#include "mopred/motion/phases.hpp"

#include <algorithm>
#include <cmath>

namespace mopred {

std::vector<double> marker_speed(const Motion& motion, int marker, double smoothing_s) {
  if (marker < 0 || marker >= motion.marker_count())
    throw ParameterError("phases: marker index " + std::to_string(marker) + " out of range (motion has " +
                         std::to_string(motion.marker_count()) + " markers)");
  const int n = motion.frame_count();
  std::vector<double> v(n, 0.0), out(n, 0.0);
  if (n < 2) return out;
  for (int f = 0; f < n; ++f) {
    const int a = std::max(0, f - 1), b = std::min(n - 1, f + 1);
    v[f] = (motion.at(b, marker) - motion.at(a, marker)).norm() * motion.rate_hz() / (b - a);
  }
  const int half = std::max(0, static_cast<int>(std::lround(0.5 * smoothing_s * motion.rate_hz())));
  for (int f = 0; f < n; ++f) {
    const int a = std::max(0, f - half), b = std::min(n - 1, f + half);
    double s = 0.0;
    for (int k = a; k <= b; ++k) s += v[k];
    out[f] = s / (b - a + 1);
  }
  return out;
}

std::vector<Phase> extract_phases(const Motion& motion, int marker, const PhaseOptions& o) {
  if (!(o.start_fraction > 0.0 && o.start_fraction < 1.0) || !(o.stop_fraction > 0.0 && o.stop_fraction < 1.0) ||
      !(o.min_peak_speed_m_s >= 0.0) || !(o.min_duration_s >= 0.0) || !(o.smoothing_s >= 0.0))
    throw ParameterError("phases: fractions must lie in (0, 1), speeds and durations be >= 0");
  const std::vector<double> v = marker_speed(motion, marker, o.smoothing_s);
  const int n = static_cast<int>(v.size());
  std::vector<Phase> phases;
  const double floor_speed = std::min(o.start_fraction, o.stop_fraction) * o.min_peak_speed_m_s;
  int f = 0;
  while (f < n) {
    // Next movement: a run of frames above the noise floor, then its peak.
    while (f < n && v[f] <= floor_speed) ++f;
    if (f >= n) break;
    int g = f;
    while (g < n && v[g] > floor_speed) ++g;
    int peak = f;
    for (int k = f; k < g; ++k)
      if (v[k] > v[peak]) peak = k;
    const double vp = v[peak];
    if (vp >= o.min_peak_speed_m_s) {
      int s = peak, e = peak;
      while (s > f && v[s - 1] > o.start_fraction * vp) --s;
      while (e < g - 1 && v[e + 1] > o.stop_fraction * vp) ++e;
      s = std::max(0, s - 1);
      e = std::min(n - 1, e + 1);
      if ((e - s) / motion.rate_hz() >= o.min_duration_s) phases.push_back({s, e, vp});
    }
    f = g;
  }
  return phases;
}

}  // namespace mopred
