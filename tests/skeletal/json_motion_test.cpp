// Tests of the JSON motion writer and reader (include/mopred/io/json_motion.hpp).
#include "mopred/io/json_motion.hpp"

#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

using mopred::ParseError;
using mopred::RawMotion;
using mopred::io::read_json_motion_text;
using mopred::io::write_json_motion_text;

namespace {

RC_GTEST_PROP(json_motion, round_trip_keeps_everything, ()) {
  RawMotion m;
  const int np = *rc::gen::inRange(0, 5);
  const int nf = *rc::gen::inRange(0, 20);
  for (int k = 0; k < np; ++k) m.labels.push_back(*rc::gen::element<std::string>("a", "b\"q", "\\x", "ü", "tab\t") + std::to_string(k));
  m.rate_hz = *rc::gen::element(30.0, 120.0, 29.97, 1e-3);
  m.xyz.setZero(nf, 3 * np);
  m.missing.setConstant(nf, np, false);
  for (int f = 0; f < nf; ++f) {
    for (int k = 0; k < np; ++k) {
      if (*rc::gen::inRange(0, 4) == 0) {
        m.missing(f, k) = true;
        continue;
      }
      for (int c = 0; c < 3; ++c) m.xyz(f, 3 * k + c) = *rc::gen::map(rc::gen::arbitrary<int>(), [](int v) { return v * 1.1e-7; });
    }
  }
  const auto r = read_json_motion_text(write_json_motion_text(m), "rt.json");
  RC_ASSERT(r.labels == m.labels);
  RC_ASSERT(r.rate_hz == m.rate_hz);
  RC_ASSERT(r.xyz == m.xyz);
  RC_ASSERT(r.missing == m.missing);
}

TEST(json_motion, document_layout) {
  RawMotion m;
  m.labels = {"A", "B"};
  m.rate_hz = 100;
  m.xyz.setZero(1, 6);
  m.xyz << 0.5, 1, -2, 0, 0, 0;
  m.missing.setConstant(1, 2, false);
  m.missing(0, 1) = true;
  EXPECT_EQ(write_json_motion_text(m),
            "{\"format\":\"mopred-motion\",\"format_version\":1,\"rate_hz\":100.0,\"labels\":[\"A\",\"B\"],"
            "\"frames\":[\n[[0.5,1.0,-2.0],null]\n]}\n");
  m.missing(0, 1) = false;
  m.xyz(0, 4) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW((void)write_json_motion_text(m), mopred::Error);
}

TEST(json_motion, malformed_documents_are_rejected_clearly) {
  const std::string ok = R"({"format":"mopred-motion","format_version":1,"rate_hz":10,"labels":["A"],"frames":[[[1,2,3]],[null]]})";
  EXPECT_EQ(read_json_motion_text(ok, "ok.json").frame_count(), 2);
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"{\n\"format\":\n", "line 3"},
      {"[]", "a JSON object"},
      {R"({"format":"other","format_version":1,"rate_hz":10,"labels":[],"frames":[]})", "format"},
      {R"({"format":"mopred-motion","format_version":2,"rate_hz":10,"labels":[],"frames":[]})", "format_version"},
      {R"({"format":"mopred-motion","format_version":1,"rate_hz":-1,"labels":[],"frames":[]})", "rate_hz"},
      {R"({"format":"mopred-motion","format_version":1,"rate_hz":10,"labels":[1],"frames":[]})", "labels[0]"},
      {R"({"format":"mopred-motion","format_version":1,"rate_hz":10,"labels":["A"],"frames":[[]]})", "frames[0]"},
      {R"({"format":"mopred-motion","format_version":1,"rate_hz":10,"labels":["A"],"frames":[[[1,2]]]})", "frames[0][0]"},
      {R"({"format":"mopred-motion","format_version":1,"rate_hz":10,"labels":["A"],"frames":[[[1,"2",3]]]})", "frames[0][0][1]"},
  };
  for (const auto& [text, expected] : cases) {
    try {
      (void)read_json_motion_text(text, "bad.json");
      ADD_FAILURE() << "accepted: " << text;
    } catch (const ParseError& e) {
      EXPECT_EQ(e.file(), "bad.json");
      EXPECT_NE(std::string(e.what()).find(expected), std::string::npos) << e.what() << " | wanted: " << expected;
    }
  }
}

}  // namespace
