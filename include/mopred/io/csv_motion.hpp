#pragma once
/// @file csv_motion.hpp
/// mopred's CSV motion layout (docs/skeletal-formats.md): one header line
///   time,<label>_x,<label>_y,<label>_z,<label2>_x,...
/// then one line per frame: the time in seconds, then x,y,z of every marker in metres (mopred's
/// frame, Z up). An empty field or NaN (any case) marks a missing coordinate; a marker is missing
/// in a frame when any of its three coordinates is. Comma separated, no quoting, LF or CRLF.
#include <string>
#include <string_view>

#include "mopred/io/parse_error.hpp"
#include "mopred/motion/raw_motion.hpp"

namespace mopred::io {

/// Reads the CSV motion file at `path`.
/// @param fallback_rate_hz  rate used when the time column cannot give one (fewer than two
///   rows); 0 means none, and such a file is then rejected.
/// @return labels (from the header, the _x/_y/_z suffix removed), rate_hz = 1 / median time step,
///   xyz in metres (frames x 3 * markers), missing (frames x markers), time_s (the time column),
///   source = path, source_units "m".
/// @throws ParseError (file, 1-based line, what was expected) when the file cannot be opened, the
///   header is not time followed by label_x,label_y,label_z triples, a row has a different number
///   of fields than the header, a field is not a number, blank or NaN, a time is blank or not
///   finite, the times do not increase (median step not positive), or no rate can be found.
[[nodiscard]] RawMotion read_csv_motion(const std::string& path, double fallback_rate_hz = 0.0);

/// Same as read_csv_motion() from text in memory; touches no file system. `name_for_errors` is
/// used in error messages and as RawMotion::source.
/// @throws ParseError as read_csv_motion().
[[nodiscard]] RawMotion read_csv_motion_text(std::string_view text, const std::string& name_for_errors,
                                             double fallback_rate_hz = 0.0);

/// Writes `motion` as CSV text in the layout above: coordinates in the shortest form that reads
/// back to the same double (so read_csv_motion_text() of the output gives identical labels,
/// coordinates and missing mask), missing markers as three empty fields, times from
/// motion.time_s when it has one entry per frame, else f / rate_hz.
/// @throws mopred::Error when the shapes are inconsistent, rate_hz is not positive and finite, a
///   time is not finite, or a label is empty or holds a comma, quote, line break or control
///   character.
[[nodiscard]] std::string write_csv_motion_text(const RawMotion& motion);

/// Writes write_csv_motion_text(motion) to `path`.
/// @throws mopred::Error as write_csv_motion_text() or when the file cannot be written.
void write_csv_motion(const RawMotion& motion, const std::string& path);

}  // namespace mopred::io
