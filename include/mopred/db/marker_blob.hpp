#pragma once
/// @file marker_blob.hpp
/// The marker data blob of a trial (table marker_data). Layout, all integers little-endian:
///
///   offset  size  field
///        0     4  magic "MPMD"
///        4     4  layout version, uint32 = 1
///        8     4  frames, uint32 (> 0)
///       12     4  markers, uint32 (> 0)
///       16     4  CRC-32 (IEEE 802.3, as zlib's crc32) of the payload bytes
///       20     4  reserved, 0
///       24     -  payload: frames x markers x 3 IEEE-754 float64, little-endian, in the order
///                 frame, marker, coordinate (x, y, z) -- i.e. Motion::data() column by column.
///
/// Total size 24 + 24 * frames * markers bytes. Every value must be finite (checked on encode
/// and on decode). See docs/database.md.
#include <cstdint>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "mopred/error.hpp"

namespace mopred::db {

inline constexpr std::uint32_t kMarkerBlobVersion = 1;
inline constexpr std::size_t kMarkerBlobHeaderBytes = 24;

/// A blob that does not decode: wrong size, magic, version, shape, checksum or a non-finite value.
class BlobError : public Error {
 public:
  using Error::Error;
};

/// CRC-32 (IEEE, reflected, polynomial 0xEDB88320), as zlib's crc32().
[[nodiscard]] std::uint32_t crc32(std::span<const std::uint8_t> bytes) noexcept;

/// Encodes 3 x (markers * frames) positions (Motion::data() layout).
/// @throws BlobError when markers <= 0, the column count is not a positive multiple of markers,
///   or a value is not finite.
[[nodiscard]] std::vector<std::uint8_t> encode_marker_blob(const Eigen::Matrix3Xd& data,
                                                           int markers);

struct DecodedMarkers {
  int frames = 0;
  int markers = 0;
  Eigen::Matrix3Xd data;  ///< 3 x (markers * frames)
};

/// Decodes a blob; throws BlobError naming what is wrong (checksum mismatch included).
[[nodiscard]] DecodedMarkers decode_marker_blob(std::span<const std::uint8_t> blob);

}  // namespace mopred::db
