// CSV motion reader and writer (see include/mopred/io/csv_motion.hpp, docs/skeletal-formats.md).
#include "mopred/io/csv_motion.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <cmath>
#include <sstream>
#include <vector>

#include "detail/file_util.hpp"
#include "detail/text_util.hpp"

namespace mopred::io {
namespace {

using detail::fmt;
using detail::lower;
using detail::quoted;

std::string_view trim(std::string_view s) {
  const auto blank = [](char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n'; };
  while (!s.empty() && blank(s.front())) s.remove_prefix(1);
  while (!s.empty() && blank(s.back())) s.remove_suffix(1);
  return s;
}

void split(std::string_view line, std::vector<std::string_view>& out) {
  out.clear();
  std::size_t start = 0;
  while (true) {
    const auto c = line.find(',', start);
    out.push_back(line.substr(start, c == std::string_view::npos ? std::string_view::npos : c - start));
    if (c == std::string_view::npos) break;
    start = c + 1;
  }
}

enum class Num { Value, Missing, Bad };

Num parse_field(std::string_view tok, double& out) {
  tok = trim(tok);
  if (tok.empty()) return Num::Missing;
  if (tok.front() == '+') tok.remove_prefix(1);
  std::string_view t = tok;
  if (!t.empty() && t.front() == '-') t.remove_prefix(1);
  if (t.size() == 3 && lower(t) == "nan") return Num::Missing;
  const auto res = std::from_chars(tok.data(), tok.data() + tok.size(), out);
  if (res.ec == std::errc::result_out_of_range) return Num::Missing;
  if (res.ec != std::errc() || res.ptr != tok.data() + tok.size()) return Num::Bad;
  return std::isfinite(out) ? Num::Value : Num::Missing;
}

std::string shortest(double v) {
  std::array<char, 64> buf{};
  const auto r = std::to_chars(buf.data(), buf.data() + buf.size(), v);
  return std::string(buf.data(), r.ptr);
}

}  // namespace

RawMotion read_csv_motion_text(std::string_view text, const std::string& name, double fallback_rate_hz) {
  const auto fail = [&](std::size_t line, const std::string& d) { return ParseError::at_line(name, line, d); };
  if (text.size() >= 3 && static_cast<unsigned char>(text[0]) == 0xEF &&
      static_cast<unsigned char>(text[1]) == 0xBB && static_cast<unsigned char>(text[2]) == 0xBF) {
    text.remove_prefix(3);
  }
  std::vector<std::string_view> lines;
  {
    std::size_t start = 0;
    while (start < text.size()) {
      auto end = text.find('\n', start);
      if (end == std::string_view::npos) end = text.size();
      auto l = text.substr(start, end - start);
      if (!l.empty() && l.back() == '\r') l.remove_suffix(1);
      lines.push_back(l);
      start = end + 1;
    }
  }
  RawMotion m;
  m.source = name;
  m.source_units = "m";
  if (lines.empty() || trim(lines[0]).empty()) throw fail(1, "expected the header line 'time,<label>_x,<label>_y,<label>_z,...'");
  std::vector<std::string_view> f;
  split(lines[0], f);
  if (lower(trim(f[0])) != "time") throw fail(1, "expected 'time' as the first header field, found " + quoted(f[0]));
  if ((f.size() - 1) % 3 != 0) {
    throw fail(1, "expected the header to hold time and then three fields per marker, found " + std::to_string(f.size()) + " fields");
  }
  const std::size_t nm = (f.size() - 1) / 3;
  for (std::size_t k = 0; k < nm; ++k) {
    std::string label;
    for (std::size_t c = 0; c < 3; ++c) {
      const auto h = trim(f[1 + 3 * k + c]);
      const std::string suffix = std::string("_") + static_cast<char>('x' + c);
      if (h.size() <= 2 || lower(h.substr(h.size() - 2)) != suffix) {
        throw fail(1, "expected header field " + std::to_string(2 + 3 * k + c) + " to be <label>" + suffix + ", found " + quoted(h));
      }
      const std::string l(h.substr(0, h.size() - 2));
      if (c == 0) {
        label = l;
      } else if (l != label) {
        throw fail(1, "expected " + quoted(label + suffix) + " in header field " + std::to_string(2 + 3 * k + c) + ", found " + quoted(h));
      }
    }
    m.labels.push_back(label);
  }
  std::vector<double> values;
  std::vector<char> miss;
  for (std::size_t li = 1; li < lines.size(); ++li) {
    if (trim(lines[li]).empty()) continue;
    split(lines[li], f);
    if (f.size() != 1 + 3 * nm) {
      throw fail(li + 1, "expected " + std::to_string(1 + 3 * nm) + " fields (as the header), found " + std::to_string(f.size()));
    }
    double t = 0;
    if (parse_field(f[0], t) != Num::Value) throw fail(li + 1, "expected a finite time in seconds, found " + quoted(f[0]));
    m.time_s.push_back(t);
    for (std::size_t k = 0; k < nm; ++k) {
      bool ms = false;
      double xyz[3] = {0, 0, 0};
      for (std::size_t c = 0; c < 3; ++c) {
        const Num r = parse_field(f[1 + 3 * k + c], xyz[c]);
        if (r == Num::Bad) {
          throw fail(li + 1, "expected a number, NaN or an empty field for " + m.labels[k] + "_" + static_cast<char>('x' + c) +
                                 " (field " + std::to_string(2 + 3 * k + c) + "), found " + quoted(f[1 + 3 * k + c]));
        }
        if (r == Num::Missing) ms = true;
      }
      for (double v : xyz) values.push_back(ms ? 0.0 : v);
      miss.push_back(ms ? 1 : 0);
    }
  }
  const std::size_t nf = m.time_s.size();
  if (nf >= 2) {
    std::vector<double> steps;
    for (std::size_t r = 1; r < nf; ++r) steps.push_back(m.time_s[r] - m.time_s[r - 1]);
    std::nth_element(steps.begin(), steps.begin() + static_cast<std::ptrdiff_t>(steps.size() / 2), steps.end());
    const double median = steps[steps.size() / 2];
    if (!(median > 0) || !std::isfinite(1.0 / median)) {
      throw fail(lines.size(), "expected increasing times (the median step is " + fmt(median) + " s)");
    }
    m.rate_hz = 1.0 / median;
    for (std::size_t r = 1; r < nf; ++r) {
      if (!(m.time_s[r] > m.time_s[r - 1])) {
        m.warnings.push_back("the time column does not increase at row " + std::to_string(r + 1));
        break;
      }
    }
  } else if (std::isfinite(fallback_rate_hz) && fallback_rate_hz > 0) {
    m.rate_hz = fallback_rate_hz;
  } else {
    throw fail(lines.size() + 1, "expected at least two rows to find the rate from the time column (or a fallback rate)");
  }
  m.xyz.resize(static_cast<Eigen::Index>(nf), static_cast<Eigen::Index>(3 * nm));
  m.missing.resize(static_cast<Eigen::Index>(nf), static_cast<Eigen::Index>(nm));
  for (std::size_t r = 0; r < nf; ++r) {
    for (std::size_t c = 0; c < 3 * nm; ++c) m.xyz(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(c)) = values[r * 3 * nm + c];
    for (std::size_t k = 0; k < nm; ++k) m.missing(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(k)) = miss[r * nm + k] != 0;
  }
  return m;
}

RawMotion read_csv_motion(const std::string& path, double fallback_rate_hz) {
  const auto bytes = detail::read_file_bytes(path);
  return read_csv_motion_text(std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()), path,
                              fallback_rate_hz);
}

std::string write_csv_motion_text(const RawMotion& m) {
  const auto np = static_cast<Eigen::Index>(m.labels.size());
  const Eigen::Index nf = m.xyz.rows();
  if (m.xyz.cols() != 3 * np) {
    throw Error("write_csv_motion: xyz has " + std::to_string(m.xyz.cols()) + " columns, expected 3 x " + std::to_string(np) + " labels");
  }
  if (m.missing.rows() != nf || m.missing.cols() != np) {
    throw Error("write_csv_motion: missing is " + std::to_string(m.missing.rows()) + " x " + std::to_string(m.missing.cols()) +
                ", expected " + std::to_string(nf) + " x " + std::to_string(np));
  }
  if (!std::isfinite(m.rate_hz) || m.rate_hz <= 0) throw Error("write_csv_motion: rate_hz must be positive and finite, got " + fmt(m.rate_hz));
  for (const auto& l : m.labels) {
    if (l.empty()) throw Error("write_csv_motion: empty marker label");
    if (l != trim(l)) throw Error("write_csv_motion: marker label '" + l + "' has leading or trailing blanks");
    for (char c : l) {
      if (c == ',' || c == '"' || static_cast<unsigned char>(c) < 0x20) {
        throw Error("write_csv_motion: marker label '" + l + "' holds a comma, quote, line break or control character");
      }
    }
  }
  const bool use_times = m.time_s.size() == static_cast<std::size_t>(nf);
  std::string out = "time";
  for (const auto& l : m.labels) out += "," + l + "_x," + l + "_y," + l + "_z";
  out += '\n';
  for (Eigen::Index f = 0; f < nf; ++f) {
    const double t = use_times ? m.time_s[static_cast<std::size_t>(f)] : static_cast<double>(f) / m.rate_hz;
    if (!std::isfinite(t)) throw Error("write_csv_motion: time of frame " + std::to_string(f) + " is not finite");
    out += shortest(t);
    for (Eigen::Index k = 0; k < np; ++k) {
      bool ms = m.missing(f, k);
      for (int c = 0; c < 3; ++c) ms = ms || !std::isfinite(m.xyz(f, 3 * k + c));
      for (int c = 0; c < 3; ++c) {
        out += ',';
        if (!ms) out += shortest(m.xyz(f, 3 * k + c));
      }
    }
    out += '\n';
  }
  return out;
}

void write_csv_motion(const RawMotion& motion, const std::string& path) {
  const std::string text = write_csv_motion_text(motion);
  detail::write_file_bytes(path, text.data(), text.size());
}

}  // namespace mopred::io
