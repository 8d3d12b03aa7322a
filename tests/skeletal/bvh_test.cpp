// Tests of the BVH reader (include/mopred/io/bvh.hpp): forward kinematics on hand-made files,
// malformed and truncated input, and the real CMU (cgspeed) and Bandai Namco clips in
// ${MOPRED_SHARED_DATA}.
#include "shared_data.hpp"
#include "mopred/io/bvh.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using mopred::testing::file_text;
using mopred::ParseError;
using mopred::RawMotion;
using mopred::io::BvhOptions;
using mopred::io::read_bvh;
using mopred::io::read_bvh_text;
using mopred::io::SkeletalAxes;

namespace {

const fs::path kData = fs::path(MOPRED_SHARED_DATA);

#define REQUIRE_DIR(dir) MOPRED_REQUIRE_DIR(dir)

int index_of(const RawMotion& m, const std::string& label) {
  const auto it = std::find(m.labels.begin(), m.labels.end(), label);
  return it == m.labels.end() ? -1 : static_cast<int>(it - m.labels.begin());
}

Eigen::Vector3d at(const RawMotion& m, int f, const std::string& label) {
  const int k = index_of(m, label);
  EXPECT_GE(k, 0) << label;
  return m.xyz.block(f, 3 * std::max(k, 0), 1, 3).transpose();
}

void expect_clean(const RawMotion& m) {
  mopred::testing::expect_clean_raw(m);
}

// A root with 6 channels (rotations Y then X), a joint with 3 (Z X Y) and an End Site.
const char* kSmall =
    "HIERARCHY\n"
    "ROOT Pelvis\n"
    "{\n"
    "  OFFSET 0 0 0\n"
    "  CHANNELS 6 Xposition Yposition Zposition Yrotation Xrotation Zrotation\n"
    "  JOINT Knee\n"
    "  {\n"
    "    OFFSET 1 0 0\n"
    "    CHANNELS 3 Zrotation Xrotation Yrotation\n"
    "    End Site\n"
    "    {\n"
    "      OFFSET 0 2 0\n"
    "    }\n"
    "  }\n"
    "}\n"
    "MOTION\n"
    "Frames: 3\n"
    "Frame Time: 0.04\n"
    "1 2 3 0 0 0 0 0 0\n"
    "1 2 3 90 0 0 0 0 0\n"
    "1 2 3 90 90 0 0 0 0\n";

TEST(bvh, hand_made_forward_kinematics) {
  const auto m = read_bvh_text(kSmall, "small.bvh", 1.0, BvhOptions{SkeletalAxes::as_stored});
  expect_clean(m);
  ASSERT_EQ(m.labels, (std::vector<std::string>{"Pelvis", "Knee", "Knee_End"}));
  EXPECT_DOUBLE_EQ(m.rate_hz, 25.0);
  ASSERT_EQ(m.frame_count(), 3);
  EXPECT_TRUE(m.time_s.empty());
  // Rest: Knee = (1,2,3) + (1,0,0); end = knee + (0,2,0).
  EXPECT_TRUE(at(m, 0, "Knee").isApprox(Eigen::Vector3d(2, 2, 3)));
  EXPECT_TRUE(at(m, 0, "Knee_End").isApprox(Eigen::Vector3d(2, 4, 3)));
  // Yrotation 90: x -> -z.
  EXPECT_LT((at(m, 1, "Knee") - Eigen::Vector3d(1, 2, 2)).norm(), 1e-12);
  EXPECT_LT((at(m, 1, "Knee_End") - Eigen::Vector3d(1, 4, 2)).norm(), 1e-12);
  // R = Ry(90) * Rx(90) (intrinsic, in the listed order): (1,0,0) -> (0,0,-1), (0,2,0) -> (0,0,2)->Ry->(2,0,0).
  EXPECT_LT((at(m, 2, "Knee") - Eigen::Vector3d(1, 2, 2)).norm(), 1e-12);
  EXPECT_LT((at(m, 2, "Knee_End") - Eigen::Vector3d(3, 2, 2)).norm(), 1e-12);
}

TEST(bvh, unit_factor_and_z_up_axes) {
  const auto s = read_bvh_text(kSmall, "small.bvh", 1.0, BvhOptions{SkeletalAxes::as_stored});
  const auto z = read_bvh_text(kSmall, "small.bvh", 0.01);  // default: Z up
  for (int f = 0; f < 3; ++f) {
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d a = s.xyz.block(f, 3 * k, 1, 3).transpose();
      const Eigen::Vector3d b = z.xyz.block(f, 3 * k, 1, 3).transpose();
      EXPECT_LT((b - 0.01 * Eigen::Vector3d(a.z(), a.x(), a.y())).norm(), 1e-14);
    }
  }
  EXPECT_THROW((void)read_bvh_text(kSmall, "small.bvh", 0.0), mopred::Error);
  EXPECT_THROW((void)read_bvh_text(kSmall, "small.bvh", std::nan("")), mopred::Error);
}

TEST(bvh, position_channels_replace_or_add_to_the_offset) {
  const std::string text =
      "HIERARCHY\nROOT A\n{\nOFFSET 0 0 0\nCHANNELS 3 Zrotation Xrotation Yrotation\n"
      "JOINT B\n{\nOFFSET 5 0 0\nCHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n"
      "End Site\n{\nOFFSET 0 0 0\n}\n}\n}\nMOTION\nFrames: 1\nFrame Time: 0.5\n0 0 0 5 0 1 0 0 0\n";
  const auto r = read_bvh_text(text, "p.bvh", 1.0, BvhOptions{SkeletalAxes::as_stored});
  EXPECT_TRUE(at(r, 0, "B").isApprox(Eigen::Vector3d(5, 0, 1)));
  const auto a = read_bvh_text(text, "p.bvh", 1.0,
                               BvhOptions{SkeletalAxes::as_stored, mopred::io::BvhPositionChannels::add_to_offset});
  EXPECT_TRUE(at(a, 0, "B").isApprox(Eigen::Vector3d(10, 0, 1)));
}

TEST(bvh, non_finite_values_become_missing_for_the_joint_and_below) {
  std::string text = kSmall;
  text.replace(text.find("1 2 3 90 0 0 0 0 0"), 18, "1 2 3 90 0 0 nan 0 0");
  const auto m = read_bvh_text(text, "nan.bvh");
  expect_clean(m);
  EXPECT_FALSE(m.missing(1, 0));
  EXPECT_TRUE(m.missing(1, 1));
  EXPECT_TRUE(m.missing(1, 2));
  EXPECT_FALSE(m.missing(2, 1));
  text.replace(text.find("1 2 3 0 0 0"), 11, "inf 2 3 0 0 0");
  const auto m2 = read_bvh_text(text, "inf.bvh");
  expect_clean(m2);
  EXPECT_TRUE(m2.missing.row(0).all());
}

struct Bad {
  std::string text;
  std::uint64_t line;
  std::string expected;  // a piece of the message
};

TEST(bvh, malformed_input_names_file_line_and_what_was_expected) {
  const std::string s = kSmall;
  const auto replace = [&](const std::string& from, const std::string& to) {
    std::string t = s;
    t.replace(t.find(from), from.size(), to);
    return t;
  };
  const std::vector<Bad> cases = {
      {"", 1, "'HIERARCHY'"},
      {"HIERARCHY\n", 2, "'ROOT'"},
      {replace("ROOT Pelvis", "ROOT"), 2, "joint name"},
      {replace("CHANNELS 3 Zrotation", "CHANNELS 3 Wrotation"), 9, "channel name"},
      {replace("CHANNELS 3 Zrotation Xrotation Yrotation", "CHANNELS 3 Zrotation Zrotation Yrotation"), 9, "at most once"},
      {replace("CHANNELS 3", "CHANNELS 7"), 9, "channel count"},
      {replace("OFFSET 1 0 0", "OFFSET 1 x 0"), 8, "finite number"},
      {replace("JOINT Knee", "JOINT Pelvis"), 6, "unique joint name"},
      {replace("Frames: 3", "Frames: -1"), 17, "frame count"},
      {replace("Frame Time: 0.04", "Frame Time: 0"), 18, "positive Frame Time"},
      {replace("Frames: 3", "Frames: 4"), 22, "expected 4 frame lines"},
      {replace("1 2 3 90 0 0 0 0 0", "1 2 3 90 0 0 0 0"), 20, "9 channel values"},
      {replace("1 2 3 90 0 0 0 0 0", "1 2 3 90 0 0 0 0 0 0"), 20, "found more"},
      {replace("1 2 3 90 0 0 0 0 0", "1 2 3 9x 0 0 0 0 0"), 20, "a number for channel 4"},
      {replace("MOTION", "MOTIONS"), 16, "'ROOT' or 'MOTION'"},
      {replace("  }\n}\n", "  }\n"), 15, "'JOINT', 'End Site'"},
      {replace("      OFFSET 0 2 0\n", "      CHANNELS 1 Xrotation\n"), 12, "inside an End Site"},
  };
  for (const auto& c : cases) {
    try {
      (void)read_bvh_text(c.text, "bad.bvh");
      ADD_FAILURE() << "accepted: " << c.text;
    } catch (const ParseError& e) {
      EXPECT_EQ(e.file(), "bad.bvh");
      EXPECT_EQ(e.line(), std::optional<std::uint64_t>(c.line)) << e.what();
      EXPECT_NE(e.detail().find(c.expected), std::string::npos) << e.what() << " | wanted: " << c.expected;
    }
  }
  EXPECT_THROW((void)read_bvh("/nonexistent/file.bvh"), ParseError);
}

TEST(bvh, deep_nesting_does_not_overflow_the_stack) {
  std::string t = "HIERARCHY\nROOT J0\n{\nOFFSET 0 0 0\nCHANNELS 1 Xrotation\n";
  const int depth = 20000;
  for (int i = 1; i < depth; ++i) t += "JOINT J" + std::to_string(i) + "\n{\nOFFSET 0 1 0\n";
  for (int i = 0; i < depth; ++i) t += "}\n";
  t += "MOTION\nFrames: 1\nFrame Time: 0.01\n0\n";
  const auto m = read_bvh_text(t, "deep.bvh", 1.0, BvhOptions{SkeletalAxes::as_stored});
  EXPECT_EQ(m.marker_count(), depth);
  EXPECT_DOUBLE_EQ(at(m, 0, "J" + std::to_string(depth - 1)).y(), depth - 1);
}

// Every truncation of a real file either reads (when it still holds all frames) or throws
// ParseError naming the file; never a crash or NaN.
TEST(bvh, truncated_real_files_are_rejected_clearly) {
  const auto dir = kData / "cmu" / "02";
  REQUIRE_DIR(dir);
  const std::string full = file_text(dir / "02_06.bvh");
  for (int i = 0; i <= 60; ++i) {
    const auto len = static_cast<std::size_t>(static_cast<double>(full.size()) * std::pow(i / 60.0, 2.0));
    const std::string cut = full.substr(0, std::min(len, full.size() - 1));
    try {
      const auto m = read_bvh_text(cut, "cut.bvh", mopred::io::kCmuUnitToM);
      expect_clean(m);
    } catch (const ParseError& e) {
      EXPECT_EQ(e.file(), "cut.bvh");
      EXPECT_TRUE(e.line().has_value()) << e.what();
    }
  }
}

// Foot joints and the estimate of stature of one clip (see docs/skeletal-formats.md).
struct Stature {
  double head_minus_foot = 0;  // max over frames of (head end height - lowest foot joint height)
  double hip_height = 0;       // hip joints' mean height above the lowest foot joint, same frame
  int frame = 0;               // the frame (the most upright one)
};

Stature stature(const RawMotion& m, const std::string& head, const std::vector<std::string>& feet,
                const std::vector<std::string>& hips) {
  Stature best;
  for (int f = 0; f < m.frame_count(); ++f) {
    double lo = 1e9, hip = 0;
    for (const auto& n : feet) lo = std::min(lo, at(m, f, n).z());
    for (const auto& n : hips) hip += at(m, f, n).z() / static_cast<double>(hips.size());
    if (at(m, f, head).z() - lo > best.head_minus_foot) best = {at(m, f, head).z() - lo, hip - lo, f};
  }
  return best;
}

// ANSUR II: trochanterion height / stature is 0.513 (men) and 0.519 (women); 0.516 is used.
constexpr double kHipToStature = 1.0 / 0.516;

TEST(bvh, cmu_clips_stand_upright_face_x_and_have_plausible_statures) {
  const auto dir = kData / "cmu";
  REQUIRE_DIR(dir);
  const std::vector<std::string> feet = {"LeftToeBase", "RightToeBase", "LeftFoot", "RightFoot"};
  std::printf("%-14s %6s %9s %9s %9s %9s\n", "clip", "frames", "head-foot", "hip", "stature~", "foot z");
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    if (e.path().extension() != ".bvh") continue;
    const auto m = read_bvh(e.path().string(), mopred::io::kCmuUnitToM);
    expect_clean(m);
    ASSERT_EQ(m.marker_count(), 38) << e.path();  // 31 joints + 7 End Sites
    EXPECT_FALSE(m.missing.any());
    const auto s = stature(m, "Head_End", feet, {"LeftUpLeg", "RightUpLeg"});
    // Upright (Z up) in the most upright frame: head above hips above feet, feet near z = 0.
    const int f = s.frame;
    EXPECT_GT(at(m, f, "Head_End").z(), at(m, f, "Hips").z() + 0.3) << e.path();
    EXPECT_GT(at(m, f, "Hips").z(), at(m, f, "LeftFoot").z() + 0.5) << e.path();
    // Feet near z = 0, except subject 74, whose floor lies lower (its clips start crouched).
    const double foot = std::min(at(m, f, "LeftToeBase").z(), at(m, f, "RightToeBase").z());
    if (e.path().parent_path().filename() != "74") {
      EXPECT_LT(std::abs(foot), 0.08) << e.path();
    }
    std::printf("%-14s %6d %9.3f %9.3f %9.3f %9.3f\n", e.path().filename().string().c_str(), m.frame_count(),
                s.head_minus_foot, s.hip_height, s.hip_height * kHipToStature, foot);
    EXPECT_GT(s.hip_height * kHipToStature, 1.5) << e.path();
    EXPECT_LT(s.hip_height * kHipToStature, 1.95) << e.path();
    // The cgspeed skeleton lacks the ASF thorax (about 0.12 m) and its head end lies below the
    // vertex, so head end minus foot comes out short of the stature (documented).
    EXPECT_GT(s.head_minus_foot, 1.3) << e.path();
    EXPECT_LT(s.head_minus_foot, 1.7) << e.path();
  }
}

TEST(bvh, cmu_frame0_faces_x_with_left_towards_y) {
  const auto dir = kData / "cmu" / "02";
  REQUIRE_DIR(dir);
  const auto m = read_bvh((dir / "02_06.bvh").string(), mopred::io::kCmuUnitToM);
  // Standing at the start: toes ahead (+X) of the ankles, left leg on +Y, feet near z = 0.
  for (int f = 0; f < 20; ++f) {
    EXPECT_GT(at(m, f, "LeftToeBase_End").x() - at(m, f, "LeftFoot").x(), 0.1);
    EXPECT_GT(at(m, f, "RightToeBase_End").x() - at(m, f, "RightFoot").x(), 0.1);
    EXPECT_GT(at(m, f, "LeftUpLeg").y() - at(m, f, "RightUpLeg").y(), 0.1);
    EXPECT_LT(std::abs(at(m, f, "LeftToeBase").z()), 0.06);
  }
}

TEST(bvh, bandai_namco_clips_read_with_constant_bone_lengths) {
  const auto dir = kData / "bandai-namco" / "data";
  REQUIRE_DIR(dir);
  int clips = 0;
  double lo = 1e9, hi = 0;
  for (const auto& e : fs::directory_iterator(dir)) {
    if (e.path().extension() != ".bvh") continue;
    ++clips;
    const auto m = read_bvh(e.path().string(), mopred::io::kBandaiNamcoUnitToM);
    expect_clean(m);
    EXPECT_NEAR(m.rate_hz, 30.0, 0.01);
    // Position channels replace the offsets: the bones keep their length in every frame.
    for (const auto& [a, b] : std::vector<std::pair<std::string, std::string>>{
             {"UpperLeg_L", "LowerLeg_L"}, {"LowerLeg_L", "Foot_L"}, {"UpperArm_R", "LowerArm_R"}}) {
      const double l0 = (at(m, 0, a) - at(m, 0, b)).norm();
      for (int f = 0; f < m.frame_count(); f += 7) EXPECT_NEAR((at(m, f, a) - at(m, f, b)).norm(), l0, 1e-4);
    }
    const int f = 0;
    EXPECT_GT(at(m, f, "Head").z(), at(m, f, "Hips").z() + 0.3);
    EXPECT_GT(at(m, f, "Toes_L").x(), at(m, f, "Foot_L").x());       // faces +X
    EXPECT_GT(at(m, f, "UpperLeg_L").y(), at(m, f, "UpperLeg_R").y());  // left on +Y
    const auto s = stature(m, "Head", {"Toes_L", "Toes_R", "Foot_L", "Foot_R"}, {"UpperLeg_L", "UpperLeg_R"});
    const double est = s.hip_height * kHipToStature;
    lo = std::min(lo, est);
    hi = std::max(hi, est);
    EXPECT_GT(est, 1.5) << e.path();
    EXPECT_LT(est, 1.95) << e.path();
  }
  EXPECT_EQ(clips, 30);
  std::printf("Bandai Namco: stature from hip height %.3f .. %.3f m\n", lo, hi);
}

TEST(bvh, a_few_thousand_frames_read_well_under_a_second) {
  const auto dir = kData / "cmu" / "02";
  REQUIRE_DIR(dir);
  std::string text = file_text(dir / "02_06.bvh");
  const auto motion = text.find("Frame Time:");
  const auto data = text.find('\n', motion) + 1;
  const std::string frames = text.substr(data);
  std::string big = text.substr(0, data);
  for (int i = 0; i < 6; ++i) big += frames;  // 6 x 559 frames
  const auto p = big.find("Frames: 559");
  ASSERT_NE(p, std::string::npos);
  big.replace(p, 11, "Frames: 3354");
  const auto t0 = std::chrono::steady_clock::now();
  const auto m = read_bvh_text(big, "big.bvh", mopred::io::kCmuUnitToM);
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_EQ(m.frame_count(), 3354);
  std::printf("3354 frames x 96 channels read in %.3f s\n", s);
  EXPECT_LT(s, 0.5);
}

}  // namespace
