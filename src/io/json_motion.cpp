// JSON motion writer and reader (see include/mopred/io/json_motion.hpp, docs/skeletal-formats.md).
#include "mopred/io/json_motion.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include <nlohmann/json.hpp>

#include "detail/file_util.hpp"
#include "detail/text_util.hpp"

namespace mopred::io {
namespace {

using detail::fmt;

using nlohmann::json;

}  // namespace

std::string write_json_motion_text(const RawMotion& m) {
  const auto np = static_cast<Eigen::Index>(m.labels.size());
  const Eigen::Index nf = m.xyz.rows();
  if (m.xyz.cols() != 3 * np) {
    throw Error("write_json_motion: xyz has " + std::to_string(m.xyz.cols()) + " columns, expected 3 x " + std::to_string(np) + " labels");
  }
  if (m.missing.rows() != nf || m.missing.cols() != np) {
    throw Error("write_json_motion: missing is " + std::to_string(m.missing.rows()) + " x " + std::to_string(m.missing.cols()) +
                ", expected " + std::to_string(nf) + " x " + std::to_string(np));
  }
  if (!std::isfinite(m.rate_hz) || m.rate_hz <= 0) {
    throw Error("write_json_motion: rate_hz must be positive and finite, got " + fmt(m.rate_hz));
  }
  std::string out = "{\"format\":\"mopred-motion\",\"format_version\":1,\"rate_hz\":" + json(m.rate_hz).dump() +
                    ",\"labels\":" + json(m.labels).dump(-1, ' ', false, json::error_handler_t::replace) + ",\"frames\":[";
  for (Eigen::Index f = 0; f < nf; ++f) {
    out += f == 0 ? "\n[" : ",\n[";
    for (Eigen::Index k = 0; k < np; ++k) {
      if (k > 0) out += ',';
      if (m.missing(f, k)) {
        out += "null";
        continue;
      }
      out += '[';
      for (int c = 0; c < 3; ++c) {
        const double v = m.xyz(f, 3 * k + c);
        if (!std::isfinite(v)) {
          throw Error("write_json_motion: coordinate of '" + m.labels[static_cast<std::size_t>(k)] + "' in frame " +
                      std::to_string(f) + " is not finite and not marked missing");
        }
        if (c > 0) out += ',';
        out += json(v).dump();
      }
      out += ']';
    }
    out += ']';
  }
  out += "\n]}\n";
  return out;
}

void write_json_motion(const RawMotion& motion, const std::string& path) {
  const std::string text = write_json_motion_text(motion);
  detail::write_file_bytes(path, text.data(), text.size());
}

RawMotion read_json_motion_text(std::string_view text, const std::string& name) {
  json doc;
  try {
    doc = json::parse(text.begin(), text.end());
  } catch (const json::parse_error& e) {
    // e.byte counts the characters read, the offending one included; at the end of the input
    // every line break before it counts.
    const std::size_t before = e.byte >= text.size() ? text.size() : (e.byte > 0 ? e.byte - 1 : 0);
    std::uint64_t line = 1;
    for (std::size_t i = 0; i < before; ++i) line += text[i] == '\n' ? 1 : 0;
    std::string what = e.what();
    if (const auto p = what.find("syntax error"); p != std::string::npos) what = what.substr(p);
    throw ParseError::at_line(name, line, "expected well-formed JSON (" + what + ")");
  }
  const auto bad = [&](const std::string& where, const std::string& expected) {
    return ParseError::whole_file(name, where + ": expected " + expected);
  };
  if (!doc.is_object()) throw bad("document", "a JSON object");
  const auto member = [&](const char* key) -> const json& {
    const auto it = doc.find(key);
    if (it == doc.end()) throw bad(key, std::string("a member \"") + key + "\"");
    return *it;
  };
  if (const auto& f = member("format"); !f.is_string() || f.get<std::string>() != "mopred-motion") {
    throw bad("format", "\"mopred-motion\"");
  }
  if (const auto& v = member("format_version"); !v.is_number_integer() || v.get<long long>() != 1) {
    throw bad("format_version", "1 (the only version this reader knows)");
  }
  RawMotion m;
  m.source = name;
  m.source_units = "m";
  const auto& rate = member("rate_hz");
  if (!rate.is_number() || !(rate.get<double>() > 0) || !std::isfinite(rate.get<double>())) {
    throw bad("rate_hz", "a positive finite number");
  }
  m.rate_hz = rate.get<double>();
  const auto& labels = member("labels");
  if (!labels.is_array()) throw bad("labels", "an array of strings");
  for (std::size_t k = 0; k < labels.size(); ++k) {
    if (!labels[k].is_string()) throw bad("labels[" + std::to_string(k) + "]", "a string");
    m.labels.push_back(labels[k].get<std::string>());
  }
  const auto& frames = member("frames");
  if (!frames.is_array()) throw bad("frames", "an array of frames");
  const std::size_t nm = m.labels.size();
  m.xyz.setZero(static_cast<Eigen::Index>(frames.size()), static_cast<Eigen::Index>(3 * nm));
  m.missing.setConstant(static_cast<Eigen::Index>(frames.size()), static_cast<Eigen::Index>(nm), false);
  for (std::size_t f = 0; f < frames.size(); ++f) {
    const auto& fr = frames[f];
    const std::string where = "frames[" + std::to_string(f) + "]";
    if (!fr.is_array() || fr.size() != nm) throw bad(where, "an array of " + std::to_string(nm) + " entries (one per label)");
    for (std::size_t k = 0; k < nm; ++k) {
      const auto& p = fr[k];
      const auto fi = static_cast<Eigen::Index>(f);
      const auto ki = static_cast<Eigen::Index>(k);
      if (p.is_null()) {
        m.missing(fi, ki) = true;
        continue;
      }
      if (!p.is_array() || p.size() != 3) throw bad(where + "[" + std::to_string(k) + "]", "[x, y, z] or null");
      for (std::size_t c = 0; c < 3; ++c) {
        if (!p[c].is_number() || !std::isfinite(p[c].get<double>())) {
          throw bad(where + "[" + std::to_string(k) + "][" + std::to_string(c) + "]", "a finite number (metres)");
        }
        m.xyz(fi, 3 * ki + static_cast<Eigen::Index>(c)) = p[c].get<double>();
      }
    }
  }
  return m;
}

RawMotion read_json_motion(const std::string& path) {
  const auto bytes = detail::read_file_bytes(path);
  return read_json_motion_text(std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()), path);
}

}  // namespace mopred::io
