// Tests of the CSV motion reader and writer (include/mopred/io/csv_motion.hpp).
#include "mopred/io/csv_motion.hpp"

#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <cmath>
#include <string>
#include <vector>

using mopred::ParseError;
using mopred::RawMotion;
using mopred::io::read_csv_motion_text;
using mopred::io::write_csv_motion_text;

namespace {

// A random motion: 0-5 markers, 2-30 frames, some samples missing, arbitrary rate.
RawMotion random_motion() {
  RawMotion m;
  const int np = *rc::gen::inRange(0, 6);
  const int nf = *rc::gen::inRange(2, 31);
  for (int k = 0; k < np; ++k) m.labels.push_back("m" + std::to_string(k) + *rc::gen::element<std::string>("", "_a", ".R", "x y"));
  m.rate_hz = *rc::gen::element(30.0, 100.0, 120.0, 29.97, 1.0 / 3.0);
  m.xyz.setZero(nf, 3 * np);
  m.missing.setConstant(nf, np, false);
  for (int f = 0; f < nf; ++f) {
    for (int k = 0; k < np; ++k) {
      if (*rc::gen::inRange(0, 5) == 0) {
        m.missing(f, k) = true;
        continue;
      }
      for (int c = 0; c < 3; ++c) m.xyz(f, 3 * k + c) = *rc::gen::map(rc::gen::inRange(-2000000, 2000000), [](int v) { return v * 1.37e-6; });
    }
  }
  return m;
}

RC_GTEST_PROP(csv_motion, round_trip_keeps_labels_coordinates_and_missing_mask, ()) {
  const RawMotion m = random_motion();
  const auto r = read_csv_motion_text(write_csv_motion_text(m), "rt.csv");
  RC_ASSERT(r.labels == m.labels);
  RC_ASSERT(r.xyz == m.xyz);
  RC_ASSERT(r.missing == m.missing);
  RC_ASSERT(std::abs(r.rate_hz - m.rate_hz) < 1e-9 * m.rate_hz);
  RC_ASSERT(r.time_s.size() == static_cast<std::size_t>(m.frame_count()));
}

TEST(csv_motion, layout_nan_and_blank_fields) {
  const std::string text =
      "time,A_x,A_y,A_z,B_x,B_y,B_z\r\n"
      "0,1,2,3,,,\r\n"
      "0.01,1.5,NaN,3,4,5,6\r\n"
      "0.02,1e-3,2,3,-nan,5,6\r\n";
  const auto m = read_csv_motion_text(text, "a.csv");
  EXPECT_EQ(m.labels, (std::vector<std::string>{"A", "B"}));
  EXPECT_NEAR(m.rate_hz, 100.0, 1e-9);
  ASSERT_EQ(m.frame_count(), 3);
  EXPECT_FALSE(m.missing(0, 0));
  EXPECT_TRUE(m.missing(0, 1));
  EXPECT_TRUE(m.missing(1, 0));
  EXPECT_FALSE(m.missing(1, 1));
  EXPECT_TRUE(m.missing(2, 1));
  EXPECT_EQ(m.xyz(2, 0), 1e-3);
  EXPECT_TRUE(m.xyz.allFinite());
  EXPECT_EQ(m.xyz(1, 0), 0.0);  // missing samples hold 0
  EXPECT_EQ(write_csv_motion_text(m).substr(0, 29), "time,A_x,A_y,A_z,B_x,B_y,B_z\n");
}

TEST(csv_motion, malformed_input_names_file_line_and_what_was_expected) {
  const std::vector<std::tuple<std::string, std::uint64_t, std::string>> cases = {
      {"", 1, "header line"},
      {"t,A_x,A_y,A_z\n0,1,2,3\n", 1, "'time'"},
      {"time,A_x,A_y\n", 1, "three fields per marker"},
      {"time,A_x,A_y,B_z\n", 1, "'A_z'"},
      {"time,A_x,A_q,A_z\n", 1, "<label>_y"},
      {"time,A_x,A_y,A_z\n0,1,2,3\n0.1,1,2\n", 3, "4 fields"},
      {"time,A_x,A_y,A_z\n0,1,2,3\n0.1,1,zwei,3\n", 3, "A_y"},
      {"time,A_x,A_y,A_z\n0,1,2,3\n,1,2,3\n", 3, "finite time"},
      {"time,A_x,A_y,A_z\n0,1,2,3\n", 3, "at least two rows"},
      {"time,A_x,A_y,A_z\n0,1,2,3\n0,1,2,3\n0,1,2,3\n", 4, "increasing times"},
  };
  for (const auto& [text, line, expected] : cases) {
    try {
      (void)read_csv_motion_text(text, "bad.csv");
      ADD_FAILURE() << "accepted: " << text;
    } catch (const ParseError& e) {
      EXPECT_EQ(e.file(), "bad.csv");
      EXPECT_EQ(e.line(), std::optional<std::uint64_t>(line)) << e.what();
      EXPECT_NE(e.detail().find(expected), std::string::npos) << e.what() << " | wanted: " << expected;
    }
  }
  // One row is enough with a fallback rate.
  EXPECT_EQ(read_csv_motion_text("time,A_x,A_y,A_z\n0,1,2,3\n", "one.csv", 50.0).rate_hz, 50.0);
  EXPECT_THROW((void)mopred::io::read_csv_motion("/nonexistent.csv"), ParseError);
}

TEST(csv_motion, writer_rejects_what_it_cannot_represent) {
  RawMotion m;
  m.labels = {"a,b"};
  m.rate_hz = 10;
  m.xyz.setZero(2, 3);
  m.missing.setConstant(2, 1, false);
  EXPECT_THROW((void)write_csv_motion_text(m), mopred::Error);
  m.labels = {"a"};
  m.rate_hz = 0;
  EXPECT_THROW((void)write_csv_motion_text(m), mopred::Error);
  m.rate_hz = 10;
  m.xyz.setZero(2, 6);
  EXPECT_THROW((void)write_csv_motion_text(m), mopred::Error);
}

}  // namespace
