// Tests of include/mopred/io/chain_json.hpp: the posture, lengths and parameter documents of
// `mopred chain encode/decode` on the shipped humosim23 main chain (fixtures in tests/data/chain/,
// shared with the CLI tests): round trips, and every malformed document named by its field.
#include "mopred/io/chain_json.hpp"

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include "mopred/chain/chain_plan.hpp"
#include "mopred/io/linkage_json.hpp"

namespace mopred::io {
namespace {

using ::testing::HasSubstr;
using ::testing::StartsWith;

std::string fixture(const std::string& name) { return MOPRED_SOURCE_DIR "/tests/data/chain/" + name; }

const LinkageFile& humosim() {
  static const LinkageFile f = load_linkage(MOPRED_SOURCE_DIR "/linkages/humosim23.json");
  return f;
}
const Linkage& lk() { return humosim().linkage; }
const Chain& main_chain() { return lk().chain("main"); }
const ChainPlan& main_plan() {
  static const ChainPlan plan(main_chain().link_count(), main_chain().pivots, main_chain().markers);
  return plan;
}

/// Expects `f` to throw a JsonError whose message is exactly "<file>: <field>: <message>".
template <typename F>
void expect_json_error(F&& f, const std::string& file, const std::string& field,
                       const std::string& message) {
  try {
    f();
    ADD_FAILURE() << "no JsonError; expected " << file << ": " << field << ": " << message;
  } catch (const JsonError& e) {
    EXPECT_EQ(e.file(), file);
    EXPECT_EQ(e.field(), field);
    EXPECT_EQ(std::string(e.what()), file + ": " + field + ": " + message);
  } catch (const std::exception& e) {
    ADD_FAILURE() << "expected a JsonError (" << field << ": " << message << "), got: " << e.what();
  }
}

Positions parse_posture_file(const std::string& name, std::span<const int> required) {
  return parse_posture(read_text_file(fixture(name)), fixture(name), lk(), required);
}

ChainParamsDoc parse_params_file(const std::string& name) {
  return parse_chain_params(read_text_file(fixture(name)), fixture(name), lk(), main_chain(),
                            main_plan());
}

// ---- posture documents --------------------------------------------------------------------------

TEST(PostureJson, FixtureOfTheMainChainIsTheReferencePosture) {
  const Positions x = parse_posture_file("posture_main.json", main_chain().markers);
  const Positions& ref = *humosim().reference_posture;
  for (int m = 0; m < lk().marker_count(); ++m) {
    const bool in_chain = std::find(main_chain().markers.begin(), main_chain().markers.end(), m) !=
                          main_chain().markers.end();
    if (in_chain)
      EXPECT_EQ(x.col(m), ref.col(m)) << lk().marker_name(m);
    else
      EXPECT_TRUE(x.col(m).array().isNaN().all()) << lk().marker_name(m) << " should be NaN";
  }
}

TEST(PostureJson, MarkersOutsideTheRequiredSetAreOptionalButRead) {
  const std::vector<int> none;
  const Positions x =
      parse_posture(R"({"positions": {"RHIP": [1, 2, 3]}})", "p.json", lk(), none);
  EXPECT_EQ(x.col(lk().marker_index("RHIP")), Vec3(1, 2, 3));
  EXPECT_TRUE(x.col(lk().marker_index("LBOF")).array().isNaN().all());
}

TEST(PostureJson, MissingMarkerIsNamed) {
  expect_json_error([] { (void)parse_posture_file("posture_missing_marker.json", main_chain().markers); },
                    fixture("posture_missing_marker.json"), "/positions/RWRIST", "missing field");
}

TEST(PostureJson, UnknownMarkerIsNamed) {
  expect_json_error([] { (void)parse_posture_file("posture_unknown_marker.json", main_chain().markers); },
                    fixture("posture_unknown_marker.json"), "/positions/RTOE",
                    "not a marker of linkage 'humosim23'");
}

TEST(PostureJson, TwoElementPositionIsNamed) {
  expect_json_error([] { (void)parse_posture_file("posture_two_numbers.json", main_chain().markers); },
                    fixture("posture_two_numbers.json"), "/positions/RELBOW",
                    "expected [x, y, z], got 2 numbers");
}

TEST(PostureJson, WrongShapesAreNamed) {
  const std::vector<int> none;
  const std::vector<int> lbof{lk().marker_index("LBOF")};
  expect_json_error([&] { (void)parse_posture("{}", "p.json", lk(), none); }, "p.json", "/positions",
                    "missing field");
  expect_json_error([&] { (void)parse_posture(R"({"positions": [1, 2]})", "p.json", lk(), none); },
                    "p.json", "/positions", "expected an object of marker positions");
  expect_json_error([&] { (void)parse_posture(R"({"positions": {"LBOF": [0, "1", 0]}})", "p.json", lk(), lbof); },
                    "p.json", "/positions/LBOF/1", "expected a number, got string");
  expect_json_error([&] { (void)parse_posture(R"({"positions": {"LBOF": 0}})", "p.json", lk(), lbof); },
                    "p.json", "/positions/LBOF", "expected an array, got number");
  try {
    (void)parse_posture(R"({"positions": {"LBOF": [0, 0, 0],}})", "p.json", lk(), lbof);
    ADD_FAILURE() << "trailing comma accepted";
  } catch (const JsonError& e) {
    EXPECT_EQ(e.field(), "byte 34");
    EXPECT_THAT(e.what(), StartsWith("p.json: byte 34: malformed JSON"));
  }
}

TEST(PostureJson, NumberTooLargeForADoubleIsAJsonErrorNamingTheFile) {
  // 1e999 overflows a double; nlohmann::json throws out_of_range (406), which must not escape
  // as a bare "[json.exception.out_of_range.406] ..." without the file.
  const std::vector<int> lbof{lk().marker_index("LBOF")};
  try {
    (void)parse_posture(R"({"positions": {"LBOF": [0, 1e999, 0]}})", "p.json", lk(), lbof);
    ADD_FAILURE() << "1e999 accepted";
  } catch (const JsonError& e) {
    EXPECT_EQ(e.file(), "p.json");
    EXPECT_THAT(e.what(), StartsWith("p.json: "));
    EXPECT_THAT(e.what(), HasSubstr("1e999"));
  } catch (const std::exception& e) {
    ADD_FAILURE() << "expected a JsonError naming p.json, got: " << e.what();
  }
}

TEST(PostureJson, ToJsonAndBackKeepsPositionsTo1e12) {
  const Positions& ref = *humosim().reference_posture;
  const std::vector<int> all;
  const std::string text = posture_to_json(lk(), ref);
  const Positions back = parse_posture(text, "", lk(), all);
  EXPECT_LT((back - ref).cwiseAbs().maxCoeff(), 1e-12);

  // A subset: only those markers are written.
  const std::string sub = posture_to_json(lk(), ref, main_chain().markers);
  const Positions x = parse_posture(sub, "", lk(), main_chain().markers);
  EXPECT_TRUE(x.col(lk().marker_index("RHIP")).array().isNaN().all());
  EXPECT_THAT(sub, ::testing::Not(HasSubstr("RHIP")));
  EXPECT_THAT(sub, HasSubstr("\"RFRONTHAND\""));
}

// ---- lengths documents --------------------------------------------------------------------------

TEST(LengthsJson, FixtureIsReadInChainLinkOrder) {
  const std::vector<double> l = parse_lengths(read_text_file(fixture("lengths_other_subject.json")),
                                              fixture("lengths_other_subject.json"), lk(), &main_chain());
  ASSERT_EQ(l.size(), 10u);
  EXPECT_EQ(l[0], 0.187);     // LBOF-LANKLE, 0.17 m x 1.1
  EXPECT_EQ(l[7], 0.308110);  // RELBOW-RWRIST x 1.2
  for (double v : l) EXPECT_GT(v, 0.0);
}

TEST(LengthsJson, ErrorsNameTheLink) {
  auto parse = [](const std::string& name, const Chain* chain) {
    return [name, chain] { (void)parse_lengths(read_text_file(fixture(name)), fixture(name), lk(), chain); };
  };
  expect_json_error(parse("lengths_missing_link.json", &main_chain()), fixture("lengths_missing_link.json"),
                    "/lengths/LKNEE-LHIP", "missing field");
  expect_json_error(parse("lengths_unknown_link.json", &main_chain()), fixture("lengths_unknown_link.json"),
                    "/lengths/RHIP-RKNEE", "not a link of chain 'main'");
  expect_json_error(parse("lengths_zero.json", &main_chain()), fixture("lengths_zero.json"),
                    "/lengths/RELBOW-RWRIST", "expected a length > 0 (metres)");
  // Without a chain, every link of the linkage is required: the first link of the right leg.
  expect_json_error(parse("lengths_other_subject.json", nullptr), fixture("lengths_other_subject.json"),
                    "/lengths/LHIP-RHIP", "missing field");
  expect_json_error([] { (void)parse_lengths(R"({"lengths": [0.1]})", "l.json", lk(), &main_chain()); },
                    "l.json", "/lengths", "expected an object, got array");
  expect_json_error([] { (void)parse_lengths(R"({"length": {}})", "l.json", lk(), &main_chain()); },
                    "l.json", "/lengths", "missing field");
}

// ---- parameter documents ------------------------------------------------------------------------

TEST(ChainParamsJson, FixtureHoldsTheEncodingOfTheReferencePosture) {
  const ChainParamsDoc doc = parse_params_file("params_main.json");
  EXPECT_EQ(doc.chain, "main");
  ASSERT_EQ(doc.values.size(), 35);
  ASSERT_TRUE(doc.lengths && doc.proximal && doc.distal);

  const Positions& ref = *humosim().reference_posture;
  ChainWorkspace ws(main_plan());
  Eigen::VectorXd p(main_plan().param_count());
  encode_chain(main_plan(), ref, p, ws);
  EXPECT_LT((doc.values - p).cwiseAbs().maxCoeff(), 1e-12);
  for (std::size_t i = 0; i < doc.lengths->size(); ++i)
    EXPECT_NEAR((*doc.lengths)[i], ws.measured[i], 1e-15) << i;
  EXPECT_EQ(*doc.proximal, ref.col(lk().marker_index("LBOF")));
  EXPECT_EQ(*doc.distal, ref.col(lk().marker_index("RFRONTHAND")));
}

TEST(ChainParamsJson, EncodeWriteReadDecodeReproducesThePostureTo1e9) {
  // What `mopred chain encode` then `mopred chain decode` do, through the io layer.
  const Positions x = parse_posture_file("posture_main.json", main_chain().markers);
  ChainWorkspace ws(main_plan());
  ChainParamsDoc doc;
  doc.chain = "main";
  doc.values.resize(main_plan().param_count());
  encode_chain(main_plan(), x, doc.values, ws);
  doc.lengths = ws.measured;
  doc.proximal = x.col(main_chain().markers.front());
  doc.distal = x.col(main_chain().markers.back());
  const std::string text = chain_params_to_json(lk(), main_chain(), main_plan(), doc);

  const ChainParamsDoc back = parse_chain_params(text, "params.json", lk(), main_chain(), main_plan());
  const ChainLengths lengths(main_plan(), *back.lengths);
  Positions y = Positions::Zero(3, lk().marker_count());
  y.col(main_chain().markers.front()) = *back.proximal;
  y.col(main_chain().markers.back()) = *back.distal;
  decode_chain(main_plan(), lengths, back.values, y, ws);
  const Positions out = parse_posture(posture_to_json(lk(), y, main_chain().markers), "", lk(),
                                      main_chain().markers);
  for (int m : main_chain().markers)
    EXPECT_LT((out.col(m) - x.col(m)).norm(), 1e-9) << lk().marker_name(m);
}

TEST(ChainParamsJson, DocumentNamesFormatLinkageOrderAndDof) {
  const ChainParamsDoc doc = parse_params_file("params_main.json");
  const std::string text = chain_params_to_json(lk(), main_chain(), main_plan(), doc);
  EXPECT_THAT(text, HasSubstr("\"format\": \"mopred-chain-params\""));
  EXPECT_THAT(text, HasSubstr("\"linkage\": \"humosim23\""));
  EXPECT_THAT(text, HasSubstr("\"linkage_version\": 1"));
  EXPECT_THAT(text, HasSubstr("\"dof\": 17"));
  EXPECT_THAT(text, HasSubstr("\"order\": [\n    \"C7T1.qs\",\n    \"C7T1.qd\""));
  EXPECT_THAT(text, HasSubstr("\"LBOF-LANKLE\": 0.16999999999999998"));
}

TEST(ChainParamsJson, OptionalLengthsAndEndpointsMayBeLeftOut) {
  const ChainParamsDoc doc = parse_params_file("params_no_lengths.json");
  EXPECT_FALSE(doc.lengths.has_value());
  EXPECT_TRUE(doc.proximal.has_value());
  ChainParamsDoc bare = doc;
  bare.proximal.reset();
  bare.distal.reset();
  const std::string text = chain_params_to_json(lk(), main_chain(), main_plan(), bare);
  EXPECT_THAT(text, ::testing::Not(HasSubstr("\"proximal\"")));
  const ChainParamsDoc back = parse_chain_params(text, "", lk(), main_chain(), main_plan());
  EXPECT_FALSE(back.lengths || back.proximal || back.distal);
  EXPECT_EQ(back.values, doc.values);
}

TEST(ChainParamsJson, StretchParametersAtTheBoundsAreAccepted) {
  ChainParamsDoc doc = parse_params_file("params_main.json");
  for (int i = 0; i < main_plan().param_count(); ++i) {
    const ParamKind k = main_plan().param_kind(i);
    if (k == ParamKind::Qs || k == ParamKind::Q) doc.values[i] = 0.0;
    if (k == ParamKind::Qd) doc.values[i] = 1.0;
  }
  const std::string text = chain_params_to_json(lk(), main_chain(), main_plan(), doc);
  EXPECT_EQ(parse_chain_params(text, "", lk(), main_chain(), main_plan()).values, doc.values);
}

struct ParamsCase {
  const char* file;
  const char* field;
  const char* message;
};

class ChainParamsJsonError : public ::testing::TestWithParam<ParamsCase> {};

TEST_P(ChainParamsJsonError, NamesTheFileAndTheField) {
  const ParamsCase& c = GetParam();
  const std::string path = fixture(c.file);
  try {
    (void)parse_params_file(c.file);
    FAIL() << c.file << " parsed without an error";
  } catch (const JsonError& e) {
    EXPECT_EQ(e.file(), path);
    EXPECT_EQ(e.field(), c.field);
    EXPECT_THAT(e.what(), StartsWith(path + ": " + c.field + ": " + c.message));
  } catch (const std::exception& e) {
    FAIL() << c.file << ": expected a JsonError naming " << c.field << ", got: " << e.what();
  }
}

INSTANTIATE_TEST_SUITE_P(
    Fixtures, ChainParamsJsonError,
    ::testing::Values(
        ParamsCase{"params_missing_param.json", "/params/RELBOW.q", "missing field"},
        ParamsCase{"params_string_value.json", "/params/RELBOW.nx", "expected a number, got string"},
        ParamsCase{"params_q_out_of_range.json", "/params/LHIP.qs",
                   "expected a stretch parameter in [0, 1]"},
        ParamsCase{"params_extra_param.json", "/params", "expected 35 parameters, got 36"},
        ParamsCase{"params_wrong_chain.json", "/chain",
                   "parameters are for chain 'left_arm', expected 'main'"},
        ParamsCase{"params_wrong_linkage.json", "/linkage",
                   "parameters are for linkage 'other23', expected 'humosim23'"},
        ParamsCase{"params_no_chain.json", "/chain", "missing field"},
        ParamsCase{"params_distal_two_numbers.json", "/distal", "expected [x, y, z], got 2 numbers"},
        ParamsCase{"params_nan.json", "byte 1963", "malformed JSON ("},
        // A params file of another version of the linkage refers to other markers or pivots.
        ParamsCase{"params_wrong_linkage_version.json", "/linkage_version", ""}),
    [](const ::testing::TestParamInfo<ParamsCase>& p) {
      std::string out;
      bool up = true;
      const std::string f = p.param.file;
      for (char ch : f.substr(7, f.find('.') - 7)) {  // drop "params_"
        if (ch == '_') { up = true; continue; }
        out += up ? static_cast<char>(ch - ('a' <= ch && ch <= 'z' ? 'a' - 'A' : 0)) : ch;
        up = false;
      }
      return out;
    });

TEST(ChainParamsJson, NumberTooLargeForADoubleIsAJsonErrorNamingTheFile) {
  // "RELBOW.nx": 1e999 -- nlohmann::json throws out_of_range (406), not parse_error.
  const std::string path = fixture("params_overflow.json");
  try {
    (void)parse_params_file("params_overflow.json");
    FAIL() << "1e999 accepted";
  } catch (const JsonError& e) {
    EXPECT_EQ(e.file(), path);
    EXPECT_THAT(e.what(), StartsWith(path + ": "));
    EXPECT_THAT(e.what(), HasSubstr("1e999"));
  } catch (const std::exception& e) {
    FAIL() << "expected a JsonError naming " << path << ", got: " << e.what();
  }
}

TEST(ChainParamsJson, ChainOrLinkageMismatchIsNamed) {
  const Chain& arm = lk().chain("left_arm");
  const ChainPlan arm_plan(arm.link_count(), arm.pivots, arm.markers);
  const std::string path = fixture("params_main.json");
  expect_json_error([&] { (void)parse_chain_params(read_text_file(path), path, lk(), arm, arm_plan); },
                    path, "/chain", "parameters are for chain 'main', expected 'left_arm'");
  const LinkageFile tiny = load_linkage(MOPRED_SOURCE_DIR "/tests/data/linkage/tiny.json");
  const Chain& tmain = tiny.linkage.chain("main");
  const ChainPlan tplan(tmain.link_count(), tmain.pivots, tmain.markers);
  expect_json_error([&] { (void)parse_chain_params(read_text_file(path), path, tiny.linkage, tmain, tplan); },
                    path, "/linkage", "parameters are for linkage 'humosim23', expected 'tiny'");
}

TEST(ChainParamsJson, BadLengthsAndEndpointsInsideTheDocumentAreNamed) {
  const std::string text = read_text_file(fixture("params_main.json"));
  auto with = [&](const std::string& from, const std::string& to) {
    std::string t = text;
    const auto at = t.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    return t.replace(at, from.size(), to);
  };
  auto parse = [](const std::string& t) {
    return [t] { (void)parse_chain_params(t, "p.json", lk(), main_chain(), main_plan()); };
  };
  expect_json_error(parse(with("\"LBOF-LANKLE\": 0.16999999999999998", "\"LBOF-LANKLE\": -0.17")),
                    "p.json", "/lengths/LBOF-LANKLE", "expected a length > 0 (metres)");
  expect_json_error(parse(with("\"LBOF-LANKLE\": 0.16999999999999998", "\"LBOF-RANKLE\": 0.17")),
                    "p.json", "/lengths/LBOF-LANKLE", "missing field");
  expect_json_error(parse(with("\"proximal\": [", "\"proximal\": [\"0\", ")), "p.json", "/proximal/0",
                    "expected a number, got string");
  expect_json_error(parse(with("\"params\": {", "\"params\": [], \"x\": {")), "p.json", "/params",
                    "expected an object, got array");
}

// ---- property: the parameter document is exact --------------------------------------------------

/// Any finite double (all exponents, subnormals, signed zeros) from 64 random bits.
double any_finite(std::uint64_t bits) {
  double x = std::bit_cast<double>(bits);
  if (!std::isfinite(x)) x = std::bit_cast<double>(bits & 0x800FFFFFFFFFFFFFull);  // exponent 0
  return x;
}

RC_GTEST_PROP(ChainParamsJsonProperty, ToJsonThenParseIsExact, ()) {
  const ChainPlan& plan = main_plan();
  ChainParamsDoc doc;
  doc.chain = "main";
  doc.values.resize(plan.param_count());
  for (int i = 0; i < plan.param_count(); ++i) {
    const ParamKind k = plan.param_kind(i);
    const bool stretch = k == ParamKind::Qs || k == ParamKind::Qd || k == ParamKind::Q;
    const std::uint64_t bits = *rc::gen::arbitrary<std::uint64_t>();
    const int mode = *rc::gen::inRange(0, 4);
    double v = 0.0;
    if (stretch) {
      // q in [0, 1]: the bounds, a uniform 53-bit value, or a value of any binade below 1.
      if (mode == 0) v = *rc::gen::element(0.0, 1.0, std::nextafter(1.0, 0.0), 5e-324);
      else if (mode == 1) v = static_cast<double>(bits >> 11) * 0x1p-53;
      else {
        v = std::abs(any_finite(bits));
        if (v > 1.0) v = 1.0 / v;
      }
    } else {
      // A normal component: usually a unit-vector coordinate, sometimes any finite double.
      v = mode == 0 ? any_finite(bits) : static_cast<double>(bits >> 11) * 0x1p-52 - 1.0;
    }
    doc.values[i] = v;
  }
  std::vector<double> lengths(10);
  for (double& l : lengths) {
    l = std::abs(any_finite(*rc::gen::arbitrary<std::uint64_t>()));
    if (l == 0.0) l = 0.25;
  }
  doc.lengths = lengths;
  doc.proximal = Vec3(*rc::gen::inRange(-3000, 3000) * 1e-3 + 1e-7, 0.1, -2.5);
  doc.distal = Vec3(1.0 / 3.0, -2.0 / 3.0, 1.234567890123456);

  const std::string text = chain_params_to_json(lk(), main_chain(), plan, doc);
  const ChainParamsDoc back = parse_chain_params(text, "", lk(), main_chain(), plan);
  RC_ASSERT(back.chain == "main");
  for (int i = 0; i < plan.param_count(); ++i)
    RC_ASSERT(std::bit_cast<std::uint64_t>(back.values[i]) ==
              std::bit_cast<std::uint64_t>(doc.values[i]));
  RC_ASSERT(back.lengths.has_value());
  for (std::size_t i = 0; i < lengths.size(); ++i)
    RC_ASSERT(std::bit_cast<std::uint64_t>((*back.lengths)[i]) == std::bit_cast<std::uint64_t>(lengths[i]));
  // Endpoints are written rounded to 1e-12 m (posture precision), not bit-exact.
  RC_ASSERT((*back.proximal - *doc.proximal).cwiseAbs().maxCoeff() <= 1e-12);
  RC_ASSERT((*back.distal - *doc.distal).cwiseAbs().maxCoeff() <= 1e-12);
}

}  // namespace
}  // namespace mopred::io
