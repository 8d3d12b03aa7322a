#pragma once
// Helpers for the data tests that read ../shared/data (MOPRED_SHARED_DATA): skip with a clear
// message when a folder is absent, and read a file whole.
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "mopred/motion/raw_motion.hpp"

/// In a TEST body: skip the test, naming the folder, when `dir` does not exist.
#define MOPRED_REQUIRE_DIR(dir)                                                               \
  do {                                                                                        \
    if (!std::filesystem::is_directory(dir)) {                                                \
      GTEST_SKIP() << "shared data folder " << (dir) << " is absent (MOPRED_SHARED_DATA)";   \
    }                                                                                         \
  } while (0)

namespace mopred::testing {

inline std::string file_text(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

inline std::vector<std::uint8_t> file_bytes(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

/// What every reader must return: consistent shapes, a finite positive rate, every value finite,
/// missing samples exactly 0.
inline void expect_clean_raw(const RawMotion& m) {
  const auto np = static_cast<Eigen::Index>(m.labels.size());
  ASSERT_EQ(m.xyz.cols(), 3 * np);
  ASSERT_EQ(m.missing.rows(), m.xyz.rows());
  ASSERT_EQ(m.missing.cols(), np);
  EXPECT_TRUE(std::isfinite(m.rate_hz) && m.rate_hz > 0) << m.rate_hz;
  EXPECT_TRUE(m.xyz.allFinite());
  for (Eigen::Index f = 0; f < m.xyz.rows(); ++f) {
    for (Eigen::Index k = 0; k < np; ++k) {
      if (m.missing(f, k)) {
        ASSERT_EQ(m.xyz.block(f, 3 * k, 1, 3).cwiseAbs().maxCoeff(), 0.0) << f << " " << k;
      }
    }
  }
}

}  // namespace mopred::testing
