#pragma once
/// @file marker_map_json.hpp
/// Marker map files (format "mopred-marker-map", format_version 1; docs/marker-maps.md).
#include <string>

#include "mopred/io/json_util.hpp"
#include "mopred/motion/marker_map.hpp"

namespace mopred::io {

/// Parses a marker map. Throws JsonError naming the file and field (syntax, types, axes strings).
/// Consistency with a linkage is checked by validate_marker_map / apply_marker_map.
[[nodiscard]] MarkerMap parse_marker_map(const std::string& text, const std::string& file);
[[nodiscard]] MarkerMap load_marker_map(const std::string& path);

}  // namespace mopred::io
