#include "mopred/io/marker_map_json.hpp"

#include <algorithm>
#include <cctype>

#include "detail/json_access.hpp"

namespace mopred::io {

using detail::Field;

MarkerMap parse_marker_map(const std::string& text, const std::string& file) {
  const detail::json doc = detail::parse_json(text, file);
  const Field root(doc, file, "");
  if (root.at("format").as_string() != "mopred-marker-map")
    root.at("format").fail("expected \"mopred-marker-map\"");
  if (root.at("format_version").as_int() != 1)
    root.at("format_version").fail("this build reads format_version 1");
  MarkerMap map;
  map.id = root.at("id").as_string();
  map.linkage_id = root.at("linkage").as_string();
  if (root.has("description")) map.description = root.at("description").as_string();
  if (root.has("unit_to_m")) {
    map.unit_to_m = root.at("unit_to_m").as_number();
    if (!(map.unit_to_m > 0.0)) root.at("unit_to_m").fail("expected a factor > 0");
  }
  if (root.has("axes")) {
    const Field axes = root.at("axes");
    if (axes.size() != 3) axes.fail("expected three axis strings like [\"+z\", \"+x\", \"+y\"]");
    map.axes.setZero();
    for (std::size_t i = 0; i < 3; ++i) {
      std::string a = axes.at(i).as_string();
      std::transform(a.begin(), a.end(), a.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
      if (a.size() != 2 || (a[0] != '+' && a[0] != '-') || a[1] < 'x' || a[1] > 'z')
        axes.at(i).fail("expected one of +x, -x, +y, -y, +z, -z, got \"" + a + "\"");
      map.axes(static_cast<Eigen::Index>(i), a[1] - 'x') = a[0] == '+' ? 1.0 : -1.0;
    }
  }
  const Field markers = root.at("markers");
  if (!markers.value().is_object()) markers.fail("expected an object {\"LINKAGE_MARKER\": source, ...}");
  for (const auto& [name, value] : markers.value().items()) {
    (void)value;
    const Field m = markers.at(name);
    MarkerSource src;
    if (m.value().is_string()) {
      src.labels.push_back(m.as_string());
      src.weights.push_back(1.0);
    } else if (m.value().is_object()) {
      for (const auto& [label, w] : m.value().items()) {
        (void)w;
        src.labels.push_back(label);
        src.weights.push_back(m.at(label).as_number());
      }
      if (src.labels.empty()) m.fail("expected at least one source label");
    } else {
      m.fail("expected a source label or an object {\"LABEL\": weight, ...}");
    }
    map.markers.emplace_back(name, std::move(src));
  }
  return map;
}

MarkerMap load_marker_map(const std::string& path) { return parse_marker_map(read_text_file(path), path); }

}  // namespace mopred::io
