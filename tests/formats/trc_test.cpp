// Tests of the TRC reader and writer (include/mopred/io/trc.hpp) on the real corpus in
// ${MOPRED_SHARED_DATA}/formats, against the C3D a TRC was exported from, and on generated
// motions.
#include "shared_data.hpp"
#include "mopred/io/trc.hpp"

#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "mopred/io/c3d.hpp"

namespace fs = std::filesystem;
using mopred::testing::file_text;
using mopred::ParseError;
using mopred::RawMotion;
using mopred::io::read_trc;
using mopred::io::read_trc_text;
using mopred::io::write_trc;
using mopred::io::write_trc_text;

namespace {

const fs::path kFormats = fs::path(MOPRED_SHARED_DATA) / "formats";

#define REQUIRE_DATA() MOPRED_REQUIRE_DIR(kFormats)

std::string trc(const std::string& rel) { return (kFormats / "trc" / rel).string(); }

void expect_clean(const RawMotion& m) {
  mopred::testing::expect_clean_raw(m);
  ASSERT_EQ(m.time_s.size(), static_cast<std::size_t>(m.xyz.rows()));
}

}  // namespace

// ---- OpenSim variants ----------------------------------------------------------------------

TEST(trc_read, ExampleFormat) {
  REQUIRE_DATA();
  const RawMotion m = read_trc(trc("exampleFormat.trc"));
  expect_clean(m);
  EXPECT_EQ(m.labels, (std::vector<std::string>{"marker1", "marker2", "marker3"}));
  EXPECT_EQ(m.frame_count(), 5);
  EXPECT_EQ(m.rate_hz, 100.0);
  EXPECT_EQ(m.source_units, "m");
  EXPECT_TRUE(m.missing(0, 0));   // blanks
  EXPECT_TRUE(m.missing(2, 1));   // Nan nan NAN
  EXPECT_EQ(m.missing.count(), 2);
  EXPECT_DOUBLE_EQ(m.xyz(1, 0), -0.273);
  EXPECT_DOUBLE_EQ(m.xyz(1, 1), 0.0745);
  EXPECT_DOUBLE_EQ(m.xyz(1, 2), -1.57);
  EXPECT_DOUBLE_EQ(m.time_s[0], 0.01);
  EXPECT_TRUE(m.warnings.empty());
}

TEST(trc_read, EFormatNumbers) {
  REQUIRE_DATA();
  const RawMotion m = read_trc(trc("dataWithEformat.trc"));
  expect_clean(m);
  EXPECT_EQ(m.frame_count(), 5);
  EXPECT_EQ(m.marker_count(), 14);
  EXPECT_DOUBLE_EQ(m.rate_hz, 119.88012);
  EXPECT_DOUBLE_EQ(m.xyz(0, 0), -2.73e-01);
  EXPECT_DOUBLE_EQ(m.xyz(0, 2), -1.57e+00);
  EXPECT_EQ(m.missing.count(), 0);
}

TEST(trc_read, NaNsOfDifferentCasesAndWithSpaces) {
  REQUIRE_DATA();
  const RawMotion a = read_trc(trc("dataWithNaNsOfDifferentCases.trc"));
  expect_clean(a);
  EXPECT_EQ(a.frame_count(), 5);
  EXPECT_EQ(a.marker_count(), 14);
  EXPECT_EQ(a.missing.count(), 5);
  EXPECT_NEAR(a.xyz(0, 0), 0.175798014, 1e-12);  // mm -> m
  const RawMotion b = read_trc(trc("dataWithNaNsWithSpaces.trc"));
  expect_clean(b);
  EXPECT_EQ(b.frame_count(), 427);
  EXPECT_EQ(b.marker_count(), 42);
  EXPECT_EQ(b.missing.count(), 22);
  EXPECT_TRUE(b.missing(0, 0));   // "       NaN"
  EXPECT_FALSE(b.missing(0, 1));
  EXPECT_NEAR(b.xyz(0, 3), 1.009526917, 1e-12);
}

TEST(trc_read, BlanksForMissingMarkers) {
  REQUIRE_DATA();
  const RawMotion m = read_trc(trc("dataWithBlanksForMissingMarkers.trc"));
  expect_clean(m);
  EXPECT_EQ(m.frame_count(), 464);
  EXPECT_EQ(m.marker_count(), 40);
  EXPECT_EQ(m.labels.front(), "LTH3");
  EXPECT_TRUE(m.missing.row(0).all());  // first rows hold only blanks
  EXPECT_FALSE(m.missing.all());
}

TEST(trc_read, CrlfLineEndingsAndStaticTrial) {
  REQUIRE_DATA();
  const RawMotion m = read_trc(trc("gait10dof18musc_walk_CRLF_line_ending.trc"));
  expect_clean(m);
  EXPECT_EQ(m.frame_count(), 10);
  EXPECT_EQ(m.marker_count(), 41);
  EXPECT_EQ(m.labels.front(), "R.ASIS");
  EXPECT_EQ(m.labels.back(), "Top.Head");
  EXPECT_EQ(m.rate_hz, 60.0);  // times printed as 0.017 steps do not overrule the header
  EXPECT_NEAR(m.xyz(0, 0), 0.617247620, 1e-12);
  const RawMotion s = read_trc(trc("subject01_static.trc"));
  expect_clean(s);
  EXPECT_EQ(s.frame_count(), 300);
  EXPECT_EQ(s.marker_count(), 49);
  EXPECT_EQ(s.missing.count(), 0);
}

TEST(trc_read, BtkFiles) {
  REQUIRE_DATA();
  struct C {
    const char* file;
    int frames, markers;
    double rate;
    bool warns;
  };
  for (const C& c : {C{"btk/Gait.trc", 487, 33, 100, true}, C{"btk/Knee.trc", 200, 71, 200, false},
                     C{"btk/UpperLimbStatic.trc", 146, 34, 100, true},
                     C{"btk/MOTEK/T.trc", 89, 41, 30, false},
                     C{"btk/MOTEK/ballet_reduced.trc", 100, 41, 30, false}}) {
    SCOPED_TRACE(c.file);
    const RawMotion m = read_trc(trc(c.file));
    expect_clean(m);
    EXPECT_EQ(m.frame_count(), c.frames);
    EXPECT_EQ(m.marker_count(), c.markers);
    EXPECT_EQ(m.rate_hz, c.rate);
    EXPECT_EQ(!m.warnings.empty(), c.warns);
  }
  // Labels are trimmed; inner blanks stay.
  const RawMotion k = read_trc(trc("btk/Knee.trc"));
  EXPECT_EQ(k.labels[0], "genou1_ NewMarker");
  EXPECT_EQ(k.labels[3], "genou1_NewMarker3");
}

TEST(trc_read, BtkGaitMatchesItsC3d) {
  REQUIRE_DATA();
  // btk/Gait.trc declares NumMarkers 66 but labels 33, the markers of btk-others/Gait.c3d.
  const RawMotion t = read_trc(trc("btk/Gait.trc"));
  const RawMotion c = mopred::io::read_c3d((kFormats / "c3d/btk-others/Gait.c3d").string());
  ASSERT_EQ(t.marker_count(), c.marker_count());
  ASSERT_EQ(t.frame_count(), c.frame_count());
  // Same markers in the same order, same axes, within a few mm (the TRC was gap-filled/filtered).
  int compared = 0;
  for (int f = 0; f < t.frame_count(); ++f) {
    for (int k = 0; k < t.marker_count(); ++k) {
      if (t.missing(f, k) || c.missing(f, k)) continue;
      EXPECT_LT((t.xyz.block(f, 3 * k, 1, 3) - c.xyz.block(f, 3 * k, 1, 3)).norm(), 0.02) << f << " " << k;
      ++compared;
    }
  }
  EXPECT_GT(compared, 5000);
}

// ---- walking2.c3d vs OpenSim's own TRC export of it -------------------------------------------

namespace {

// Half a unit in the 5th significant digit of v: the rounding of a "%.5g" print.
double half_ulp5(double v) {
  if (v == 0) return 0;
  return 0.5 * std::pow(10.0, std::floor(std::log10(std::abs(v))) - 4);
}

void compare_with_c3d(const std::string& c3d_file, const std::string& trc_file, int expect_rows) {
  const RawMotion c = mopred::io::read_c3d(c3d_file);
  const RawMotion t = read_trc(trc_file);
  expect_clean(t);
  ASSERT_EQ(t.frame_count(), expect_rows);
  // Header rate 250 Hz, but the time column steps by 0.04 s: every 10th C3D frame (plus the last).
  EXPECT_EQ(c.rate_hz, 250.0);
  EXPECT_NEAR(t.rate_hz, 25.0, 1e-9);
  ASSERT_FALSE(t.warnings.empty());
  EXPECT_NE(t.warnings[0].find("DataRate 250"), std::string::npos) << t.warnings[0];
  // Same labels (as a set; same order here), same units (mm) and identical axes.
  ASSERT_EQ(t.labels, c.labels);
  EXPECT_EQ(t.source_units, "mm");
  EXPECT_EQ(c.source_units, "mm");
  int compared = 0;
  for (int r = 0; r < t.frame_count(); ++r) {
    const double cf = t.time_s[static_cast<std::size_t>(r)] * c.rate_hz;
    const int f = static_cast<int>(std::lround(cf));
    ASSERT_NEAR(cf, f, 1e-6) << "TRC time " << t.time_s[static_cast<std::size_t>(r)] << " is not on a C3D frame";
    ASSERT_LT(f, c.frame_count());
    for (int k = 0; k < t.marker_count(); ++k) {
      ASSERT_EQ(t.missing(r, k), c.missing(f, k)) << t.labels[k] << " row " << r;
      if (t.missing(r, k)) continue;
      for (int a = 0; a < 3; ++a) {
        const double cm = c.xyz(f, 3 * k + a) * 1000, tm = t.xyz(r, 3 * k + a) * 1000;
        // The TRC prints 5 significant digits of the C3D's mm value: agreement to that rounding
        // (plus the float32 rounding of the C3D value, which can sit just across a half).
        EXPECT_LE(std::abs(cm - tm), half_ulp5(cm) + 1e-7 * std::abs(cm) + 1e-9)
            << t.labels[k] << " row " << r << " axis " << a << ": c3d " << cm << " trc " << tm;
      }
      ++compared;
    }
  }
  EXPECT_GT(compared, 1000);
}

}  // namespace

TEST(trc_read, Walking2AgreesWithItsC3dMarkerByMarker) {
  REQUIRE_DATA();
  compare_with_c3d((kFormats / "c3d/opensim/walking2.c3d").string(),
                   (kFormats / "c3d/opensim/std_walking2_markers.trc").string(), 126);
}

TEST(trc_read, Walking5AgreesWithItsC3dMarkerByMarker) {
  REQUIRE_DATA();
  compare_with_c3d((kFormats / "c3d/opensim/walking5.c3d").string(),
                   (kFormats / "c3d/opensim/std_walking5_markers.trc").string(), 112);
}

// ---- bad input -------------------------------------------------------------------------------

namespace {

ParseError parse_error_of(const std::string& text) {
  try {
    (void)read_trc_text(text, "t.trc");
  } catch (const ParseError& e) {
    return e;
  }
  ADD_FAILURE() << "expected ParseError for:\n" << text;
  return ParseError::whole_file("t.trc", "none");
}

const std::string kHead =
    "PathFileType\t4\t(X/Y/Z)\tt.trc\n"
    "DataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\tOrigDataRate\tOrigDataStartFrame\tOrigNumFrames\n"
    "100\t100\t2\t2\tmm\t100\t1\t2\n"
    "Frame#\tTime\tA\t\t\tB\t\t\n"
    "\t\tX1\tY1\tZ1\tX2\tY2\tZ2\n"
    "\n";

}  // namespace

TEST(trc_bad, EmptyAndTruncatedFiles) {
  REQUIRE_DATA();
  for (const char* f : {"Empty.trc", "Truncated.trc"}) {
    SCOPED_TRACE(f);
    const std::string path = (kFormats / "bad" / f).string();
    try {
      (void)read_trc(path);
      FAIL() << "expected ParseError";
    } catch (const ParseError& e) {
      EXPECT_EQ(e.file(), path);
      ASSERT_TRUE(e.line().has_value());
      EXPECT_EQ(*e.line(), std::string(f) == "Empty.trc" ? 1u : 3u) << e.what();
    }
  }
}

TEST(trc_bad, ErrorsNameTheLine) {
  EXPECT_EQ(*parse_error_of("hello\n").line(), 1u);
  EXPECT_EQ(*parse_error_of(kHead + "1\t0\t1\t2\tx3\t4\t5\t6\n2\t0.01\t1\t2\t3\t4\t5\t6\n").line(), 7u);
  EXPECT_EQ(*parse_error_of(kHead + "1\t0\t1\t2\t3\t4\t5\t6\n2\tabc\t1\t2\t3\t4\t5\t6\n").line(), 8u);
  const std::string bad_units = "PathFileType\t4\t(X/Y/Z)\tt.trc\nDataRate\tNumFrames\tNumMarkers\tUnits\n100\t0\t0\tfurlong\n";
  const ParseError e = parse_error_of(bad_units);
  EXPECT_EQ(*e.line(), 3u);
  EXPECT_NE(e.detail().find("furlong"), std::string::npos);
  EXPECT_EQ(*parse_error_of(kHead).line(), 7u);  // NumFrames 2, no rows
}

TEST(trc_bad, FewerRowsThanNumFramesWarns) {
  const RawMotion m = read_trc_text(kHead + "1\t0\t1\t2\t3\t4\t5\t6\n", "t.trc");
  EXPECT_EQ(m.frame_count(), 1);
  ASSERT_EQ(m.warnings.size(), 1u);
  EXPECT_NE(m.warnings[0].find("NumFrames is 2"), std::string::npos);
}

TEST(trc_bad, EveryTruncationIsReadOrRejectedWithLine) {
  REQUIRE_DATA();
  const std::string text = file_text(trc("dataWithNaNsOfDifferentCases.trc"));
  for (std::size_t n = 0; n <= text.size(); n += 7) {
    try {
      const RawMotion m = read_trc_text(std::string_view(text).substr(0, n), "cut.trc");
      expect_clean(m);
    } catch (const ParseError& e) {
      EXPECT_TRUE(e.line().has_value()) << e.what();
    }
  }
}

RC_GTEST_PROP(trc_bad, RandomTextIsReadOrRejected, (std::string tail)) {
  // Random rows behind a valid header, so the parser reaches the data.
  for (auto& c : tail) {
    if (*rc::gen::inRange(0, 4) == 0) c = *rc::gen::element('\t', '\n', '1', '.', 'e', '-', 'N');
  }
  try {
    const RawMotion m = read_trc_text(kHead + tail, "random.trc");
    RC_ASSERT(m.xyz.allFinite());
    RC_ASSERT(m.xyz.cols() == 3 * m.marker_count());
  } catch (const ParseError& e) {
    RC_ASSERT(e.line().has_value());
  }
}

// ---- writer ------------------------------------------------------------------------------------

TEST(trc_write, OpenSimLayout) {
  RawMotion m;
  m.labels = {"RASI", "L.Knee"};
  m.rate_hz = 100;
  m.xyz.resize(2, 6);
  m.xyz << 1, 2, 3, 4, 5, 6, 0.1, 0.2, 0.3, 0, 0, 0;
  m.missing.setConstant(2, 2, false);
  m.missing(1, 1) = true;
  const std::string text = write_trc_text(m, "/some/dir/out.trc");
  const std::string expected =
      "PathFileType\t4\t(X/Y/Z)\tout.trc\n"
      "DataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\tOrigDataRate\tOrigDataStartFrame\tOrigNumFrames\n"
      "100\t100\t2\t2\tmm\t100\t1\t2\n"
      "Frame#\tTime\tRASI\t\t\tL.Knee\t\t\n"
      "\t\tX1\tY1\tZ1\tX2\tY2\tZ2\n"
      "\n"
      "1\t0\t1000.000000\t2000.000000\t3000.000000\t4000.000000\t5000.000000\t6000.000000\n"
      "2\t0.01\t100.000000\t200.000000\t300.000000\tNaN\tNaN\tNaN\n";
  EXPECT_EQ(text, expected);
}

TEST(trc_write, RoundTripOfRealFiles) {
  REQUIRE_DATA();
  for (const std::string& f : {trc("dataWithNaNsWithSpaces.trc"), trc("exampleFormat.trc"),
                              (kFormats / "c3d/opensim/std_walking2_markers.trc").string()}) {
    SCOPED_TRACE(f);
    const RawMotion a = read_trc(f);
    const std::string path = (fs::temp_directory_path() / "mopred_trc_roundtrip.trc").string();
    write_trc(a, path);
    const RawMotion b = read_trc(path);
    fs::remove(path);
    EXPECT_EQ(a.labels, b.labels);
    EXPECT_EQ(a.missing, b.missing);
    EXPECT_EQ(a.time_s, b.time_s);
    EXPECT_EQ(a.rate_hz, b.rate_hz);
    EXPECT_LE((a.xyz - b.xyz).cwiseAbs().maxCoeff(), 1e-9);
  }
}

TEST(trc_write, C3dToTrcKeepsEverything) {
  REQUIRE_DATA();
  const RawMotion c = mopred::io::read_c3d((kFormats / "c3d/opensim/walking5.c3d").string());
  const RawMotion t = read_trc_text(write_trc_text(c, "walking5.trc"), "walking5.trc");
  EXPECT_EQ(t.labels, c.labels);
  EXPECT_EQ(t.missing, c.missing);
  EXPECT_EQ(t.rate_hz, c.rate_hz);
  EXPECT_LE((t.xyz - c.xyz).cwiseAbs().maxCoeff(), 1e-9);
}

TEST(trc_write, UnrepresentableMotionIsRejected) {
  RawMotion m;
  m.labels = {"a\tb"};
  m.rate_hz = 100;
  m.xyz.setZero(1, 3);
  m.missing.setConstant(1, 1, false);
  EXPECT_THROW((void)write_trc_text(m, "x.trc"), mopred::Error);
  m.labels = {" a"};
  EXPECT_THROW((void)write_trc_text(m, "x.trc"), mopred::Error);
  m.labels = {"a"};
  m.rate_hz = -1;
  EXPECT_THROW((void)write_trc_text(m, "x.trc"), mopred::Error);
  m.rate_hz = 100;
  EXPECT_THROW(write_trc(m, "/nonexistent/dir/x.trc"), mopred::Error);
}

namespace {

rc::Gen<RawMotion> gen_motion() {
  return rc::gen::exec([] {
    RawMotion m;
    const int markers = *rc::gen::inRange(0, 10);
    const int frames = *rc::gen::inRange(0, 30);
    for (int k = 0; k < markers; ++k) {
      std::string l = *rc::gen::container<std::string>(*rc::gen::inRange(1, 16),
                                                       rc::gen::inRange<char>('!', '~' + 1));
      if (*rc::gen::inRange(0, 3) == 0 && l.size() > 2) l[1] = ' ';
      m.labels.push_back(l);
    }
    m.rate_hz = *rc::gen::element(30.0, 60.0, 100.0, 119.88012, 250.0);
    m.xyz.setZero(frames, 3 * markers);
    m.missing.setConstant(frames, markers, false);
    for (int f = 0; f < frames; ++f) {
      for (int k = 0; k < markers; ++k) {
        if (*rc::gen::inRange(0, 5) == 0) {
          m.missing(f, k) = true;
          continue;
        }
        for (int c = 0; c < 3; ++c) m.xyz(f, 3 * k + c) = *rc::gen::inRange(-50000000, 50000000) * 1e-7;
      }
    }
    return m;
  });
}

}  // namespace

RC_GTEST_PROP(trc_write, RoundTripOfRandomMotion, ()) {
  const RawMotion m = *gen_motion();
  const RawMotion r = read_trc_text(write_trc_text(m, "random.trc"), "random.trc");
  RC_ASSERT(r.labels == m.labels);
  RC_ASSERT(r.missing == m.missing);
  RC_ASSERT(r.frame_count() == m.frame_count());
  RC_ASSERT(r.rate_hz == m.rate_hz);
  RC_ASSERT(r.warnings.empty());
  if (m.xyz.size() > 0) RC_ASSERT((r.xyz - m.xyz).cwiseAbs().maxCoeff() <= 1e-9);
}
