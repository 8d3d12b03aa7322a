// Tests of the C3D reader and writer (include/mopred/io/c3d.hpp) on the real corpus in
// ${MOPRED_SHARED_DATA}/formats and on generated motions.
#include "shared_data.hpp"
#include "mopred/io/c3d.hpp"

#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using mopred::testing::file_bytes;
using mopred::ParseError;
using mopred::RawMotion;
using mopred::io::read_c3d;
using mopred::io::read_c3d_bytes;
using mopred::io::write_c3d;
using mopred::io::write_c3d_bytes;

namespace {

const fs::path kFormats = fs::path(MOPRED_SHARED_DATA) / "formats";

#define REQUIRE_DATA() MOPRED_REQUIRE_DIR(kFormats)

std::string c3d(const std::string& rel) { return (kFormats / "c3d" / rel).string(); }

void expect_clean(const RawMotion& m) {
  mopred::testing::expect_clean_raw(m);
}

// Every present coordinate within `bound_m` of the origin (plausible lab coordinates).
void expect_plausible(const RawMotion& m, double bound_m = 10.0) {
  double worst = 0;
  for (Eigen::Index f = 0; f < m.xyz.rows(); ++f) {
    for (Eigen::Index k = 0; k < m.missing.cols(); ++k) {
      if (!m.missing(f, k)) worst = std::max(worst, m.xyz.block(f, 3 * k, 1, 3).cwiseAbs().maxCoeff());
    }
  }
  EXPECT_LT(worst, bound_m) << m.source;
  EXPECT_GT(worst, 0.01) << m.source << ": all coordinates near 0";
}

// Same labels and missing mask; coordinates within `tol` metres.
void expect_same_motion(const RawMotion& a, const RawMotion& b, double tol) {
  ASSERT_EQ(a.labels, b.labels) << a.source << " vs " << b.source;
  ASSERT_EQ(a.frame_count(), b.frame_count());
  ASSERT_EQ(a.missing, b.missing) << a.source << " vs " << b.source;
  EXPECT_DOUBLE_EQ(a.rate_hz, b.rate_hz);
  const double diff = (a.xyz - b.xyz).cwiseAbs().maxCoeff();
  EXPECT_LE(diff, tol) << a.source << " vs " << b.source;
}

}  // namespace

// ---- the same trial in six encodings ---------------------------------------------------------

TEST(c3d_read, Sample01SixEncodingsAgree) {
  REQUIRE_DATA();
  const RawMotion ref = read_c3d(c3d("c3dorg-sample01/Eb015pi.c3d"));
  expect_clean(ref);
  EXPECT_EQ(ref.frame_count(), 450);
  EXPECT_EQ(ref.marker_count(), 26);
  EXPECT_EQ(ref.rate_hz, 50.0);
  EXPECT_EQ(ref.labels.front(), "RFT1");
  EXPECT_EQ(ref.source_units, "mm");
  expect_plausible(ref);
  // POINT:SCALE 0.0833 mm: integer and real storage agree to one integer step.
  const double step_m = 0.0833333358168602e-3 * 1.0001;
  for (const char* f : {"Eb015pr.c3d", "Eb015si.c3d", "Eb015sr.c3d", "Eb015vi.c3d", "Eb015vr.c3d"}) {
    SCOPED_TRACE(f);
    const RawMotion m = read_c3d(c3d(std::string("c3dorg-sample01/") + f));
    expect_clean(m);
    expect_same_motion(ref, m, step_m);
  }
  // Integer files of the three processors decode bit-identically.
  EXPECT_EQ(ref.xyz, read_c3d(c3d("c3dorg-sample01/Eb015si.c3d")).xyz);
  EXPECT_EQ(ref.xyz, read_c3d(c3d("c3dorg-sample01/Eb015vi.c3d")).xyz);
}

TEST(c3d_read, Sample02SixEncodingsAgree) {
  REQUIRE_DATA();
  const RawMotion ref = read_c3d(c3d("c3dorg-sample02/pc_int.c3d"));
  expect_clean(ref);
  EXPECT_EQ(ref.frame_count(), 89);
  EXPECT_EQ(ref.marker_count(), 36);
  expect_plausible(ref);
  // The integer files were converted separately: a few samples differ by one integer step.
  const double step_m = 0.28118187189102173e-3 * 1.0001;
  for (const char* f : {"pc_real.c3d", "sgi_int.c3d", "sgi_real.c3d", "DEC_INT.C3D", "Dec_real.c3d"}) {
    SCOPED_TRACE(f);
    const RawMotion m = read_c3d(c3d(std::string("c3dorg-sample02/") + f));
    expect_clean(m);
    expect_same_motion(ref, m, step_m);
  }
}

TEST(c3d_read, SgiLabelsWithByteSwappedOffsetAreRecovered) {
  REQUIRE_DATA();
  // The POINT:LABELS record of the SGI files has its offset field in little-endian order.
  const RawMotion m = read_c3d(c3d("c3dorg-sample02/sgi_int.c3d"));
  EXPECT_EQ(m.labels, read_c3d(c3d("c3dorg-sample02/pc_int.c3d")).labels);
  ASSERT_FALSE(m.warnings.empty());
  EXPECT_NE(m.warnings.front().find("invalid offset"), std::string::npos) << m.warnings.front();
}

TEST(c3d_read, Sample08ParameterSectionVariantsAgree) {
  REQUIRE_DATA();
  const RawMotion ref = read_c3d(c3d("c3dorg-sample01/Eb015pi.c3d"));
  for (const char* f : {"TESTAPI.c3d", "TESTBPI.c3d", "TESTCPI.c3d", "TESTDPI.c3d"}) {
    SCOPED_TRACE(f);
    const RawMotion m = read_c3d(c3d(std::string("c3dorg-sample08/") + f));
    expect_clean(m);
    expect_same_motion(ref, m, 0.0);
  }
}

TEST(c3d_read, IntegerAndFloatPairAgree) {
  REQUIRE_DATA();
  const RawMotion i = read_c3d(c3d("btk-others/ADemo1_rewrite_c3d_pc_integer.c3d"));
  const RawMotion f = read_c3d(c3d("btk-others/ADemo1_rewrite_c3d_pc_float.c3d"));
  expect_clean(i);
  EXPECT_EQ(i.frame_count(), 512);
  EXPECT_EQ(i.marker_count(), 24);
  expect_same_motion(i, f, 0.1e-3);
}

// ---- vendor and other files --------------------------------------------------------------------

struct Expect {
  const char* file;
  int frames;
  int markers;
  double rate;
  const char* first_label;
};

TEST(c3d_read, VendorAndOtherFilesRead) {
  REQUIRE_DATA();
  const Expect cases[] = {
      {"ezc3d-vendors/Vicon.c3d", 580, 51, 100, "boite:gauche_ext"},
      {"ezc3d-vendors/Qualisys.c3d", 340, 55, 200, "L_IAS"},
      {"ezc3d-vendors/BTS.c3d", 675, 22, 100, "c7"},
      {"ezc3d-vendors/Optotrak.c3d", 29, 54, 30, "Marker_1"},  // file cut to 29 of 1149 frames
      {"btk-others/Gait.c3d", 487, 33, 100, "RSHO"},
      {"btk-others/Analysis.c3d", 101, 24, 100, "LPelvisAngles"},
      {"btk-others/MyCube.c3d", 1, 14, 50, "PBLeiden01_1"},
      {"btk-others/mocap36.c3d", 1380, 36, 100, "Skeleton_Hip2"},
      {"btk-others/shd01.c3d", 237, 27, 250, "AbcdeFghijk:RASI"},
      {"btk-others/parameterOverflow.c3d", 101, 142, 100, "LFHD"},
      {"c3dorg-sample04/sub_labels.c3d", 333, 114, 60, "Matt:C7"},
      {"c3dorg-sample13/Dance.c3d", 499, 40, 65.0533447265625, "Channel101"},
      {"c3dorg-sample13/golfswing.c3d", 514, 29, 107.5268783569336, "Channel103"},
      {"opensim/walking2.c3d", 1249, 44, 250, "RTH1"},
      {"opensim/walking5.c3d", 1103, 40, 250, "LTH3"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.file);
    const RawMotion m = read_c3d(c3d(c.file));
    expect_clean(m);
    EXPECT_EQ(m.frame_count(), c.frames);
    EXPECT_EQ(m.marker_count(), c.markers);
    EXPECT_DOUBLE_EQ(m.rate_hz, c.rate);
    ASSERT_FALSE(m.labels.empty());
    EXPECT_EQ(m.labels.front(), c.first_label);
    EXPECT_EQ(m.source, c3d(c.file));
    expect_plausible(m);
  }
}

TEST(c3d_read, TruncatedVendorFileReadsCompleteFramesWithWarning) {
  REQUIRE_DATA();
  const RawMotion m = read_c3d(c3d("ezc3d-vendors/Optotrak.c3d"));
  ASSERT_EQ(m.warnings.size(), 1u);
  EXPECT_NE(m.warnings[0].find("1149 frames"), std::string::npos) << m.warnings[0];
}

TEST(c3d_read, MissingSamplesFlagged) {
  REQUIRE_DATA();
  // walking2: frame 0 of RTH1 has residual -1.
  const RawMotion m = read_c3d(c3d("opensim/walking2.c3d"));
  EXPECT_TRUE(m.missing(0, 0));
  EXPECT_GT(m.missing.count(), 0);
  EXPECT_LT(m.missing.count(), m.missing.size());
}

// ---- bad files -------------------------------------------------------------------------------

TEST(c3d_bad, EmptyFileIsRejectedAtByteZero) {
  REQUIRE_DATA();
  try {
    (void)read_c3d((kFormats / "bad/Empty.c3d").string());
    FAIL() << "expected ParseError";
  } catch (const ParseError& e) {
    EXPECT_EQ(e.file(), (kFormats / "bad/Empty.c3d").string());
    ASSERT_TRUE(e.byte_offset().has_value());
    EXPECT_EQ(*e.byte_offset(), 0u);
    EXPECT_NE(std::string(e.what()).find("512-byte C3D header"), std::string::npos) << e.what();
  }
}

TEST(c3d_bad, BadParameterOffsetIsReadable) {
  REQUIRE_DATA();
  // Its LABELS record's offset skips the description byte and ANALOG:UNITS declares more data
  // than its record holds; following the offsets still gives every POINT parameter.
  const RawMotion m = read_c3d((kFormats / "bad/badParameterOffset.c3d").string());
  expect_clean(m);
  EXPECT_EQ(m.frame_count(), 111);
  EXPECT_EQ(m.marker_count(), 41);
  EXPECT_EQ(m.labels[0], "Point    1");
  expect_plausible(m);
}

TEST(c3d_bad, BadParameterSectionIsReadableWithWarning) {
  REQUIRE_DATA();
  // The EVENT group's last records overlap the data section; the POINT parameters come before.
  const RawMotion m = read_c3d((kFormats / "bad/bad_parameter_section.c3d").string());
  expect_clean(m);
  EXPECT_EQ(m.frame_count(), 332);
  EXPECT_EQ(m.marker_count(), 45);
  EXPECT_EQ(m.rate_hz, 120.0);
  ASSERT_FALSE(m.warnings.empty());
  EXPECT_NE(m.warnings[0].find("5632"), std::string::npos) << m.warnings[0];
  expect_plausible(m);
}

TEST(c3d_bad, EzNotWorking2IsReadable) {
  REQUIRE_DATA();
  // DEC, first frame 0, POINT:DATA_START 0 and a block count running into the data: the header's
  // data start (block 5) and the file size (exactly 670 frames) agree.
  const RawMotion m = read_c3d((kFormats / "bad/ezc3d_read_NOTworking2.c3d").string());
  expect_clean(m);
  EXPECT_EQ(m.frame_count(), 670);
  EXPECT_EQ(m.marker_count(), 23);
  EXPECT_EQ(m.rate_hz, 25.0);
  expect_plausible(m);
}

TEST(c3d_bad, MissingFileIsParseErrorWithoutPosition) {
  try {
    (void)read_c3d("/nonexistent/dir/x.c3d");
    FAIL() << "expected ParseError";
  } catch (const ParseError& e) {
    EXPECT_FALSE(e.byte_offset().has_value());
    EXPECT_EQ(e.file(), "/nonexistent/dir/x.c3d");
  }
}

TEST(c3d_bad, EveryTruncationIsReadOrRejectedWithPosition) {
  REQUIRE_DATA();
  for (const char* f : {"c3dorg-sample01/Eb015vr.c3d", "c3dorg-sample01/Eb015si.c3d",
                        "btk-others/parameterOverflow.c3d", "ezc3d-vendors/Vicon.c3d"}) {
    SCOPED_TRACE(f);
    const auto bytes = file_bytes(c3d(f));
    const RawMotion full = read_c3d_bytes(bytes, f);
    std::vector<std::size_t> lengths;
    for (std::size_t n = 0; n < std::min<std::size_t>(bytes.size(), 30000); n += 97) lengths.push_back(n);
    for (std::size_t n = 30000; n < bytes.size(); n += bytes.size() / 50) lengths.push_back(n);
    for (const std::size_t n : lengths) {
      const std::vector<std::uint8_t> cut(bytes.begin(), bytes.begin() + static_cast<std::ptrdiff_t>(n));
      try {
        const RawMotion m = read_c3d_bytes(cut, "cut.c3d");
        expect_clean(m);
        EXPECT_LE(m.frame_count(), full.frame_count());
        if (m.frame_count() < full.frame_count()) {
          EXPECT_FALSE(m.warnings.empty()) << n;
          // The frames that are there are exactly the full file's.
          EXPECT_EQ(m.xyz, full.xyz.topRows(m.frame_count())) << n;
        }
      } catch (const ParseError& e) {
        EXPECT_EQ(e.file(), "cut.c3d");
        ASSERT_TRUE(e.byte_offset().has_value()) << e.what();
        EXPECT_LE(*e.byte_offset(), n) << e.what();
      }
    }
  }
}

RC_GTEST_PROP(c3d_bad, RandomBytesAreReadOrRejected, (std::vector<std::uint8_t> bytes)) {
  // Random data behind a plausible start, so the parser goes past the first checks.
  std::vector<std::uint8_t> file(1024 + bytes.size(), 0);
  file[0] = 2;
  file[1] = 0x50;
  file[512 + 3] = *rc::gen::element<std::uint8_t>(84, 85, 86);
  for (std::size_t i = 0; i < bytes.size(); ++i) {
    const std::size_t pos = (i < 24) ? 2 + i : 516 + (i - 24);
    if (pos < file.size()) file[pos] = bytes[i];
  }
  try {
    const RawMotion m = read_c3d_bytes(file, "random.c3d");
    RC_ASSERT(m.xyz.allFinite());
    RC_ASSERT(m.xyz.cols() == 3 * m.marker_count());
  } catch (const ParseError& e) {
    RC_ASSERT(e.byte_offset().has_value());
  }
}

// ---- writer ------------------------------------------------------------------------------------

namespace {

RawMotion small_motion() {
  RawMotion m;
  m.labels = {"A", "B.2", "long label with spaces"};
  m.rate_hz = 120;
  m.xyz.setZero(4, 9);
  m.missing.setConstant(4, 3, false);
  for (int f = 0; f < 4; ++f) {
    for (int c = 0; c < 9; ++c) m.xyz(f, c) = 0.001 * (f + 1) * (c - 4) + 0.5;
  }
  m.missing(2, 1) = true;
  m.xyz.block(2, 3, 1, 3).setZero();
  return m;
}

std::string temp_path(const std::string& name) {
  return (fs::temp_directory_path() / ("mopred_c3d_test_" + name)).string();
}

}  // namespace

TEST(c3d_write, RoundTripOfSmallMotion) {
  const RawMotion m = small_motion();
  const std::string path = temp_path("small.c3d");
  write_c3d(m, path);
  const RawMotion r = read_c3d(path);
  fs::remove(path);
  expect_clean(r);
  EXPECT_TRUE(r.warnings.empty()) << r.warnings.front();
  EXPECT_EQ(r.source_units, "mm");
  expect_same_motion(m, r, 1e-9);
}

TEST(c3d_write, FloatFileRewritesBitIdentically) {
  REQUIRE_DATA();
  for (const char* f : {"c3dorg-sample01/Eb015pr.c3d", "opensim/walking2.c3d", "c3dorg-sample02/Dec_real.c3d"}) {
    SCOPED_TRACE(f);
    const RawMotion a = read_c3d(c3d(f));
    const RawMotion b = read_c3d_bytes(write_c3d_bytes(a), "rewritten.c3d");
    ASSERT_EQ(a.labels, b.labels);
    ASSERT_EQ(a.missing, b.missing);
    EXPECT_EQ(a.xyz, b.xyz);
    EXPECT_EQ(a.rate_hz, b.rate_hz);
  }
}

TEST(c3d_write, ManyMarkersUseLabels2) {
  RawMotion m;
  for (int i = 0; i < 300; ++i) m.labels.push_back("M" + std::to_string(i));
  m.rate_hz = 100;
  m.xyz.setConstant(2, 900, 0.25);
  m.missing.setConstant(2, 300, false);
  const RawMotion r = read_c3d_bytes(write_c3d_bytes(m), "many.c3d");
  EXPECT_EQ(r.labels, m.labels);
  expect_same_motion(m, r, 0.0);
}

TEST(c3d_write, MoreThan65535FramesUseTrialActualEndField) {
  RawMotion m;
  m.labels = {"P"};
  m.rate_hz = 1000;
  const int n = 70001;
  m.xyz.resize(n, 3);
  m.missing.setConstant(n, 1, false);
  for (int f = 0; f < n; ++f) m.xyz.row(f) << f * 1e-5, 1.0, -2.0;
  auto bytes = write_c3d_bytes(m);
  const RawMotion r = read_c3d_bytes(bytes, "long.c3d");
  EXPECT_EQ(r.frame_count(), n);
  expect_same_motion(m, r, 1e-6);
  // Without the TRIAL group the count comes from the file size (header saturated at 65535).
  const std::string trial = "TRIAL";
  auto it = std::search(bytes.begin() + 512, bytes.begin() + 1024, trial.begin(), trial.end());
  ASSERT_NE(it, bytes.begin() + 1024);
  *it = 'X';
  const RawMotion s = read_c3d_bytes(bytes, "long_notrial.c3d");
  EXPECT_EQ(s.frame_count(), n);
  EXPECT_FALSE(s.warnings.empty());
}

TEST(c3d_write, UnrepresentableMotionIsRejected) {
  RawMotion m = small_motion();
  m.labels[0] = "";
  EXPECT_THROW((void)write_c3d_bytes(m), mopred::Error);
  m = small_motion();
  m.labels[1] = "trailing ";
  EXPECT_THROW((void)write_c3d_bytes(m), mopred::Error);
  m = small_motion();
  m.rate_hz = 0;
  EXPECT_THROW((void)write_c3d_bytes(m), mopred::Error);
  m = small_motion();
  m.missing.resize(1, 1);
  EXPECT_THROW((void)write_c3d_bytes(m), mopred::Error);
  EXPECT_THROW(write_c3d(small_motion(), "/nonexistent/dir/x.c3d"), mopred::Error);
}

namespace {

// A random RawMotion: labels of printable characters (no edge blanks), values in +-5 m.
rc::Gen<RawMotion> gen_motion() {
  return rc::gen::exec([] {
    RawMotion m;
    const int markers = *rc::gen::inRange(0, 12);
    const int frames = *rc::gen::inRange(0, 40);
    for (int k = 0; k < markers; ++k) {
      std::string l = *rc::gen::container<std::string>(
          *rc::gen::inRange(1, 20), rc::gen::inRange<char>('!', '~' + 1));
      if (*rc::gen::inRange(0, 3) == 0 && l.size() > 2) l[1] = ' ';
      m.labels.push_back(l);
    }
    m.rate_hz = *rc::gen::element(25.0, 60.0, 100.0, 119.88, 250.0, 1000.0);
    m.xyz.setZero(frames, 3 * markers);
    m.missing.setConstant(frames, markers, false);
    for (int f = 0; f < frames; ++f) {
      for (int k = 0; k < markers; ++k) {
        if (*rc::gen::inRange(0, 5) == 0) {
          m.missing(f, k) = true;
          continue;
        }
        for (int c = 0; c < 3; ++c) m.xyz(f, 3 * k + c) = *rc::gen::inRange(-5000000, 5000000) * 1e-6;
      }
    }
    return m;
  });
}

}  // namespace

RC_GTEST_PROP(c3d_write, RoundTripOfRandomMotion, ()) {
  const RawMotion m = *gen_motion();
  const RawMotion r = read_c3d_bytes(write_c3d_bytes(m), "random.c3d");
  RC_ASSERT(r.labels == m.labels);
  RC_ASSERT(r.missing == m.missing);
  RC_ASSERT(r.frame_count() == m.frame_count());
  RC_ASSERT(r.rate_hz == static_cast<double>(static_cast<float>(m.rate_hz)));
  // float32 in mm: relative 2^-24 (6e-8) of |x| <= 5 m, i.e. <= 0.3 micrometre.
  if (m.xyz.size() > 0) RC_ASSERT((r.xyz - m.xyz).cwiseAbs().maxCoeff() <= 5.0 * 6e-8 + 1e-12);
  // A second round trip is bit-identical.
  const RawMotion r2 = read_c3d_bytes(write_c3d_bytes(r), "random2.c3d");
  RC_ASSERT(r2.xyz == r.xyz);
}
