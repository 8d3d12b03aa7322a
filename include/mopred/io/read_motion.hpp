#pragma once
/// @file read_motion.hpp
/// Format dispatch by file extension (case-insensitive): one table in src/io/read_motion.cpp maps
/// each extension to its reader and writer, so a new format is one line there.
///   read:  .c3d, .trc, .bvh, .amc (skeleton: the .asf beside it), .csv, .json (mopred's layouts)
///   write: .c3d, .trc, .csv, .json
#include <string>
#include <vector>

#include "mopred/error.hpp"
#include "mopred/motion/motion.hpp"
#include "mopred/motion/raw_motion.hpp"

namespace mopred::io {

/// A format or operation this build does not support (the message lists what it does).
class UnsupportedFormat : public Error {
 public:
  using Error::Error;
};

/// Lower-case extension with the dot (".trc"), "" if none.
[[nodiscard]] std::string motion_extension(const std::string& path);

/// Extensions that read_motion() accepts / write_motion() writes, e.g. {".c3d", ".trc"}.
[[nodiscard]] std::vector<std::string> readable_extensions();
[[nodiscard]] std::vector<std::string> writable_extensions();

/// Reads a motion file with the reader of its extension.
/// @throws UnsupportedFormat naming the file and the supported extensions; the reader's
///   ParseError for a file it cannot read.
[[nodiscard]] RawMotion read_motion(const std::string& path);

/// Writes a motion file with the writer of its extension.
/// @throws UnsupportedFormat (e.g. "BVH writing is not supported yet"), the writer's mopred::Error.
void write_motion(const RawMotion& motion, const std::string& path);

/// A clean Motion as a RawMotion (nothing missing, time f / rate) for the writers.
[[nodiscard]] RawMotion to_raw_motion(const Motion& motion, const std::string& source = {});

}  // namespace mopred::io
