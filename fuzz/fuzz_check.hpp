#pragma once
// Shared by the fuzz targets: the invariants every RawMotion a reader returns must satisfy.
// A violation aborts, so libFuzzer (or the replay driver) reports it as a crash.
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "mopred/motion/raw_motion.hpp"

namespace mopred::fuzz {

inline void check_motion(const RawMotion& m) {
  const auto np = static_cast<Eigen::Index>(m.labels.size());
  bool ok = m.xyz.cols() == 3 * np && m.missing.rows() == m.xyz.rows() && m.missing.cols() == np &&
            std::isfinite(m.rate_hz) && m.rate_hz > 0;
  for (Eigen::Index f = 0; ok && f < m.xyz.rows(); ++f) {
    for (Eigen::Index k = 0; ok && k < np; ++k) {
      for (int c = 0; c < 3; ++c) {
        const double v = m.xyz(f, 3 * k + c);
        if (!std::isfinite(v) || (m.missing(f, k) && v != 0.0)) ok = false;
      }
    }
  }
  if (!ok) {
    std::fprintf(stderr, "fuzz: reader returned an inconsistent RawMotion\n");
    std::abort();
  }
}

}  // namespace mopred::fuzz
