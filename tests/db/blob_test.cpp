#include "mopred/db/marker_blob.hpp"

#include <cstring>
#include <limits>
#include <string>

#include <gtest/gtest.h>

using namespace mopred::db;

namespace {
Eigen::Matrix3Xd sample(int frames, int markers) {
  Eigen::Matrix3Xd d(3, frames * markers);
  for (Eigen::Index c = 0; c < d.cols(); ++c)
    for (int r = 0; r < 3; ++r) d(r, c) = std::ldexp(1.0 + 0.1234567891234567 * static_cast<double>(c + r), -static_cast<int>(c % 7)) - 0.3;
  return d;
}
}  // namespace

TEST(db_blob, crc32_check_value) {
  const std::string s = "123456789";
  EXPECT_EQ(crc32({reinterpret_cast<const std::uint8_t*>(s.data()), s.size()}), 0xCBF43926U);
}

TEST(db_blob, layout_is_documented_header_then_little_endian_float64) {
  Eigen::Matrix3Xd d(3, 2);
  d << 1.0, 4.0, 2.0, 5.0, 3.0, 6.0;  // two markers, one frame: (1,2,3) and (4,5,6)
  const auto b = encode_marker_blob(d, 2);
  ASSERT_EQ(b.size(), kMarkerBlobHeaderBytes + 2 * 3 * 8);
  EXPECT_EQ(std::memcmp(b.data(), "MPMD", 4), 0);
  EXPECT_EQ(b[4], 1);   // layout version
  EXPECT_EQ(b[8], 1);   // frames
  EXPECT_EQ(b[12], 2);  // markers
  // payload[1] = y of marker 0 = 2.0 = 0x4000000000000000, little-endian
  const std::uint8_t* y0 = b.data() + kMarkerBlobHeaderBytes + 8;
  for (int i = 0; i < 7; ++i) EXPECT_EQ(y0[i], 0);
  EXPECT_EQ(y0[7], 0x40);
  const auto crc = crc32({b.data() + kMarkerBlobHeaderBytes, b.size() - kMarkerBlobHeaderBytes});
  EXPECT_EQ(b[16] | (b[17] << 8) | (b[18] << 16) | (static_cast<std::uint32_t>(b[19]) << 24), crc);
}

TEST(db_blob, round_trip_is_bit_exact) {
  const Eigen::Matrix3Xd d = sample(37, 3);
  const auto b = encode_marker_blob(d, 3);
  const DecodedMarkers m = decode_marker_blob(b);
  EXPECT_EQ(m.frames, 37);
  EXPECT_EQ(m.markers, 3);
  ASSERT_EQ(m.data.cols(), d.cols());
  EXPECT_EQ(std::memcmp(m.data.data(), d.data(), sizeof(double) * static_cast<std::size_t>(d.size())), 0);
}

TEST(db_blob, checksum_mismatch_is_detected) {
  auto b = encode_marker_blob(sample(5, 3), 3);
  b[kMarkerBlobHeaderBytes + 17] ^= 0x01;  // one flipped bit in the payload
  try {
    (void)decode_marker_blob(b);
    FAIL() << "a corrupted blob decoded";
  } catch (const BlobError& e) {
    EXPECT_NE(std::string(e.what()).find("checksum mismatch"), std::string::npos) << e.what();
  }
}

TEST(db_blob, bad_header_size_and_shape_are_rejected) {
  const auto good = encode_marker_blob(sample(4, 2), 2);
  auto magic = good;
  magic[0] = 'X';
  EXPECT_THROW((void)decode_marker_blob(magic), BlobError);
  auto version = good;
  version[4] = 9;
  EXPECT_THROW((void)decode_marker_blob(version), BlobError);
  auto shorter = good;
  shorter.pop_back();
  EXPECT_THROW((void)decode_marker_blob(shorter), BlobError);
  EXPECT_THROW((void)decode_marker_blob(std::span<const std::uint8_t>(good.data(), 10)), BlobError);
  auto shape = good;
  shape[8] = 5;  // 5 frames promised, 4 held
  EXPECT_THROW((void)decode_marker_blob(shape), BlobError);
}

TEST(db_blob, non_finite_values_are_refused_on_encode) {
  Eigen::Matrix3Xd d = sample(3, 3);
  d(1, 4) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW((void)encode_marker_blob(d, 3), BlobError);
  d(1, 4) = std::numeric_limits<double>::infinity();
  EXPECT_THROW((void)encode_marker_blob(d, 3), BlobError);
  EXPECT_THROW((void)encode_marker_blob(sample(3, 3), 2), BlobError);  // 9 columns, 2 markers
  EXPECT_THROW((void)encode_marker_blob(sample(3, 3), 0), BlobError);
}
