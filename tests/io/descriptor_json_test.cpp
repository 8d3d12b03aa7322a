// Tests of include/mopred/io/descriptor_json.hpp: the descriptor document reads back bit for bit
// (for real descriptors and for awkward doubles), and every way a document can be wrong gives a
// JsonError naming the file and the member.
#include "mopred/io/descriptor_json.hpp"

#include <bit>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <rapidcheck/gtest.h>

#include "test_motions.hpp"

namespace mopred::io {
namespace {

using ::testing::HasSubstr;
using nlohmann::json;

bool same_bits(double a, double b) { return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b); }

void expect_identical(const Descriptor& a, const Descriptor& b) {
  EXPECT_EQ(a.linkage_id, b.linkage_id);
  EXPECT_EQ(a.linkage_version, b.linkage_version);
  ASSERT_EQ(a.coefficients.rows(), b.coefficients.rows());
  ASSERT_EQ(a.coefficients.cols(), b.coefficients.cols());
  for (Eigen::Index i = 0; i < a.coefficients.size(); ++i)
    EXPECT_TRUE(same_bits(a.coefficients.data()[i], b.coefficients.data()[i]))
        << i << ": " << a.coefficients.data()[i] << " vs " << b.coefficients.data()[i];
  ASSERT_EQ(a.link_lengths_m.size(), b.link_lengths_m.size());
  for (std::size_t k = 0; k < a.link_lengths_m.size(); ++k) EXPECT_TRUE(same_bits(a.link_lengths_m[k], b.link_lengths_m[k]));
  EXPECT_TRUE(same_bits(a.duration_s, b.duration_s));
  EXPECT_TRUE(same_bits(a.rate_hz, b.rate_hz));
  EXPECT_EQ(a.frame_count, b.frame_count);
  ASSERT_EQ(a.anchors.size(), b.anchors.size());
  for (int c = 0; c < 3; ++c) {
    EXPECT_TRUE(same_bits(a.start[c], b.start[c]));
    EXPECT_TRUE(same_bits(a.target[c], b.target[c]));
    for (std::size_t i = 0; i < a.anchors.size(); ++i) EXPECT_TRUE(same_bits(a.anchors[i][c], b.anchors[i][c]));
  }
}

const DescriptorPlan& humosim_plan() {
  static const DescriptorPlan plan(testing::humosim23_file().linkage, 8);
  return plan;
}

const DescriptorPlan& arm_plan() {
  static const DescriptorPlan plan(testing::arm3_file().linkage, 8);
  return plan;
}

const Descriptor& arm_descriptor() {
  static const Descriptor d = encode_descriptor(arm_plan(), testing::make_test_motion(testing::arm3_file()));
  return d;
}

std::string arm_text() { return descriptor_to_json(arm_plan(), arm_descriptor()); }

TEST(DescriptorJson, RealDescriptorsReadBackBitIdentical) {
  for (const DescriptorPlan* plan : {&humosim_plan(), &arm_plan()}) {
    const io::LinkageFile& file = plan == &arm_plan() ? testing::arm3_file() : testing::humosim23_file();
    const Descriptor d = encode_descriptor(*plan, testing::make_test_motion(file));
    const std::string text = descriptor_to_json(*plan, d);
    const DescriptorDocument back = parse_descriptor(text, "d.json", *plan);
    expect_identical(d, back.descriptor);
    EXPECT_TRUE(back.source.empty());
    EXPECT_EQ(descriptor_to_json(*plan, back.descriptor), text);  // and writes the same text again
  }
}

TEST(DescriptorJson, AwkwardDoublesReadBackBitIdentical) {
  Descriptor d = arm_descriptor();
  const double awkward[] = {-0.0, 0.1, 1.0 / 3.0, std::numeric_limits<double>::denorm_min(),
                            -std::numeric_limits<double>::min(), std::numeric_limits<double>::max(),
                            -std::numeric_limits<double>::max(), std::nextafter(1.0, 2.0), 1e-300, 123456789.123456789};
  for (std::size_t i = 0; i < std::size(awkward); ++i) d.coefficients(static_cast<Eigen::Index>(i % 8), static_cast<Eigen::Index>(i / 8)) = awkward[i];
  d.start.x() = -0.0;
  d.link_lengths_m[0] = std::numeric_limits<double>::denorm_min();
  d.duration_s = std::nextafter(2.0, 0.0);
  expect_identical(d, parse_descriptor(descriptor_to_json(arm_plan(), d), "d.json", arm_plan()).descriptor);
}

RC_GTEST_PROP(DescriptorJson, AnyFiniteCoefficientsReadBackBitIdentical, ()) {
  Descriptor d = arm_descriptor();
  for (Eigen::Index i = 0; i < d.coefficients.size(); ++i) {
    double v = std::numeric_limits<double>::quiet_NaN();
    while (!std::isfinite(v)) v = std::bit_cast<double>(*rc::gen::arbitrary<std::uint64_t>());
    d.coefficients.data()[i] = v;
  }
  const Descriptor back = parse_descriptor(descriptor_to_json(arm_plan(), d), "d.json", arm_plan()).descriptor;
  for (Eigen::Index i = 0; i < d.coefficients.size(); ++i)
    RC_ASSERT(same_bits(d.coefficients.data()[i], back.coefficients.data()[i]));
}

TEST(DescriptorJson, AnotherCodingReadsBackWithItsPlanAndIsRefusedByNameByTheDefault) {
  DescriptorOptions o;
  parse_coding("polar+transport", o);  // the same curve count as the default: only the names differ
  const DescriptorPlan plan(testing::arm3_file().linkage, 8, o);
  const Descriptor d = encode_descriptor(plan, testing::make_test_motion(testing::arm3_file()));
  const std::string text = descriptor_to_json(plan, d);
  const Descriptor back = parse_descriptor(text, "t.json", plan).descriptor;
  expect_identical(d, back);
  EXPECT_EQ(back.normals, NormalFrame::Transport);
  check_descriptor(plan, back);
  try {
    (void)parse_descriptor(text, "t.json", arm_plan());
    FAIL();
  } catch (const Error& e) {
    EXPECT_THAT(std::string(e.what()), HasSubstr("expected \"main/RELBOW.nx\"")) << e.what();
  }
}

TEST(DescriptorJson, SourceReadsBack) {
  DescriptorSource s;
  s.file = "S01/S01_rep01_task1_m1.trc";
  s.sha256 = std::string(64, 'a');
  s.map = "hugmp-reach";
  s.trial_id = 9007199254740993;  // 2^53 + 1: not representable as a double
  s.subject = "S01";
  s.stature_m = 1.75;
  const DescriptorDocument back = parse_descriptor(descriptor_to_json(arm_plan(), arm_descriptor(), s), "d.json", arm_plan());
  EXPECT_EQ(back.source.file, s.file);
  EXPECT_EQ(back.source.sha256, s.sha256);
  EXPECT_EQ(back.source.map, s.map);
  EXPECT_EQ(back.source.trial_id, s.trial_id);
  EXPECT_EQ(back.source.subject, s.subject);
  EXPECT_EQ(back.source.stature_m, s.stature_m);
}

TEST(DescriptorJson, HeaderNamesThePlanNeeded) {
  const DescriptorHeader h = parse_descriptor_header(arm_text(), "d.json");
  EXPECT_EQ(h.linkage_id, "arm3");
  EXPECT_EQ(h.linkage_version, 1);
  EXPECT_EQ(h.m, 8);
}

TEST(DescriptorJson, TheLinksAreALengthsDocument) {
  const json doc = json::parse(arm_text());
  const Linkage& lk = arm_plan().linkage();
  for (int l = 0; l < lk.link_count(); ++l)
    EXPECT_EQ(doc.at("links").at(lk.link_name(l)).get<double>(), arm_descriptor().link_lengths_m[l]);
}

TEST(DescriptorJson, WritingRefusesADescriptorOfAnotherPlan) {
  EXPECT_THROW((void)descriptor_to_json(humosim_plan(), arm_descriptor()), ParameterError);
  DescriptorSource s;
  s.stature_m = -1.0;
  EXPECT_THROW((void)descriptor_to_json(arm_plan(), arm_descriptor(), s), ParameterError);
}

struct BadCase {
  const char* name;
  std::function<void(json&)> change;
  const char* message;  ///< expected after "bad.json: "
};

class DescriptorJsonBad : public ::testing::TestWithParam<BadCase> {};

TEST_P(DescriptorJsonBad, NamesTheMember) {
  json doc = json::parse(arm_text());
  GetParam().change(doc);
  try {
    (void)parse_descriptor(doc.dump(), "bad.json", arm_plan());
    FAIL() << "no error";
  } catch (const JsonError& e) {
    EXPECT_THAT(e.what(), HasSubstr(std::string("bad.json: ") + GetParam().message));
    EXPECT_EQ(e.file(), "bad.json");
  }
}

INSTANTIATE_TEST_SUITE_P(
    Cases, DescriptorJsonBad,
    ::testing::Values(
        BadCase{"WrongFormat", [](json& d) { d["format"] = "mopred-chain-params"; },
                "/format: expected \"mopred-descriptor\", got \"mopred-chain-params\""},
        BadCase{"FormatVersion2", [](json& d) { d["format_version"] = 2; }, "/format_version: this build reads format_version 1, got 2"},
        BadCase{"OtherLinkage", [](json& d) { d["linkage"] = "humosim23"; },
                "/linkage: the descriptor is of linkage 'humosim23', expected 'arm3'"},
        BadCase{"OtherVersion", [](json& d) { d["linkage_version"] = 3; },
                "/linkage_version: the descriptor is of version 3 of linkage 'arm3', this is version 1"},
        BadCase{"OtherM", [](json& d) { d["m"] = 12; }, "/m: the descriptor has m = 12 coefficients per curve, expected 8"},
        BadCase{"MTooSmall", [](json& d) { d["m"] = 3; }, "/m: expected at least 4 coefficients per curve, got 3"},
        BadCase{"MissingDuration", [](json& d) { d.erase("duration_s"); }, "/duration_s: missing field"},
        BadCase{"ZeroDuration", [](json& d) { d["duration_s"] = 0.0; }, "/duration_s: expected a duration > 0, got 0.0"},
        BadCase{"RateString", [](json& d) { d["rate_hz"] = "100"; }, "/rate_hz: expected a number, got string"},
        BadCase{"FrameCountFloat", [](json& d) { d["frame_count"] = 1.5; }, "/frame_count: expected an integer, got number"},
        BadCase{"StartTwoNumbers", [](json& d) { d["start"] = json::array({0.0, 1.0}); }, "/start: expected [x, y, z], got 2 numbers"},
        BadCase{"MissingLink", [](json& d) { d["links"].erase("RSHOULDER-RELBOW"); }, "/links/RSHOULDER-RELBOW: missing field"},
        BadCase{"UnknownLink", [](json& d) { d["links"]["RSHOULDER-RWRIST"] = 0.5; },
                "/links/RSHOULDER-RWRIST: not a link of linkage 'arm3'"},
        BadCase{"ZeroLength", [](json& d) { d["links"]["RELBOW-RWRIST"] = 0; },
                "/links/RELBOW-RWRIST: expected a length (metres) > 0, got 0.0"},
        BadCase{"MissingAnchor", [](json& d) { d["anchors"].erase("RSHOULDER"); }, "/anchors/RSHOULDER: missing field"},
        BadCase{"UnknownAnchor", [](json& d) { d["anchors"]["RELBOW"] = json::array({0, 0, 0}); },
                "/anchors/RELBOW: not an input marker of linkage 'arm3'"},
        BadCase{"TooFewCurves", [](json& d) { d["curves"].erase(d["curves"].size() - 1); },
                "/curves: expected 10 curves (linkage arm3 v1), got 9"},
        BadCase{"CurveRenamed", [](json& d) { d["curves"][3]["name"] = "RWRIST.phi"; },
                "/curves/3/name: expected \"RWRIST.sin_phi\" (curve 3 of arm3 v1), got \"RWRIST.phi\""},
        BadCase{"CoefficientsOfAnotherM",
                [](json& d) { d["curves"][0]["coefficients"].push_back(0.5); },
                "/curves/0/coefficients: expected m = 8 coefficients, got 9"},
        BadCase{"CoefficientNull", [](json& d) { d["curves"][5]["coefficients"][2] = nullptr; },
                "/curves/5/coefficients/2: expected a number, got null"},
        BadCase{"CurveExtraMember", [](json& d) { d["curves"][1]["kind"] = "radial"; },
                "/curves/1/kind: not a member of a curve (name, coefficients)"},
        BadCase{"UnknownMember", [](json& d) { d["lengths"] = json::object(); },
                "/lengths: not a member of a descriptor document"},
        BadCase{"SourceStatureNegative", [](json& d) { d["source"] = {{"stature_m", -1.7}}; },
                "/source/stature_m: expected a stature (metres) > 0, got -1.7"},
        BadCase{"SourceTrialIdFloat", [](json& d) { d["source"] = {{"trial_id", 1.5}}; },
                "/source/trial_id: expected a 64-bit integer trial id, got 1.5"},
        BadCase{"SourceUnknownMember", [](json& d) { d["source"] = {{"subjects", "S01"}}; },
                "/source/subjects: not a member of source"}),
    [](const ::testing::TestParamInfo<BadCase>& p) { return std::string(p.param.name); });

TEST(DescriptorJson, SyntaxErrorsNameTheByte) {
  std::string text = arm_text();
  const auto at = text.find("\"duration_s\": ") + 14;
  const std::string nan_text = text.substr(0, at) + "NaN" + text.substr(text.find(',', at));
  try {
    (void)parse_descriptor(nan_text, "nan.json", arm_plan());
    FAIL();
  } catch (const JsonError& e) {
    EXPECT_EQ(e.field(), "byte " + std::to_string(at + 1));
    EXPECT_THAT(e.what(), HasSubstr("malformed JSON"));
  }
  const std::string overflow = text.substr(0, at) + "1e999" + text.substr(text.find(',', at));
  EXPECT_THROW((void)parse_descriptor(overflow, "big.json", arm_plan()), JsonError);
  EXPECT_THROW((void)parse_descriptor_header("", "empty.json"), JsonError);
  EXPECT_THROW((void)parse_descriptor_header("[]", "array.json"), JsonError);
}

TEST(DescriptorJson, ADescriptorForAnotherLinkageIsRefused) {
  const std::string text = descriptor_to_json(humosim_plan(),
                                              encode_descriptor(humosim_plan(), testing::make_test_motion(testing::humosim23_file())));
  EXPECT_THROW((void)parse_descriptor(text, "h.json", arm_plan()), JsonError);
}

}  // namespace
}  // namespace mopred::io
