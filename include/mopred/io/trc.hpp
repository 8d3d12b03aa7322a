#pragma once
/// @file trc.hpp
/// OpenSim / Motion Analysis TRC (tab-separated marker trajectories) reader and writer. The
/// reader accepts plain and E-format numbers, NaN in any case and with surrounding spaces, blank
/// fields for missing markers, CRLF or LF line endings and label lines with irregular tab
/// padding. Coordinates are converted to metres from the Units field (mm, cm, dm, m) and kept in
/// the axes as stored. See docs/formats.md.
#include <string>
#include <string_view>

#include "mopred/io/parse_error.hpp"
#include "mopred/motion/raw_motion.hpp"

namespace mopred::io {

/// Reads the TRC file at `path`.
/// @return labels (one per marker, trimmed), rate_hz (the header DataRate, or the rate of the time
///   column when the two disagree by more than 1 %; a warning says so), xyz in metres
///   (frames x 3*markers), missing (frames x markers; a blank or NaN coordinate), time_s (the
///   Time column, seconds), source = path, source_units = Units as declared.
/// @throws ParseError (file, 1-based line, what was expected) when the file cannot be opened, the
///   header is incomplete, a number does not parse, a row has more values than markers, or the
///   file holds fewer rows than NumFrames promises.
[[nodiscard]] RawMotion read_trc(const std::string& path);

/// Same as read_trc() from the text of a TRC file in memory; touches no file system.
/// `name_for_errors` is used in error messages and as RawMotion::source.
/// @throws ParseError as read_trc().
[[nodiscard]] RawMotion read_trc_text(std::string_view text, const std::string& name_for_errors);

/// Writes `motion` as a TRC file at `path` in the layout of OpenSim's own examples (PathFileType
/// line, the DataRate ... OrigNumFrames header, Frame#/Time/label line, X1 Y1 Z1 ... line, a blank
/// line, then one tab-separated row per frame), Units "mm", coordinates with 6 decimals (1 nm),
/// missing samples as NaN. Times are motion.time_s when it has one entry per frame, else f/rate.
/// read_trc() of the output gives the same labels, rate, missing mask and coordinates within
/// 1e-9 m.
/// @throws mopred::Error when the motion cannot be represented (inconsistent shapes, rate not
///   positive and finite, a label empty, with tabs, line breaks or leading/trailing blanks) or
///   the file cannot be written.
void write_trc(const RawMotion& motion, const std::string& path);

/// Same as write_trc() into a string; `file_name` goes into the PathFileType line.
/// @throws mopred::Error as write_trc().
[[nodiscard]] std::string write_trc_text(const RawMotion& motion, const std::string& file_name);

}  // namespace mopred::io
