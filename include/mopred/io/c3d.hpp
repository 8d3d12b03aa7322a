#pragma once
/// @file c3d.hpp
/// C3D (www.c3d.org) reader and writer. The reader handles the three processor types (Intel,
/// DEC/VAX, SGI/MIPS), integer and floating-point storage, POINT:SCALE, POINT:UNITS (mm, cm, dm,
/// m), labels continued in POINT:LABELS2, LABELS3, ..., invalid samples (residual < 0) and skips
/// the analog data. Coordinates are converted to metres and kept in the lab frame as stored (no
/// axis change; most labs store Z up). See docs/formats.md.
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "mopred/io/parse_error.hpp"
#include "mopred/motion/raw_motion.hpp"

namespace mopred::io {

/// Reads the 3D points of the C3D file at `path`.
/// @return labels (POINT:LABELS, LABELS2, ... trimmed; one per point of POINT:USED), rate_hz
///   (POINT:RATE), xyz in metres (frames x 3*points), missing (frames x points; residual < 0 or
///   a non-finite coordinate), source = path, source_units = POINT:UNITS as declared.
/// @throws ParseError (file, byte offset, what was expected) when the file cannot be opened or
///   is not a readable C3D file: bad header, parameter section, processor type, units, or fewer
///   frames in the file than the header promises.
[[nodiscard]] RawMotion read_c3d(const std::string& path);

/// Same as read_c3d() from the bytes of a C3D file in memory; touches no file system.
/// `name_for_errors` is used in error messages and as RawMotion::source.
/// @throws ParseError as read_c3d().
[[nodiscard]] RawMotion read_c3d_bytes(std::span<const std::uint8_t> bytes,
                                       const std::string& name_for_errors);

/// Writes `motion` as a C3D file at `path`: Intel processor type, floating-point storage
/// (POINT:SCALE -1), POINT:UNITS "mm", no analog channels, labels in POINT:LABELS (LABELS2, ...
/// beyond 255 points), frame counts beyond 65535 in TRIAL:ACTUAL_END_FIELD. Missing samples are
/// written as 0,0,0 with residual -1. read_c3d() of the output gives the same labels, rate and
/// missing mask, and coordinates equal up to float32 rounding (bit-identical for motions that
/// were themselves read from float C3D files in mm).
/// @throws mopred::Error when the motion cannot be represented (inconsistent shapes, rate not
///   positive and finite, a label empty, longer than 255 bytes, with leading/trailing blanks or
///   control characters, more than 32767 points) or the file cannot be written.
void write_c3d(const RawMotion& motion, const std::string& path);

/// Same as write_c3d() into a byte buffer (no file system access).
/// @throws mopred::Error as write_c3d().
[[nodiscard]] std::vector<std::uint8_t> write_c3d_bytes(const RawMotion& motion);

}  // namespace mopred::io
