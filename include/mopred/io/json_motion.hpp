#pragma once
/// @file json_motion.hpp
/// mopred's JSON motion document (docs/skeletal-formats.md):
///   {"format":"mopred-motion","format_version":1,"rate_hz":<Hz>,"labels":["a",...],
///    "frames":[[[x,y,z] or null, ... one per label], ... one per frame]}
/// Coordinates in metres in mopred's frame (Z up); null marks a missing marker.
#include <string>
#include <string_view>

#include "mopred/io/parse_error.hpp"
#include "mopred/motion/raw_motion.hpp"

namespace mopred::io {

/// The document of `motion` as JSON text: one frame per line, numbers in the shortest form that
/// reads back to the same double.
/// @throws mopred::Error when the shapes are inconsistent, rate_hz is not positive and finite or
///   a coordinate of a non-missing sample is not finite.
[[nodiscard]] std::string write_json_motion_text(const RawMotion& motion);

/// Writes write_json_motion_text(motion) to `path`.
/// @throws mopred::Error as write_json_motion_text() or when the file cannot be written.
void write_json_motion(const RawMotion& motion, const std::string& path);

/// Reads a JSON motion document from text (the round trip of write_json_motion_text(): identical
/// labels, rate, coordinates and missing mask). `name_for_errors` names it in errors and becomes
/// RawMotion::source; source_units is "m"; time_s is empty.
/// @throws ParseError with the 1-based line for malformed JSON, or with the offending member
///   (e.g. "frames[3][1]: expected [x, y, z] or null") for a document of the wrong shape: format
///   not "mopred-motion", format_version not 1, rate_hz not a positive number, labels not an array
///   of strings, a frame not an array of one entry per label, a coordinate not a finite number.
[[nodiscard]] RawMotion read_json_motion_text(std::string_view text, const std::string& name_for_errors);

/// Reads the JSON motion document at `path`.
/// @throws ParseError as read_json_motion_text(), or when the file cannot be opened.
[[nodiscard]] RawMotion read_json_motion(const std::string& path);

}  // namespace mopred::io
