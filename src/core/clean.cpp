#include "mopred/motion/clean.hpp"

#include <algorithm>
#include <cmath>

#include "mopred/error.hpp"

namespace mopred {
namespace {

// Lagrange interpolation through (t_k, y_k), k < n (n <= 4), evaluated at t.
double lagrange(const double* t, const double* y, int n, double x) {
  double sum = 0.0;
  for (int i = 0; i < n; ++i) {
    double w = 1.0;
    for (int j = 0; j < n; ++j)
      if (j != i) w *= (x - t[j]) / (t[i] - t[j]);
    sum += w * y[i];
  }
  return sum;
}

std::string seconds(double s) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3f s", s);
  return buf;
}

}  // namespace

CleanResult clean_motion(const RawMotion& raw, const CleanOptions& options) {
  if (!(options.max_gap_s >= 0.0) || !(options.resample_hz >= 0.0) || options.min_frames < 2)
    throw ParameterError("clean: max_gap_s and resample_hz must be >= 0 and min_frames >= 2");
  const int frames = raw.frame_count(), markers = raw.marker_count();
  if (raw.xyz.cols() != 3 * markers || raw.missing.rows() != frames || raw.missing.cols() != markers)
    throw ParameterError("clean: inconsistent RawMotion shapes (" + std::to_string(frames) + " frames, " +
                         std::to_string(markers) + " labels, xyz " + std::to_string(raw.xyz.rows()) + " x " +
                         std::to_string(raw.xyz.cols()) + ")");
  CleanResult out;
  CleanReport& rep = out.report;
  rep.source_frames = frames;
  rep.source_rate_hz = raw.rate_hz;
  auto discard = [&](std::string why) {
    rep.discarded = true;
    rep.reason = std::move(why);
    return out;
  };
  if (!std::isfinite(raw.rate_hz) || !(raw.rate_hz > 0.0))
    return discard("rate " + std::to_string(raw.rate_hz) + " Hz is not a usable sampling rate");
  if (markers == 0) return discard("no markers");
  // Missing also where a stored value is not finite (defence: readers should already flag it).
  Eigen::Matrix<bool, Eigen::Dynamic, Eigen::Dynamic> miss = raw.missing;
  for (int f = 0; f < frames; ++f)
    for (int m = 0; m < markers; ++m)
      if (!raw.xyz.block<1, 3>(f, 3 * m).allFinite()) miss(f, m) = true;
  int first = 0, last = frames - 1;
  while (first < frames && miss.row(first).any()) ++first;
  while (last >= first && miss.row(last).any()) --last;
  if (first > last) return discard("no frame has every marker");
  rep.trimmed_leading = first;
  rep.trimmed_trailing = frames - 1 - last;
  const int n = last - first + 1;
  if (n < options.min_frames)
    return discard(std::to_string(n) + " complete frames after trimming; at least " +
                   std::to_string(options.min_frames) + " needed");
  const int max_gap = static_cast<int>(std::floor(options.max_gap_s * raw.rate_hz + 1e-9));

  Eigen::Matrix3Xd data(3, static_cast<Eigen::Index>(n) * markers);
  for (int m = 0; m < markers; ++m) {
    for (int f = first; f <= last; ++f)
      data.col(static_cast<Eigen::Index>(f - first) * markers + m) = raw.xyz.block<1, 3>(f, 3 * m).transpose();
    for (int f = first; f <= last;) {
      if (!miss(f, m)) { ++f; continue; }
      int g = f;
      while (g <= last && miss(g, m)) ++g;  // gap [f, g)
      const int len = g - f;
      if (len > max_gap)
        return discard("marker '" + raw.labels[m] + "': gap of " + std::to_string(len) + " frames (" +
                       seconds(len / raw.rate_hz) + ") at frame " + std::to_string(f) + " exceeds " +
                       seconds(options.max_gap_s));
      // Up to two valid samples on each side (within the trimmed range).
      double t[4], y[4];
      int idx[4], k = 0;
      for (int b = f - 1, c = 0; b >= first && c < 2; --b)
        if (!miss(b, m)) { idx[k++] = b; ++c; }
      for (int a = g, c = 0; a <= last && c < 2; ++a)
        if (!miss(a, m)) { idx[k++] = a; ++c; }
      for (int axis = 0; axis < 3; ++axis) {
        for (int i = 0; i < k; ++i) {
          t[i] = idx[i];
          y[i] = raw.xyz(idx[i], 3 * m + axis);
        }
        for (int h = f; h < g; ++h)
          data(axis, static_cast<Eigen::Index>(h - first) * markers + m) = lagrange(t, y, k, h);
      }
      rep.filled.push_back({m, f, len});
      f = g;
    }
  }
  Motion motion(raw.labels, raw.rate_hz, std::move(data));
  if (options.resample_hz > 0.0 && std::abs(options.resample_hz - raw.rate_hz) > 1e-9 * raw.rate_hz) {
    motion = resample(motion, options.resample_hz);
    rep.resampled_hz = options.resample_hz;
  }
  out.motion = std::move(motion);
  return out;
}

Motion resample(const Motion& motion, double rate_hz) {
  if (!std::isfinite(rate_hz) || !(rate_hz > 0.0))
    throw ParameterError("resample: rate " + std::to_string(rate_hz) + " Hz; expected a finite rate > 0");
  const int frames = motion.frame_count(), markers = motion.marker_count();
  const double duration = motion.duration_s();
  const int n = static_cast<int>(std::floor(duration * rate_hz + 1e-9)) + 1;
  Eigen::Matrix3Xd data(3, static_cast<Eigen::Index>(n) * markers);
  for (int k = 0; k < n; ++k) {
    const double u = k / rate_hz * motion.rate_hz();  // position in source frames
    const int i = std::clamp(static_cast<int>(std::floor(u)), 0, std::max(0, frames - 2));
    const double s = std::clamp(u - i, 0.0, 1.0);
    for (int m = 0; m < markers; ++m) {
      const Vec3 p1 = motion.at(i, m);
      const Vec3 p2 = motion.at(std::min(i + 1, frames - 1), m);
      const Vec3 p0 = i > 0 ? motion.at(i - 1, m) : Vec3(2 * p1 - p2);
      const Vec3 p3 = i + 2 < frames ? motion.at(i + 2, m) : Vec3(2 * p2 - p1);
      // Catmull-Rom: exact on the samples, C1, reproduces linear motion.
      const double s2 = s * s, s3 = s2 * s;
      data.col(static_cast<Eigen::Index>(k) * markers + m) =
          0.5 * ((2 * p1) + (-p0 + p2) * s + (2 * p0 - 5 * p1 + 4 * p2 - p3) * s2 + (-p0 + 3 * p1 - 3 * p2 + p3) * s3);
    }
  }
  return Motion(motion.markers(), rate_hz, std::move(data));
}

}  // namespace mopred
