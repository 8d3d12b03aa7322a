// Tests of include/mopred/io/linkage_json.hpp: the shipped humosim23 file, and every way a linkage
// file can be wrong (fixtures in tests/data/linkage/, one mistake each, shared with the CLI tests
// in tests/apps/): the message names the file and the JSON pointer or the offending item.
#include "mopred/io/linkage_json.hpp"

#include <cmath>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace mopred::io {
namespace {

using ::testing::HasSubstr;
using ::testing::StartsWith;
using K = LinkageError::Kind;

std::string fixture(const std::string& name) {
  return MOPRED_SOURCE_DIR "/tests/data/linkage/" + name;
}

const LinkageFile& humosim() {
  static const LinkageFile f = load_linkage(MOPRED_SOURCE_DIR "/linkages/humosim23.json");
  return f;
}

/// "ref_two_numbers.json" -> "RefTwoNumbers" (a gtest parameter name).
std::string camel(const std::string& file) {
  std::string out;
  bool up = true;
  for (char ch : file.substr(0, file.find('.'))) {
    if (ch == '_') {
      up = true;
    } else {
      out += up ? static_cast<char>(ch - ('a' <= ch && ch <= 'z' ? 'a' - 'A' : 0)) : ch;
      up = false;
    }
  }
  return out;
}

std::vector<std::string> names(const Linkage& lk, const std::vector<int>& markers) {
  std::vector<std::string> out;
  for (int m : markers) out.push_back(lk.marker_name(m));
  return out;
}

TEST(LinkageJson, ShippedHumosim23HasThePapersMarkersAndChains) {
  const LinkageFile& f = humosim();
  const Linkage& lk = f.linkage;
  EXPECT_EQ(lk.id(), "humosim23");
  EXPECT_EQ(lk.version(), 1);
  EXPECT_EQ(f.path, MOPRED_SOURCE_DIR "/linkages/humosim23.json");
  ASSERT_EQ(lk.marker_count(), 23);
  for (const char* m : {"LBOF", "RBOF", "LANKLE", "RANKLE", "LKNEE", "RKNEE", "LHIP", "RHIP",
                        "LSHOULDER", "RSHOULDER", "LELBOW", "RELBOW", "LWRIST", "RWRIST",
                        "LFRONTHAND", "RFRONTHAND", "LBACKHAND", "RBACKHAND", "L5S1", "C7T1",
                        "SUPSTERNALE", "TRAGION", "NASION"})
    EXPECT_TRUE(lk.find_marker(m).has_value()) << m;
  ASSERT_EQ(lk.chains().size(), 5u);
  std::vector<std::string> chain_names;
  for (const Chain& c : lk.chains()) chain_names.push_back(c.name);
  EXPECT_THAT(chain_names, ::testing::ElementsAre("main", "right_leg", "left_arm", "head", "sternum"));
  EXPECT_EQ(lk.link_count(), 22);

  const Chain& main = lk.chain("main");
  EXPECT_EQ(main.kind, ChainKind::Closed);
  EXPECT_EQ(main.link_count(), 10);
  EXPECT_EQ(Linkage::degrees_of_freedom(main), 17);
  EXPECT_THAT(names(lk, main.markers),
              ::testing::ElementsAre("LBOF", "LANKLE", "LKNEE", "LHIP", "L5S1", "C7T1", "RSHOULDER",
                                     "RELBOW", "RWRIST", "RBACKHAND", "RFRONTHAND"));
  // Pivot precedence C7/T1, left hip, right shoulder, right elbow, left knee (local indices).
  EXPECT_THAT(main.pivots, ::testing::ElementsAre(5, 3, 6, 7, 2));
  EXPECT_EQ(lk.chain("right_leg").kind, ChainKind::Closed);
  EXPECT_TRUE(lk.chain("right_leg").distal_is_input);
  EXPECT_EQ(lk.chain("head").kind, ChainKind::Free);
  EXPECT_THAT(names(lk, {lk.chain("head").frame.begin(), lk.chain("head").frame.end()}),
              ::testing::ElementsAre("L5S1", "C7T1", "RSHOULDER"));
  EXPECT_THAT(names(lk, lk.input_markers()),
              ::testing::ElementsAre("LBOF", "RFRONTHAND", "RBOF", "LFRONTHAND"));
}

TEST(LinkageJson, ShippedHumosim23HasAFiniteReferencePostureOfEveryMarker) {
  const LinkageFile& f = humosim();
  ASSERT_TRUE(f.reference_posture.has_value());
  EXPECT_DOUBLE_EQ(f.reference_stature_m, 1.72);
  const Positions& x = *f.reference_posture;
  ASSERT_EQ(x.rows(), 3);
  ASSERT_EQ(x.cols(), 23);
  EXPECT_TRUE(x.allFinite());
  const int grip = f.linkage.marker_index("RFRONTHAND");
  EXPECT_EQ(x.col(grip), Vec3(0.475, -0.3, 1.3));
  EXPECT_EQ(x.col(f.linkage.marker_index("LBOF")), Vec3(0, 0, 0));
  // No zero-length link in the reference posture.
  for (int l = 0; l < f.linkage.link_count(); ++l) {
    const Link& link = f.linkage.links()[static_cast<std::size_t>(l)];
    EXPECT_GT((x.col(link.proximal) - x.col(link.distal)).norm(), 0.01) << f.linkage.link_name(l);
  }
}

TEST(LinkageJson, SmallFixtureLoadsWithBranchesAndPosture) {
  const LinkageFile f = load_linkage(fixture("tiny.json"));
  const Linkage& lk = f.linkage;
  EXPECT_EQ(lk.id(), "tiny");
  EXPECT_EQ(lk.description(), "test fixture: a four-link main chain, a closed arm and a free tip");
  EXPECT_EQ(lk.marker_count(), 7);
  ASSERT_EQ(lk.chains().size(), 3u);
  EXPECT_EQ(lk.chains()[1].kind, ChainKind::Closed);  // "kind": "closed" given
  EXPECT_EQ(lk.chains()[0].kind, ChainKind::Closed);  // kind defaults to closed
  EXPECT_EQ(lk.chains()[2].kind, ChainKind::Free);
  EXPECT_THAT(names(lk, lk.input_markers()), ::testing::ElementsAre("A", "D", "G"));
  ASSERT_TRUE(f.reference_posture.has_value());
  EXPECT_EQ(f.reference_posture->col(lk.marker_index("E")), Vec3(1, 1, 2));
  EXPECT_DOUBLE_EQ(f.reference_stature_m, 1.0);
}

TEST(LinkageJson, ReferencePostureIsOptional) {
  const LinkageFile f = parse_linkage(R"({
    "format": "mopred-linkage", "format_version": 1, "id": "two", "version": 3,
    "markers": [{"name": "A"}, {"name": "B"}, {"name": "C"}],
    "chains": [{"name": "main", "markers": ["A", "B", "C"]}]})",
                                      "mem.json");
  EXPECT_EQ(f.linkage.id(), "two");
  EXPECT_EQ(f.linkage.version(), 3);
  EXPECT_FALSE(f.reference_posture.has_value());
  EXPECT_EQ(f.reference_stature_m, 0.0);
  EXPECT_TRUE(f.linkage.chain("main").pivots.empty());
}

TEST(LinkageJson, MissingFileIsAnErrorNamingThePath) {
  const std::string path = fixture("nosuch.json");
  try {
    (void)load_linkage(path);
    FAIL() << "no Error";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()), path + ": cannot open file for reading");
  }
}

TEST(LinkageJson, TextWithoutAFileNameSaysInput) {
  try {
    (void)parse_linkage(R"({"format": "mopred-linkage"})", "");
    FAIL() << "no JsonError";
  } catch (const JsonError& e) {
    EXPECT_STREQ(e.what(), "<input>: /format_version: missing field");
  }
  try {
    (void)parse_linkage(R"({"format": "mopred-linkage", "format_version": 1, "id": "t", "version": 1,
      "markers": [{"name": "A"}, {"name": "B"}], "chains": [{"name": "main", "markers": ["A", "B"]}]})",
                        "");
    FAIL() << "no LinkageError";
  } catch (const LinkageError& e) {
    EXPECT_EQ(e.kind(), K::TooFewLinks);
    EXPECT_THAT(e.what(), StartsWith("<input>: linkage 't': chain 'main': has 1 link(s)"));
  }
}

// ---- malformed JSON and wrong fields: JsonError "<file>: <pointer>: <message>" ------------------

struct JsonCase {
  const char* file;
  const char* field;    ///< JSON pointer, or "byte N"
  const char* message;  ///< the whole message after "<file>: <field>: " (prefix for syntax errors)
};

class LinkageJsonError : public ::testing::TestWithParam<JsonCase> {};

TEST_P(LinkageJsonError, NamesTheFileAndTheField) {
  const JsonCase& c = GetParam();
  const std::string path = fixture(c.file);
  try {
    (void)load_linkage(path);
    FAIL() << c.file << " loaded without an error";
  } catch (const JsonError& e) {
    EXPECT_EQ(e.file(), path);
    EXPECT_EQ(e.field(), c.field);
    const std::string head = path + ": " + c.field + ": " + c.message;
    if (std::string(c.field).starts_with("byte "))
      EXPECT_THAT(e.what(), StartsWith(head));
    else
      EXPECT_EQ(std::string(e.what()), head);
  } catch (const std::exception& e) {
    FAIL() << c.file << ": expected a JsonError, got: " << e.what();
  }
}

INSTANTIATE_TEST_SUITE_P(
    Fixtures, LinkageJsonError,
    ::testing::Values(
        JsonCase{"syntax_error.json", "byte 53", "malformed JSON ("},
        JsonCase{"empty.json", "byte 1", "malformed JSON ("},
        JsonCase{"not_an_object.json", "/", "expected an object, got array"},
        JsonCase{"missing_format.json", "/format", "missing field"},
        JsonCase{"wrong_format.json", "/format",
                 "expected \"mopred-linkage\", got \"mopred-chain-params\""},
        JsonCase{"format_version_2.json", "/format_version",
                 "this build reads format_version 1, got 2"},
        JsonCase{"format_version_string.json", "/format_version", "expected an integer, got string"},
        JsonCase{"missing_chain_markers.json", "/chains/0/markers", "missing field"},
        JsonCase{"pivot_wrong_type.json", "/chains/0/pivots/0", "expected a string, got number"},
        JsonCase{"bad_kind.json", "/chains/1/kind", "expected \"closed\" or \"free\", got \"open\""},
        JsonCase{"ref_missing_marker.json", "/reference_posture/positions/C", "missing field"},
        JsonCase{"ref_unknown_marker.json", "/reference_posture/positions/Z",
                 "not a marker of linkage 'tiny'"},
        JsonCase{"ref_two_numbers.json", "/reference_posture/positions/B",
                 "expected [x, y, z], got 2 numbers"},
        JsonCase{"ref_zero_stature.json", "/reference_posture/stature_m", "expected a stature > 0"}),
    [](const ::testing::TestParamInfo<JsonCase>& p) { return camel(p.param.file); });

TEST(LinkageJson, IntegerOutOfRangeIsRejectedNotTruncated) {
  // "version": 4294967297 (2^32 + 1) must not silently become version 1.
  const std::string path = fixture("version_overflow.json");
  try {
    const LinkageFile f = load_linkage(path);
    FAIL() << "loaded; version read as " << f.linkage.version();
  } catch (const JsonError& e) {
    EXPECT_EQ(e.field(), "/version");
    EXPECT_THAT(e.what(), StartsWith(path + ": /version: "));
  }
}

TEST(LinkageJson, NonIntegralFormatVersionIsRejected) {
  try {
    (void)parse_linkage(R"({"format": "mopred-linkage", "format_version": 1.5})", "v.json");
    FAIL() << "no JsonError";
  } catch (const JsonError& e) {
    EXPECT_STREQ(e.what(), "v.json: /format_version: expected an integer, got number");
  }
}

TEST(LinkageJson, WrongTypesDeepInsideNameThePointer) {
  auto expect = [](const std::string& text, const std::string& message) {
    try {
      (void)parse_linkage(text, "t.json");
      ADD_FAILURE() << "no JsonError for " << text;
    } catch (const JsonError& e) {
      EXPECT_EQ(std::string(e.what()), "t.json: " + message);
    }
  };
  const std::string head = R"({"format": "mopred-linkage", "format_version": 1, "id": "t", "version": 1, )";
  expect(head + R"("markers": {"name": "A"}, "chains": []})", "/markers: expected an array, got object");
  expect(head + R"("markers": [{"name": 7}], "chains": []})", "/markers/0/name: expected a string, got number");
  expect(head + R"("markers": [{"name": "A"}], "chains": [{"name": "m", "markers": "A"}]})",
         "/chains/0/markers: expected an array, got string");
  expect(head + R"("markers": [{"name": "A"}], "chains": [{"name": "m", "markers": ["A", null]}]})",
         "/chains/0/markers/1: expected a string, got null");
  expect(head + R"("markers": [{"name": "A"}], "chains": [{"name": "m", "kind": "free", "markers": ["A", "B"], "frame": ["A", "B"]}]})",
         "/chains/0/frame: expected 3 marker names, got 2");
  expect(R"({"format": "mopred-linkage", "format_version": 1, "id": 5})", "/id: expected a string, got number");
}

// ---- linkage rules: LinkageError of the core, prefixed by the file ------------------------------

struct RuleCase {
  const char* file;
  LinkageError::Kind kind;
  const char* item;
  const char* message;  ///< after "<file>: linkage 'tiny': "
};

class LinkageJsonRuleError : public ::testing::TestWithParam<RuleCase> {};

TEST_P(LinkageJsonRuleError, IsTypedNamesTheItemAndIsPrefixedByTheFile) {
  const RuleCase& c = GetParam();
  const std::string path = fixture(c.file);
  try {
    (void)load_linkage(path);
    FAIL() << c.file << " loaded without an error";
  } catch (const LinkageError& e) {
    EXPECT_EQ(e.kind(), c.kind);
    EXPECT_EQ(e.item(), c.item);
    EXPECT_EQ(std::string(e.what()), path + ": linkage 'tiny': " + c.message);
  } catch (const std::exception& e) {
    FAIL() << c.file << ": expected a LinkageError, got: " << e.what();
  }
}

INSTANTIATE_TEST_SUITE_P(
    Fixtures, LinkageJsonRuleError,
    ::testing::Values(
        RuleCase{"unknown_marker.json", K::UnknownMarker, "X", "chain 'main': unknown marker 'X'"},
        RuleCase{"duplicate_marker.json", K::DuplicateName, "B", "duplicate marker name 'B'"},
        RuleCase{"duplicate_chain.json", K::DuplicateName, "arm", "duplicate chain name 'arm'"},
        RuleCase{"one_link_chain.json", K::TooFewLinks, "arm",
                 "chain 'arm': has 1 link(s); a closed chain needs at least two"},
        RuleCase{"repeated_marker.json", K::RepeatedMarker, "B",
                 "chain 'main': marker 'B' appears twice"},
        RuleCase{"pivot_not_in_chain.json", K::PivotNotInChain, "A",
                 "chain 'main': pivot 'A' is not an interior marker of the chain"},
        RuleCase{"anchor_not_placed.json", K::AnchorNotPlaced, "E",
                 "chain 'arm': anchor 'E' is not placed by an earlier chain (list the chain that "
                 "places it first)"},
        RuleCase{"placed_twice.json", K::PlacedTwice, "B",
                 "chain 'arm': marker 'B' is already placed by an earlier chain"},
        RuleCase{"marker_not_placed.json", K::MarkerNotPlaced, "H",
                 "marker 'H' is not placed by any chain"},
        RuleCase{"frame_unknown_marker.json", K::UnknownMarker, "Z",
                 "chain 'tip': frame marker 2 'Z' is not a declared marker"}),
    [](const ::testing::TestParamInfo<RuleCase>& p) { return camel(p.param.file); });

}  // namespace
}  // namespace mopred::io
