#pragma once
/// @file linkage_json.hpp
/// Linkage files (format "mopred-linkage", format_version 1; documented in docs/linkage.md).
#include <optional>
#include <string>

#include "mopred/geometry/vec.hpp"
#include "mopred/io/json_util.hpp"
#include "mopred/linkage/linkage.hpp"

namespace mopred::io {

/// The file format version this build reads and writes.
inline constexpr int kLinkageFormatVersion = 1;

/// A parsed linkage file: the validated Linkage and its optional reference posture.
struct LinkageFile {
  Linkage linkage;
  /// 3 x marker_count reference posture (metres, Z up, X forward, Y left), if the file has one.
  std::optional<Positions> reference_posture;
  double reference_stature_m = 0.0;  ///< stature of the reference posture's subject (0 if none)
  std::string path;                  ///< where it was read from (the `file` name given for text)
};

/// Parses linkage JSON text. Throws JsonError (field path) or LinkageError (prefixed by the file).
[[nodiscard]] LinkageFile parse_linkage(const std::string& text, const std::string& file);
/// Reads and parses a linkage file.
[[nodiscard]] LinkageFile load_linkage(const std::string& path);

}  // namespace mopred::io
