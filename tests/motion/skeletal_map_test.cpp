// The shipped skeletal marker maps (linkages/maps/cmu-bvh.json, cmu-asf.json, bandai-namco-bvh.json)
// on the real clips of ../shared/data: every CMU BVH clip, the 02_06 ASF/AMC take and every Bandai
// Namco clip are read through the import dispatch (io::read_motion: file units, Z up), mapped to
// humosim23 and checked: no missing sample, plausible and (for rigid links) constant segment
// lengths, a plausible stature estimate, and an exact whole-body stretch-pivot round trip.
// Prints the table copied into docs/marker-maps.md. Skips when the shared data is absent.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <limits>
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "mopred/chain/body_plan.hpp"
#include "mopred/io/bvh.hpp"
#include "mopred/io/linkage_json.hpp"
#include "mopred/io/marker_map_json.hpp"
#include "mopred/io/read_motion.hpp"
#include "mopred/motion/marker_map.hpp"

namespace mopred {
namespace {

namespace fs = std::filesystem;

const std::string kSource = MOPRED_SOURCE_DIR;
const std::string kData = MOPRED_SHARED_DATA;

/// Trochanterion height / stature in ANSUR II (0.513 men, 0.519 women; docs/skeletal-formats.md).
constexpr double kHipHeightPerStature = 0.516;

struct Row {
  std::string clip;
  int frames = 0;
  double stature_m = 0.0;   // max over frames of mean hip height above the lowest foot marker / 0.516
  double head_top_m = 0.0;  // max over frames of NASION height above the lowest foot marker
  double upper_arm_m = 0.0, forearm_m = 0.0, thigh_m = 0.0, shank_m = 0.0;  // right and left averaged
  double worst_rigid_cv = 0.0;                 // largest coefficient of variation of a rigid link
  std::vector<std::pair<std::string, double>> exempt_cv;  // the documented non-rigid links
  double worst_round_trip_m = 0.0;
};

std::vector<std::string> files_in(const std::string& dir, const std::string& ext, bool recursive) {
  std::vector<std::string> v;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return v;
  if (recursive) {
    for (const auto& e : fs::recursive_directory_iterator(dir))
      if (e.is_regular_file() && e.path().extension() == ext) v.push_back(e.path().string());
  } else {
    for (const auto& e : fs::directory_iterator(dir))
      if (e.is_regular_file() && e.path().extension() == ext) v.push_back(e.path().string());
  }
  std::sort(v.begin(), v.end());
  return v;
}

class SkeletalMap : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!fs::is_directory(kData + "/cmu") || !fs::is_directory(kData + "/bandai-namco/data"))
      GTEST_SKIP() << "real data not found at " << kData << " (cmu/, bandai-namco/data/; set -DMOPRED_SHARED_DATA)";
  }

  const io::LinkageFile lf_ = io::load_linkage(kSource + "/linkages/humosim23.json");
  const Linkage& linkage_ = lf_.linkage;
  const BodyPlan plan_{lf_.linkage};

  int marker(const char* name) const { return linkage_.marker_index(name); }

  /// Index of the link joining markers a and b (either order).
  int link(const char* a, const char* b) const {
    const int ia = marker(a), ib = marker(b);
    for (int i = 0; i < linkage_.link_count(); ++i) {
      const Link& l = linkage_.links()[static_cast<std::size_t>(i)];
      if ((l.proximal == ia && l.distal == ib) || (l.proximal == ib && l.distal == ia)) return i;
    }
    ADD_FAILURE() << "no link " << a << "-" << b << " in humosim23";
    return 0;
  }

  /// Reads `path` through the import dispatch, applies `map` and checks the result. `exempt`: link
  /// names ("proximal-distal") that span articulations of the source skeleton and so may change
  /// length (docs/marker-maps.md).
  Row check_clip(const std::string& path, const std::string& clip, const MarkerMap& map,
                 const std::set<std::string>& exempt) {
    Row row;
    row.clip = clip;
    const RawMotion raw = io::read_motion(path);
    const RawMotion m = apply_marker_map(raw, map, linkage_);
    row.frames = m.frame_count();
    EXPECT_GT(row.frames, 0) << clip;
    EXPECT_EQ(m.missing.count(), 0) << clip << ": missing samples";
    EXPECT_TRUE(m.xyz.allFinite()) << clip;

    const int markers = linkage_.marker_count();
    const int links = linkage_.link_count();
    std::vector<double> sum(static_cast<std::size_t>(links), 0.0), sum2(sum), lo(sum), hi(sum);
    std::fill(lo.begin(), lo.end(), std::numeric_limits<double>::infinity());
    std::fill(hi.begin(), hi.end(), 0.0);
    const int feet[] = {marker("LANKLE"), marker("RANKLE"), marker("LBOF"), marker("RBOF")};
    const int lhip = marker("LHIP"), rhip = marker("RHIP"), nasion = marker("NASION");
    double hip_above_foot = 0.0, head_above_foot = 0.0;

    BodyWorkspace ws(plan_);
    Eigen::VectorXd params(plan_.param_count());
    Positions x(3, markers);
    for (int f = 0; f < row.frames; ++f) {
      for (int k = 0; k < markers; ++k)
        for (int c = 0; c < 3; ++c) x(c, k) = m.xyz(f, 3 * k + c);
      const std::vector<double> len = measure_link_lengths(linkage_, x);
      for (int i = 0; i < links; ++i) {
        const auto u = static_cast<std::size_t>(i);
        sum[u] += len[u];
        sum2[u] += len[u] * len[u];
        lo[u] = std::min(lo[u], len[u]);
        hi[u] = std::max(hi[u], len[u]);
      }
      double foot = std::numeric_limits<double>::infinity();
      for (int k : feet) foot = std::min(foot, x(2, k));
      hip_above_foot = std::max(hip_above_foot, 0.5 * (x(2, lhip) + x(2, rhip)) - foot);
      head_above_foot = std::max(head_above_foot, x(2, nasion) - foot);

      if (f % 10 == 0) {  // whole-body round trip with the frame's own lengths
        encode_body(plan_, x, params, ws);
        Positions y = Positions::Zero(3, markers);
        for (int i : linkage_.input_markers()) y.col(i) = x.col(i);
        const BodyDecodeReport rep = decode_body(plan_, BodyLengths(plan_, len), params, y, ws);
        EXPECT_FALSE(rep.clamped) << clip << " frame " << f;
        row.worst_round_trip_m = std::max(row.worst_round_trip_m, (y - x).cwiseAbs().maxCoeff());
      }
    }
    EXPECT_LT(row.worst_round_trip_m, 1e-6) << clip;

    const double n = row.frames;
    for (int i = 0; i < links; ++i) {
      const auto u = static_cast<std::size_t>(i);
      const double mean = sum[u] / n;
      const double var = std::max(0.0, sum2[u] / n - mean * mean);
      const double cv = std::sqrt(var) / mean;
      const std::string name = linkage_.link_name(i);
      EXPECT_GT(lo[u], 0.01) << clip << ": link " << name << " shorter than 1 cm";
      EXPECT_LT(hi[u], 0.70) << clip << ": link " << name << " longer than 0.7 m";
      if (exempt.count(name)) {
        row.exempt_cv.emplace_back(name, cv);
      } else {
        EXPECT_LT(cv, 0.01) << clip << ": link " << name << " is not rigid (mean " << mean << " m)";
        row.worst_rigid_cv = std::max(row.worst_rigid_cv, cv);
      }
    }
    const auto mean_of = [&](int i) { return sum[static_cast<std::size_t>(i)] / n; };
    row.upper_arm_m = 0.5 * (mean_of(link("RSHOULDER", "RELBOW")) + mean_of(link("LSHOULDER", "LELBOW")));
    row.forearm_m = 0.5 * (mean_of(link("RELBOW", "RWRIST")) + mean_of(link("LELBOW", "LWRIST")));
    row.thigh_m = 0.5 * (mean_of(link("RHIP", "RKNEE")) + mean_of(link("LHIP", "LKNEE")));
    row.shank_m = 0.5 * (mean_of(link("RKNEE", "RANKLE")) + mean_of(link("LKNEE", "LANKLE")));
    EXPECT_GT(row.upper_arm_m, 0.20) << clip;
    EXPECT_LT(row.upper_arm_m, 0.40) << clip;
    EXPECT_GT(row.forearm_m, 0.15) << clip;
    EXPECT_LT(row.forearm_m, 0.33) << clip;
    EXPECT_GT(row.thigh_m, 0.33) << clip;
    EXPECT_LT(row.thigh_m, 0.55) << clip;
    EXPECT_GT(row.shank_m, 0.30) << clip;
    EXPECT_LT(row.shank_m, 0.50) << clip;

    row.stature_m = hip_above_foot / kHipHeightPerStature;
    row.head_top_m = head_above_foot;
    EXPECT_GE(row.stature_m, 1.5) << clip;
    EXPECT_LE(row.stature_m, 1.95) << clip;
    return row;
  }

  static void print(const std::vector<Row>& rows) {
    std::cout << "| clip | frames | stature~ (m) | head top (m) | upper arm | forearm | thigh | shank | "
                 "worst rigid CV | non-rigid links: CV | round trip (m) |\n|---|---|---|---|---|---|---|---|---|---|---|\n";
    for (const Row& r : rows) {
      char buf[256];
      std::snprintf(buf, sizeof buf, "| %s | %d | %.3f | %.3f | %.3f | %.3f | %.3f | %.3f | %.1e | ", r.clip.c_str(),
                    r.frames, r.stature_m, r.head_top_m, r.upper_arm_m, r.forearm_m, r.thigh_m, r.shank_m,
                    r.worst_rigid_cv);
      std::cout << buf;
      for (const auto& [name, cv] : r.exempt_cv) {
        std::snprintf(buf, sizeof buf, "%s %.1f %% ", name.c_str(), 100.0 * cv);
        std::cout << buf;
      }
      std::snprintf(buf, sizeof buf, "| %.1e |\n", r.worst_round_trip_m);
      std::cout << buf;
    }
  }
};

TEST(SkeletalMapFiles, MapsAreForHumosim23AndCarryTheUnitFactorTheDispatchLeavesOut) {
  const Linkage humosim = io::load_linkage(kSource + "/linkages/humosim23.json").linkage;
  const struct { const char* file; double unit; } maps[] = {
      {"cmu-bvh.json", io::kCmuUnitToM}, {"cmu-asf.json", io::kCmuUnitToM}, {"bandai-namco-bvh.json", io::kBandaiNamcoUnitToM}};
  for (const auto& e : maps) {
    const MarkerMap m = io::load_marker_map(kSource + "/linkages/maps/" + e.file);
    EXPECT_NO_THROW(validate_marker_map(m, humosim)) << e.file;
    // io::read_motion reads skeletal files in file units (read_bvh(path), read_asf_amc(asf, amc)
    // with unit_to_m = 1); the map converts to metres.
    EXPECT_DOUBLE_EQ(m.unit_to_m, e.unit) << e.file;
    EXPECT_EQ(m.axes, Eigen::Matrix3d::Identity()) << e.file << ": the readers already give Z up";
  }
}

TEST_F(SkeletalMap, CmuBvhClipsMapToPlausibleRigidBodiesThatCodeExactly) {
  const MarkerMap map = io::load_marker_map(kSource + "/linkages/maps/cmu-bvh.json");
  const std::vector<std::string> files = files_in(kData + "/cmu", ".bvh", true);
  ASSERT_EQ(files.size(), 13u) << "the 13 CMU BVH clips of shared/data/README.md";
  std::vector<Row> rows;
  for (const std::string& f : files)
    rows.push_back(check_clip(f, fs::path(f).stem().string() + ".bvh", map, {"L5S1-C7T1", "C7T1-TRAGION"}));
  print(rows);
}

TEST_F(SkeletalMap, CmuAsfAmcTakeMapsLikeItsBvh) {
  const MarkerMap map = io::load_marker_map(kSource + "/linkages/maps/cmu-asf.json");
  const std::string amc = kData + "/cmu/02/02_06.amc";
  ASSERT_TRUE(fs::exists(amc) && fs::exists(kData + "/cmu/02/02.asf"));
  const Row asf = check_clip(amc, "02_06.amc (02.asf)", map, {"L5S1-C7T1", "C7T1-TRAGION"});
  // The same take as BVH: the legs are the same bones (docs/skeletal-formats.md), so the same lengths.
  const Row bvh = check_clip(kData + "/cmu/02/02_06.bvh", "02_06.bvh",
                             io::load_marker_map(kSource + "/linkages/maps/cmu-bvh.json"), {"L5S1-C7T1", "C7T1-TRAGION"});
  EXPECT_NEAR(asf.thigh_m, bvh.thigh_m, 1e-3);
  EXPECT_NEAR(asf.shank_m, bvh.shank_m, 1e-3);
  EXPECT_NEAR(asf.upper_arm_m, bvh.upper_arm_m, 1e-3);
  EXPECT_NEAR(asf.forearm_m, bvh.forearm_m, 1e-3);
  print({asf, bvh});
}

TEST_F(SkeletalMap, BandaiNamcoClipsMapToPlausibleRigidBodiesThatCodeExactly) {
  const MarkerMap map = io::load_marker_map(kSource + "/linkages/maps/bandai-namco-bvh.json");
  const std::vector<std::string> files = files_in(kData + "/bandai-namco/data", ".bvh", false);
  ASSERT_EQ(files.size(), 30u) << "the 30 Bandai Namco clips in shared/data/bandai-namco/data";
  std::vector<Row> rows;
  for (const std::string& f : files) {
    std::string clip = fs::path(f).stem().string();
    if (clip.rfind("dataset-2_", 0) == 0) clip = clip.substr(10);
    // The Bandai clavicles start at Shoulder_L/_R, 6 cm below and beside the neck base (C7T1),
    // so C7T1-shoulder spans the sternoclavicular joint.
    rows.push_back(check_clip(f, clip, map, {"L5S1-C7T1", "C7T1-RSHOULDER", "C7T1-LSHOULDER"}));
  }
  print(rows);
}

}  // namespace
}  // namespace mopred
