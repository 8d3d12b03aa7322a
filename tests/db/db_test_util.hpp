#pragma once
// Helpers of the mopred::db tests: scratch folders, synthetic arm3 trials, settings.
#include <unistd.h>

#include <atomic>
#include <cmath>
#include <filesystem>
#include <string>

#include "mopred/db/import.hpp"
#include "mopred/io/linkage_json.hpp"
#include "mopred/io/read_motion.hpp"
#include "mopred/io/trc.hpp"

namespace mopred::dbtest {

/// A fresh empty folder under the system temp dir, removed on destruction.
class ScratchDir {
 public:
  explicit ScratchDir(const std::string& tag) {
    static std::atomic<int> counter{0};
    path_ = std::filesystem::temp_directory_path() /
            ("mopred_" + tag + "_" + std::to_string(::getpid()) + "_" + std::to_string(counter++));
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~ScratchDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;
  [[nodiscard]] std::string file(const std::string& name) const { return (path_ / name).string(); }
  [[nodiscard]] const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

inline Linkage arm3() { return io::load_linkage(std::string(MOPRED_SOURCE_DIR) + "/linkages/arm3.json").linkage; }

/// A smooth reaching motion of the arm3 markers (labels RSHOULDER, RELBOW, RWRIST), `frames` at
/// 100 Hz, varied by `seed`. Marker `gap_marker` is missing for `gap_frames` frames from frame 10.
inline RawMotion synthetic_arm(int frames, int seed, int gap_marker = -1, int gap_frames = 0) {
  RawMotion r;
  r.labels = {"RSHOULDER", "RELBOW", "RWRIST"};
  r.rate_hz = 100.0;
  r.xyz.setZero(frames, 9);
  r.missing.setConstant(frames, 3, false);
  for (int f = 0; f < frames; ++f) {
    const double t = f / 100.0, s = 0.1 * seed;
    const double base[3][3] = {{0.0, 0.0, 1.4}, {0.02, -0.1, 1.12}, {0.18, -0.17, 0.93}};
    for (int m = 0; m < 3; ++m)
      for (int k = 0; k < 3; ++k)
        r.xyz(f, 3 * m + k) = base[m][k] + m * 0.05 * std::sin(1.3 * t + s + k) + 0.001 * seed * k;
  }
  if (gap_marker >= 0)
    for (int f = 10; f < 10 + gap_frames && f < frames; ++f) {
      r.missing(f, gap_marker) = true;
      for (int k = 0; k < 3; ++k) r.xyz(f, 3 * gap_marker + k) = 0.0;
    }
  return r;
}

inline db::ImportSettings identity_settings(const Linkage& lk) {
  db::ImportSettings s{lk, db::identity_map(lk), "identity-test", {}, std::nullopt, std::nullopt, std::nullopt};
  return s;
}

/// The TRC text of a stored trial's motion: what `mopred db export --out x.trc` writes.
inline std::string export_trc_text(const db::TrialRecord& t) {
  return io::write_trc_text(io::to_raw_motion(*t.motion, t.source_file), "export.trc");
}

}  // namespace mopred::dbtest
