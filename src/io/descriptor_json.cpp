#include "mopred/io/descriptor_json.hpp"

#include <cmath>
#include <limits>
#include <set>

#include "detail/json_access.hpp"

namespace mopred::io {

using detail::Field;
using detail::as_vec3;
using detail::json;
using detail::only_known;

namespace {

constexpr const char* kFormat = "mopred-descriptor";

// nlohmann::json writes a double in the shortest form that parses back to the same bits
// (Grisu2 with round-trip guarantee; "-0.0" for negative zero), and reads numbers with strtod.
std::string num(double v) { return json(v).dump(); }
std::string str(const std::string& s) { return json(s).dump(); }
std::string vec(const Vec3& v) { return "[" + num(v.x()) + ", " + num(v.y()) + ", " + num(v.z()) + "]"; }

double positive(const Field& f, const std::string& what) {
  const double v = f.as_number();
  if (!(v > 0.0)) f.fail("expected " + what + " > 0, got " + num(v));
  return v;
}

std::string plan_name(const DescriptorPlan& plan) {
  return plan.linkage().id() + " v" + std::to_string(plan.linkage().version());
}

DescriptorHeader header_of(const Field& root) {
  const std::string format = root.at("format").as_string();
  if (format != kFormat) root.at("format").fail("expected \"" + std::string(kFormat) + "\", got \"" + format + "\"");
  const int fv = root.at("format_version").as_int();
  if (fv != kDescriptorFormatVersion)
    root.at("format_version")
        .fail("this build reads format_version " + std::to_string(kDescriptorFormatVersion) + ", got " +
              std::to_string(fv));
  DescriptorHeader h;
  h.linkage_id = root.at("linkage").as_string();
  h.linkage_version = root.at("linkage_version").as_int();
  h.m = root.at("m").as_int();
  if (h.m < 4) root.at("m").fail("expected at least 4 coefficients per curve, got " + std::to_string(h.m));
  return h;
}

}  // namespace

DescriptorHeader parse_descriptor_header(const std::string& text, const std::string& file) {
  const json doc = detail::parse_json(text, file);
  return header_of(Field(doc, file, ""));
}

DescriptorDocument parse_descriptor(const std::string& text, const std::string& file, const DescriptorPlan& plan) {
  const json doc = detail::parse_json(text, file);
  const Field root(doc, file, "");
  const DescriptorHeader h = header_of(root);
  const Linkage& lk = plan.linkage();
  if (h.linkage_id != lk.id())
    root.at("linkage").fail("the descriptor is of linkage '" + h.linkage_id + "', expected '" + lk.id() + "'");
  if (h.linkage_version != lk.version())
    root.at("linkage_version")
        .fail("the descriptor is of version " + std::to_string(h.linkage_version) + " of linkage '" + lk.id() +
              "', this is version " + std::to_string(lk.version()));
  if (h.m != plan.m())
    root.at("m").fail("the descriptor has m = " + std::to_string(h.m) + " coefficients per curve, expected " +
                      std::to_string(plan.m()));

  DescriptorDocument out;
  Descriptor& d = out.descriptor;
  d.linkage_id = h.linkage_id;
  d.linkage_version = h.linkage_version;
  d.radial = plan.options().radial;  // the curve names below are checked against the plan's coding
  d.normals = plan.options().normals;
  d.duration_s = positive(root.at("duration_s"), "a duration");
  d.rate_hz = positive(root.at("rate_hz"), "a rate");
  d.frame_count = root.at("frame_count").as_int();
  if (d.frame_count < 0) root.at("frame_count").fail("expected a frame count >= 0, got " + std::to_string(d.frame_count));
  d.start = as_vec3(root.at("start"));
  d.target = as_vec3(root.at("target"));

  const Field lengths = root.at("links");
  std::set<std::string> link_names;
  for (int l = 0; l < lk.link_count(); ++l) {
    const std::string name = lk.link_name(l);
    d.link_lengths_m.push_back(positive(lengths.at(name), "a length (metres)"));
    link_names.insert(name);
  }
  only_known(lengths, link_names, "a link of linkage '" + lk.id() + "'");

  const Field anchors = root.at("anchors");
  std::set<std::string> anchor_names;
  for (const InputPath& p : lk.input_paths()) {
    const std::string& name = lk.marker_name(p.marker);
    d.anchors.push_back(as_vec3(anchors.at(name)));
    anchor_names.insert(name);
  }
  only_known(anchors, anchor_names, "an input marker of linkage '" + lk.id() + "'");

  const Field curves = root.at("curves");
  if (curves.size() != static_cast<std::size_t>(plan.curve_count()))
    curves.fail("expected " + std::to_string(plan.curve_count()) + " curves (linkage " + plan_name(plan) + "), got " +
                std::to_string(curves.size()));
  d.coefficients.resize(plan.m(), plan.curve_count());
  for (int c = 0; c < plan.curve_count(); ++c) {
    const Field curve = curves.at(static_cast<std::size_t>(c));
    const Field name = curve.at("name");
    if (name.as_string() != plan.curve_name(c))
      name.fail("expected \"" + plan.curve_name(c) + "\" (curve " + std::to_string(c) + " of " + plan_name(plan) +
                "), got \"" + name.as_string() + "\"");
    const Field coef = curve.at("coefficients");
    if (coef.size() != static_cast<std::size_t>(plan.m()))
      coef.fail("expected m = " + std::to_string(plan.m()) + " coefficients, got " + std::to_string(coef.size()));
    for (int k = 0; k < plan.m(); ++k) d.coefficients(k, c) = coef.at(static_cast<std::size_t>(k)).as_number();
    only_known(curve, {"name", "coefficients"}, "a member of a curve (name, coefficients)");
  }

  if (root.has("source")) {
    const Field s = root.at("source");
    only_known(s, {"file", "sha256", "map", "trial_id", "subject", "stature_m"},
               "a member of source (file, sha256, map, trial_id, subject, stature_m)");
    DescriptorSource& src = out.source;
    if (s.has("file")) src.file = s.at("file").as_string();
    if (s.has("sha256")) src.sha256 = s.at("sha256").as_string();
    if (s.has("map")) src.map = s.at("map").as_string();
    if (s.has("subject")) src.subject = s.at("subject").as_string();
    if (s.has("stature_m")) src.stature_m = positive(s.at("stature_m"), "a stature (metres)");
    if (s.has("trial_id")) {
      const Field t = s.at("trial_id");
      if (!t.value().is_number_integer() ||
          (t.value().is_number_unsigned() &&
           t.value().get<std::uint64_t>() > static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max())))
        t.fail("expected a 64-bit integer trial id, got " + t.value().dump());
      src.trial_id = t.value().get<std::int64_t>();
    }
  }
  only_known(root,
             {"format", "format_version", "linkage", "linkage_version", "m", "duration_s", "rate_hz", "frame_count",
              "start", "target", "links", "anchors", "curves", "source"},
             "a member of a descriptor document");
  return out;
}

std::string descriptor_to_json(const DescriptorPlan& plan, const Descriptor& d, const DescriptorSource& source) {
  check_descriptor(plan, d);
  if (source.stature_m && !(std::isfinite(*source.stature_m) && *source.stature_m > 0.0))
    throw ParameterError("descriptor source: stature_m must be finite and > 0, got " + num(*source.stature_m));
  const Linkage& lk = plan.linkage();
  std::string t = "{\n";
  auto member = [&t](const std::string& key, const std::string& value, bool last = false) {
    t += "  " + str(key) + ": " + value + (last ? "\n" : ",\n");
  };
  member("format", str(kFormat));
  member("format_version", std::to_string(kDescriptorFormatVersion));
  member("linkage", str(d.linkage_id));
  member("linkage_version", std::to_string(d.linkage_version));
  member("m", std::to_string(d.m()));
  member("duration_s", num(d.duration_s));
  member("rate_hz", num(d.rate_hz));
  member("frame_count", std::to_string(d.frame_count));
  member("start", vec(d.start));
  member("target", vec(d.target));

  std::string lengths = "{";
  for (int l = 0; l < lk.link_count(); ++l)
    lengths += std::string(l ? ",\n    " : "\n    ") + str(lk.link_name(l)) + ": " + num(d.link_lengths_m[l]);
  member("links", lengths + "\n  }");

  std::string anchors = "{";
  const auto& paths = lk.input_paths();
  for (std::size_t i = 0; i < paths.size(); ++i)
    anchors += std::string(i ? ",\n    " : "\n    ") + str(lk.marker_name(paths[i].marker)) + ": " + vec(d.anchors[i]);
  member("anchors", anchors + "\n  }");

  std::string curves = "[";
  for (int c = 0; c < plan.curve_count(); ++c) {
    curves += std::string(c ? ",\n    " : "\n    ") + "{\"name\": " + str(plan.curve_name(c)) + ", \"coefficients\": [";
    for (int k = 0; k < d.m(); ++k) curves += (k ? ", " : "") + num(d.coefficients(k, c));
    curves += "]}";
  }
  curves += "\n  ]";
  if (source.empty()) {
    member("curves", curves, true);
  } else {
    member("curves", curves);
    std::string s = "{";
    auto add = [&s](const std::string& key, const std::string& value) {
      s += std::string(s.size() > 1 ? ", " : "") + str(key) + ": " + value;
    };
    if (!source.file.empty()) add("file", str(source.file));
    if (!source.sha256.empty()) add("sha256", str(source.sha256));
    if (!source.map.empty()) add("map", str(source.map));
    if (source.trial_id) add("trial_id", std::to_string(*source.trial_id));
    if (source.subject) add("subject", str(*source.subject));
    if (source.stature_m) add("stature_m", num(*source.stature_m));
    member("source", s + "}", true);
  }
  return t + "}\n";
}

}  // namespace mopred::io
