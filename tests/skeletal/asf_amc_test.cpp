// Tests of the ASF/AMC reader (include/mopred/io/asf_amc.hpp): forward kinematics on a hand-made
// skeleton, malformed and truncated input, and CMU subject 02 against the cgspeed BVH of the same
// take in ${MOPRED_SHARED_DATA}/cmu/02.
#include "shared_data.hpp"
#include "mopred/io/asf_amc.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "mopred/io/bvh.hpp"

namespace fs = std::filesystem;
using mopred::testing::file_text;
using mopred::ParseError;
using mopred::RawMotion;
using mopred::io::AsfAmcOptions;
using mopred::io::read_asf_amc;
using mopred::io::read_asf_amc_text;
using mopred::io::SkeletalAxes;

namespace {

const fs::path kCmu02 = fs::path(MOPRED_SHARED_DATA) / "cmu" / "02";

#define REQUIRE_DATA() MOPRED_REQUIRE_DIR(kCmu02)

Eigen::Vector3d at(const RawMotion& m, int f, const std::string& label) {
  const auto it = std::find(m.labels.begin(), m.labels.end(), label);
  EXPECT_NE(it, m.labels.end()) << label;
  const auto k = static_cast<Eigen::Index>(std::max<std::ptrdiff_t>(it - m.labels.begin(), 0));
  return m.xyz.block(f, 3 * std::min<Eigen::Index>(k, static_cast<Eigen::Index>(m.labels.size()) - 1), 1, 3).transpose();
}

void expect_clean(const RawMotion& m) {
  mopred::testing::expect_clean_raw(m);
}

// Two bones: "up" along +Y (axis 0 0 90: its x axis points along global +Y), "out" along +X.
const char* kAsf =
    "# hand-made\n"
    ":version 1.10\n"
    ":name test\n"
    ":units\n"
    "  mass 1.0\n"
    "  length 1\n"
    "  angle deg\n"
    ":documentation\n"
    "  anything here\n"
    ":root\n"
    "  order TX TY TZ RX RY RZ\n"
    "  axis XYZ\n"
    "  position 0 0 0\n"
    "  orientation 0 0 0\n"
    ":bonedata\n"
    "  begin\n"
    "    id 1\n"
    "    name up\n"
    "    direction 0 1 0\n"
    "    length 2\n"
    "    axis 0 0 90 XYZ\n"
    "    dof rx rz\n"
    "    limits (-180 180)\n"
    "           (-180 180)\n"
    "  end\n"
    "  begin\n"
    "    id 2\n"
    "    name out\n"
    "    direction 1 0 0\n"
    "    length 1\n"
    "    axis 0 0 0 XYZ\n"
    "  end\n"
    ":hierarchy\n"
    "  begin\n"
    "    root up\n"
    "    up out\n"
    "  end\n";

const char* kAmc =
    ":FULLY-SPECIFIED\n"
    ":DEGREES\n"
    "1\n"
    "root 1 2 3 0 0 0\n"
    "up 0 0\n"
    "2\n"
    "root 1 2 3 0 90 0\n"
    "up 0 0\n"
    "3\n"
    "root 0 0 0 0 0 0\n"
    "up 0 90\n";

TEST(asf_amc, hand_made_forward_kinematics) {
  const auto m = read_asf_amc_text(kAsf, "t.asf", kAmc, "t.amc", 1.0, AsfAmcOptions{60.0, SkeletalAxes::as_stored});
  expect_clean(m);
  ASSERT_EQ(m.labels, (std::vector<std::string>{"root", "up", "out"}));
  EXPECT_EQ(m.rate_hz, 60.0);
  ASSERT_EQ(m.frame_count(), 3);
  EXPECT_TRUE(at(m, 0, "root").isApprox(Eigen::Vector3d(1, 2, 3)));
  EXPECT_LT((at(m, 0, "up") - Eigen::Vector3d(1, 4, 3)).norm(), 1e-12);
  EXPECT_LT((at(m, 0, "out") - Eigen::Vector3d(2, 4, 3)).norm(), 1e-12);
  // Root RY 90: +X -> -Z.
  EXPECT_LT((at(m, 1, "out") - Eigen::Vector3d(1, 4, 2)).norm(), 1e-12);
  // "up" rz 90 in its axis frame (rotated 90 deg about global Z): the local z is global Z, so
  // the bone turns from +Y to -X; "out" follows.
  EXPECT_LT((at(m, 2, "up") - Eigen::Vector3d(-2, 0, 0)).norm(), 1e-12);
  EXPECT_LT((at(m, 2, "out") - Eigen::Vector3d(-2, 1, 0)).norm(), 1e-12);
  // Default: Z up, unit factor applied.
  const auto z = read_asf_amc_text(kAsf, "t.asf", kAmc, "t.amc", 0.5);
  EXPECT_LT((at(z, 0, "out") - 0.5 * Eigen::Vector3d(3, 2, 4)).norm(), 1e-12);
  EXPECT_THROW((void)read_asf_amc_text(kAsf, "t.asf", kAmc, "t.amc", -1.0), mopred::Error);
}

TEST(asf_amc, radians_and_non_finite_values) {
  std::string amc = kAmc;
  amc.replace(amc.find(":DEGREES"), 8, ":RADIANS");
  amc.replace(amc.find("up 0 90"), 7, "up 0 1.5707963267948966");
  const auto m = read_asf_amc_text(kAsf, "t.asf", amc, "t.amc", 1.0, AsfAmcOptions{120.0, SkeletalAxes::as_stored});
  EXPECT_LT((at(m, 2, "up") - Eigen::Vector3d(-2, 0, 0)).norm(), 1e-12);
  std::string nan = kAmc;
  nan.replace(nan.find("up 0 0"), 6, "up nan 0");
  const auto n = read_asf_amc_text(kAsf, "t.asf", nan, "t.amc");
  expect_clean(n);
  EXPECT_FALSE(n.missing(0, 0));
  EXPECT_TRUE(n.missing(0, 1));
  EXPECT_TRUE(n.missing(0, 2));
  EXPECT_FALSE(n.missing(1, 1));
}

struct Bad {
  bool in_asf;
  std::string text;
  std::uint64_t line;
  std::string expected;
};

TEST(asf_amc, malformed_input_names_file_line_and_what_was_expected) {
  const auto rep = [](std::string t, const std::string& from, const std::string& to) {
    t.replace(t.find(from), from.size(), to);
    return t;
  };
  const std::string a = kAsf, m = kAmc;
  const std::vector<Bad> cases = {
      {true, "", 1, ":bonedata"},
      {true, "hello\n", 1, "section keyword"},
      {true, rep(a, ":units", ":unitz"), 4, "ASF section"},
      {true, rep(a, "angle deg", "angle grad"), 7, "deg or rad"},
      {true, rep(a, "direction 0 1 0", "direction 0 one 0"), 19, "finite number"},
      {true, rep(a, "axis 0 0 90 XYZ", "axis 0 0 90 XYY"), 21, "axis order"},
      {true, rep(a, "dof rx rz", "dof rx rw"), 22, "dof names"},
      {true, rep(a, "    length 2\n", ""), 24, "'length'"},
      {true, rep(a, "name out", "name up"), 26, "unique bone name"},
      {true, rep(a, "up out", "up ghost"), 36, "bone of :bonedata"},
      {true, rep(a, "    up out\n", ""), 26, "in the :hierarchy"},
      {true, rep(a, "    up out\n", "    out up\n    up out\n"), 36, "one parent"},
      {true, a.substr(0, a.find("  end\n  begin")), 25, "'end' of the bone"},
      {true, a.substr(0, a.rfind("  end")), 37, "'end' of the hierarchy"},
      {false, rep(m, "up 0 0", "up 0"), 5, "expected 2 values"},
      {false, rep(m, "up 0 0", "arm 0 0"), 5, "bone of the skeleton"},
      {false, rep(m, "up 0 0", "up 0 zero"), 5, "a number"},
      {false, rep(m, "up 0 0\n2", "up 0 0\nup 0 0\n2"), 6, "once per frame"},
      {false, rep(m, "up 0 0\n2", "2"), 5, "bone 'up' in frame 1"},
      {false, m.substr(0, m.rfind("up 0 90")), 11, "truncated"},
      {false, "root 1 2 3 0 0 0\n", 1, "frame number"},
  };
  for (const auto& c : cases) {
    try {
      (void)read_asf_amc_text(c.in_asf ? c.text : a, "bad.asf", c.in_asf ? m : c.text, "bad.amc");
      ADD_FAILURE() << "accepted: " << c.text;
    } catch (const ParseError& e) {
      EXPECT_EQ(e.file(), c.in_asf ? "bad.asf" : "bad.amc") << e.what();
      EXPECT_EQ(e.line(), std::optional<std::uint64_t>(c.line)) << e.what();
      EXPECT_NE(e.detail().find(c.expected), std::string::npos) << e.what() << " | wanted: " << c.expected;
    }
  }
  EXPECT_THROW((void)read_asf_amc("/nonexistent.asf", "/nonexistent.amc"), ParseError);
}

TEST(asf_amc, truncated_real_files_are_rejected_clearly) {
  REQUIRE_DATA();
  const std::string asf = file_text(kCmu02 / "02.asf");
  const std::string amc = file_text(kCmu02 / "02_06.amc");
  for (int i = 0; i < 40; ++i) {
    const auto la = static_cast<std::size_t>(static_cast<double>(asf.size()) * i / 40.0);
    try {
      (void)read_asf_amc_text(asf.substr(0, la), "cut.asf", amc.substr(0, 20000), "x.amc");
      ADD_FAILURE() << "a truncated ASF (" << la << " bytes) was accepted";
    } catch (const ParseError& e) {
      EXPECT_TRUE(e.line().has_value()) << e.what();
    }
    const auto lm = static_cast<std::size_t>(static_cast<double>(amc.size()) * std::pow(i / 40.0, 2.0));
    try {
      const auto r = read_asf_amc_text(asf, "02.asf", amc.substr(0, lm), "cut.amc");
      expect_clean(r);
    } catch (const ParseError& e) {
      EXPECT_EQ(e.file(), "cut.amc");
      EXPECT_TRUE(e.line().has_value()) << e.what();
    }
  }
}

// 02_06.amc (120 Hz) and 02_06.bvh (the cgspeed conversion, 30 fps) are the same take. Measured
// alignment: BVH frame 0 is a reference pose of the converter (the rotations zeroed), and BVH
// frame f >= 1 is AMC frame 4 f (1-based), i.e. index 4 f - 1. The cgspeed skeleton leaves out the
// ASF thorax and the wrists, so the joints up to the upper back agree exactly and the rest is
// compared after removing the thorax vector (see docs/skeletal-formats.md).
TEST(asf_amc, cmu_02_06_agrees_with_its_bvh_conversion) {
  REQUIRE_DATA();
  const auto u = mopred::io::kCmuUnitToM;
  const auto a = read_asf_amc((kCmu02 / "02.asf").string(), (kCmu02 / "02_06.amc").string(), u);
  const auto b = mopred::io::read_bvh((kCmu02 / "02_06.bvh").string(), u);
  expect_clean(a);
  ASSERT_EQ(a.frame_count(), 2235);
  ASSERT_EQ(b.frame_count(), 559);
  EXPECT_FALSE(a.missing.any());
  const std::vector<std::pair<std::string, std::string>> exact = {
      {"root", "Hips"},           {"lhipjoint", "LeftUpLeg"}, {"lfemur", "LeftLeg"},
      {"ltibia", "LeftFoot"},     {"lfoot", "LeftToeBase"},   {"ltoes", "LeftToeBase_End"},
      {"rhipjoint", "RightUpLeg"}, {"rfemur", "RightLeg"},     {"rtibia", "RightFoot"},
      {"rfoot", "RightToeBase"},  {"rtoes", "RightToeBase_End"}, {"lowerback", "Spine"},
      {"upperback", "Spine1"}};
  const std::vector<std::pair<std::string, std::string>> above_thorax = {
      {"lowerneck", "Neck1"}, {"upperneck", "Head"}, {"head", "Head_End"},
      {"lclavicle", "LeftArm"}, {"rclavicle", "RightArm"}};
  std::vector<double> all;
  for (const auto& [ja, jb] : exact) {
    std::vector<double> e;
    for (int f = 1; f < b.frame_count(); ++f) e.push_back((at(a, 4 * f - 1, ja) - at(b, f, jb)).norm());
    std::sort(e.begin(), e.end());
    std::printf("%-10s %-17s median %.5f m  max %.5f m\n", ja.c_str(), jb.c_str(), e[e.size() / 2], e.back());
    // The BVH stores 4-6 significant digits: the positions agree to well under 1 mm.
    EXPECT_LT(e.back(), 0.001) << ja;
    all.insert(all.end(), e.begin(), e.end());
  }
  std::sort(all.begin(), all.end());
  std::printf("up to the upper back: median %.6f m, max %.6f m over %zu samples\n", all[all.size() / 2], all.back(), all.size());
  for (const auto& [ja, jb] : above_thorax) {
    std::vector<double> e, shift;
    for (int f = 1; f < b.frame_count(); ++f) {
      const int g = 4 * f - 1;
      const Eigen::Vector3d thorax = at(a, g, "thorax") - at(a, g, "upperback");
      e.push_back((at(a, g, ja) - thorax - at(b, f, jb)).norm());
      shift.push_back((at(a, g, ja) - at(b, f, jb)).norm());
    }
    std::sort(e.begin(), e.end());
    std::sort(shift.begin(), shift.end());
    std::printf("%-10s %-17s raw median %.4f m; minus the thorax vector: median %.5f m max %.5f m\n", ja.c_str(),
                jb.c_str(), shift[shift.size() / 2], e[e.size() / 2], e.back());
    EXPECT_NEAR(shift[shift.size() / 2], 2.06807 * u, 0.002) << ja;  // the thorax length
    EXPECT_LT(e.back(), 0.001) << ja;
  }
}

TEST(asf_amc, cmu_02_stature) {
  REQUIRE_DATA();
  const auto a = read_asf_amc((kCmu02 / "02.asf").string(), (kCmu02 / "02_06.amc").string(), mopred::io::kCmuUnitToM);
  double best = 0;
  for (int f = 0; f < a.frame_count(); ++f) {
    double lo = 1e9;
    for (const char* n : {"lfoot", "rfoot", "ltibia", "rtibia"}) lo = std::min(lo, at(a, f, n).z());
    best = std::max(best, at(a, f, "head").z() - lo);
  }
  std::printf("CMU 02 (ASF/AMC): head end minus foot %.3f m\n", best);
  EXPECT_GT(best, 1.5);
  EXPECT_LT(best, 1.95);
}

}  // namespace
