// TRC reader and writer (see include/mopred/io/trc.hpp and docs/formats.md).
//
// Layout (OpenSim / Motion Analysis):
//   1  PathFileType  4  (X/Y/Z)  <file name>
//   2  DataRate  CameraRate  NumFrames  NumMarkers  Units  OrigDataRate  OrigDataStartFrame  OrigNumFrames
//   3  the values of line 2
//   4  Frame#  Time  <label 1>  <tab> <tab> <label 2> ...
//   5  <tab> <tab> X1 Y1 Z1 X2 ...
//      an optional blank line, then one tab-separated row per frame: frame, time, x y z per marker.
#include "mopred/io/trc.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <map>
#include <optional>
#include <sstream>

#include "detail/file_util.hpp"
#include "detail/text_util.hpp"

namespace mopred::io {
namespace {

using detail::quoted;
using detail::trim;
using detail::unit_factor;
using detail::upper;

bool iequals(std::string_view a, std::string_view b) { return upper(a) == upper(b); }

std::vector<std::string_view> split_fields(std::string_view line) {
  std::vector<std::string_view> out;
  if (line.find('\t') != std::string_view::npos) {
    std::size_t start = 0;
    while (true) {
      const auto tab = line.find('\t', start);
      out.push_back(line.substr(start, tab == std::string_view::npos ? std::string_view::npos : tab - start));
      if (tab == std::string_view::npos) break;
      start = tab + 1;
    }
  } else {  // no tabs at all: fields separated by runs of blanks
    std::size_t i = 0;
    while (i < line.size()) {
      while (i < line.size() && line[i] == ' ') ++i;
      std::size_t j = i;
      while (j < line.size() && line[j] != ' ') ++j;
      if (j > i) out.push_back(line.substr(i, j - i));
      i = j;
    }
  }
  return out;
}

enum class Num { Value, Blank, NaN, Bad };

Num parse_number(std::string_view tok, double& out) {
  tok = trim(tok);
  if (tok.empty()) return Num::Blank;
  std::string_view t = tok;
  if (t.front() == '+' || t.front() == '-') t.remove_prefix(1);
  if (t.size() >= 3 && iequals(t.substr(0, 3), "NAN")) return Num::NaN;
  if (tok.front() == '+') tok.remove_prefix(1);
  const auto res = std::from_chars(tok.data(), tok.data() + tok.size(), out);
  if (res.ec != std::errc() || res.ptr != tok.data() + tok.size()) return Num::Bad;
  if (!std::isfinite(out)) return Num::NaN;
  return Num::Value;
}

}  // namespace

RawMotion read_trc_text(std::string_view text, const std::string& name) {
  const auto fail = [&](std::uint64_t line, const std::string& detail) -> ParseError {
    return ParseError::at_line(name, line, detail);
  };
  RawMotion m;
  m.source = name;
  // Lines (LF or CRLF; CR alone when the file has no LF at all), without a UTF-8 BOM.
  const std::vector<std::string_view> lines = detail::split_lines(text);
  const auto line_at = [&](std::size_t i, const char* what) -> std::string_view {
    if (i >= lines.size()) {
      throw fail(i + 1, std::string("expected ") + what + " but the file ends after line " +
                            std::to_string(lines.size()));
    }
    return lines[i];
  };

  // Line 1.
  {
    const auto l1 = trim(line_at(0, "the 'PathFileType' header line"));
    if (l1.size() < 12 || !iequals(l1.substr(0, 12), "PATHFILETYPE")) {
      throw fail(1, "expected a TRC header line starting with 'PathFileType', found " + quoted(l1));
    }
  }
  // Lines 2 and 3: keys and values.
  const auto keys = split_fields(line_at(1, "the header keys line (DataRate, CameraRate, ...)"));
  const auto vals = split_fields(line_at(2, "the header values line"));
  std::map<std::string, std::string_view> header;
  for (std::size_t i = 0; i < keys.size() && i < vals.size(); ++i) {
    const auto k = upper(trim(keys[i]));
    if (!k.empty()) header.emplace(k, trim(vals[i]));
  }
  const auto header_number = [&](const char* key, bool required) -> std::optional<double> {
    const auto it = header.find(key);
    if (it == header.end()) {
      if (required) throw fail(3, std::string("expected a value for header key ") + key);
      return std::nullopt;
    }
    double v = 0;
    if (parse_number(it->second, v) != Num::Value) {
      throw fail(3, std::string("expected a number for ") + key + ", found " + quoted(it->second));
    }
    return v;
  };
  std::optional<double> rate = header_number("DATARATE", false);
  if (!rate) rate = header_number("CAMERARATE", false);
  if (!rate) throw fail(3, "expected a DataRate (or CameraRate) value");
  if (!(*rate > 0)) throw fail(3, "expected a positive DataRate, found " + detail::fmt(*rate));
  const auto num_markers = header_number("NUMMARKERS", true);
  const auto num_frames = header_number("NUMFRAMES", false);
  if (*num_markers < 0 || *num_markers > 1e6 || std::floor(*num_markers) != *num_markers) {
    throw fail(3, "expected a whole NumMarkers >= 0, found " + detail::fmt(*num_markers));
  }
  if (num_frames && (*num_frames < 0 || std::floor(*num_frames) != *num_frames)) {
    throw fail(3, "expected a whole NumFrames >= 0, found " + detail::fmt(*num_frames));
  }
  auto nm = static_cast<std::size_t>(*num_markers);
  const auto units_it = header.find("UNITS");
  if (units_it == header.end()) throw fail(3, "expected a value for header key Units");
  const double factor = unit_factor(units_it->second);
  if (factor == 0.0) {
    throw fail(3, "expected Units mm, cm, dm or m, found " + quoted(units_it->second));
  }
  m.source_units = std::string(units_it->second);

  // Line 4: labels. Normally label i sits at field 2 + 3 i; some writers pad irregularly, so fall
  // back to the non-empty fields in order when they are exactly NumMarkers.
  {
    const auto l4 = line_at(3, "the 'Frame#  Time  labels' line");
    const auto f = split_fields(l4);
    if (f.empty() || upper(trim(f[0])).rfind("FRAME", 0) != 0) {
      throw fail(4, "expected the labels line starting with 'Frame#', found " + quoted(l4));
    }
    std::vector<std::string> positional, nonempty;
    bool positional_ok = true;
    for (std::size_t i = 2; i < f.size(); ++i) {
      const auto t = trim(f[i]);
      if (!t.empty()) nonempty.emplace_back(t);
      if ((i - 2) % 3 == 0 && (i - 2) / 3 < nm) {
        if (t.empty()) positional_ok = false;
        positional.emplace_back(t);
      } else if (!t.empty()) {
        positional_ok = false;
      }
    }
    if (positional.size() != nm) positional_ok = false;
    // Markers named by the X<k> Y<k> Z<k> line, when there is one.
    std::size_t component_markers = 0;
    if (lines.size() > 4) {
      std::size_t nonblank = 0;
      for (const auto t : split_fields(lines[4])) {
        if (!trim(t).empty()) ++nonblank;
      }
      const auto f5 = split_fields(lines[4]);
      double v = 0;
      if (!f5.empty() && parse_number(f5[0], v) != Num::Value && nonblank % 3 == 0) {
        component_markers = nonblank / 3;
      }
    }
    if (positional_ok) {
      m.labels = std::move(positional);
    } else if (nonempty.size() == nm) {
      m.labels = std::move(nonempty);
    } else if (!nonempty.empty() && nonempty.size() == component_markers) {
      m.warnings.push_back("NumMarkers is " + std::to_string(nm) + " but the labels line and the " +
                           "X/Y/Z line both name " + std::to_string(component_markers) +
                           " markers; using " + std::to_string(component_markers));
      nm = component_markers;
      m.labels = std::move(nonempty);
    } else {
      throw fail(4, "expected " + std::to_string(nm) + " marker labels (NumMarkers), found " +
                        std::to_string(nonempty.size()));
    }
  }

  // Line 5 (X1 Y1 Z1 ...) and blank lines, then data rows.
  std::size_t i = 4;
  if (i < lines.size()) {
    const auto f = split_fields(lines[i]);
    double v = 0;
    const bool is_data = !f.empty() && parse_number(f[0], v) == Num::Value;
    if (!is_data) ++i;
  }
  const std::size_t ncols = 2 + 3 * nm;
  std::vector<double> values;   // frames x 3 nm
  std::vector<char> missing;    // frames x nm
  std::size_t extra_rows = 0;
  std::uint64_t first_extra_line = 0;
  for (; i < lines.size(); ++i) {
    const auto line = lines[i];
    if (trim(line).empty()) continue;
    const auto f = split_fields(line);
    const std::uint64_t ln = i + 1;
    double frame = 0, t = 0;
    if (parse_number(f[0], frame) != Num::Value) {
      throw fail(ln, "expected a frame number in the first field, found " + quoted(f[0]));
    }
    if (f.size() < 2 || parse_number(f[1], t) != Num::Value) {
      throw fail(ln, "expected a time in the second field, found " +
                         quoted(f.size() < 2 ? std::string_view() : f[1]));
    }
    for (std::size_t c = ncols; c < f.size(); ++c) {
      if (!trim(f[c]).empty()) {
        if (extra_rows++ == 0) first_extra_line = ln;
        break;
      }
    }
    // Short rows stand for trailing missing markers, so rows x markers is not bounded by the
    // text size; refuse absurd amplification (a few fields stretched to millions of samples).
    if (static_cast<double>(m.time_s.size() + 1) * static_cast<double>(nm) >
        16.0 * static_cast<double>(text.size()) + 1e6) {
      throw fail(ln, "expected rows of about " + std::to_string(ncols) + " fields (NumMarkers " +
                         std::to_string(nm) + "); the rows are far too short for that");
    }
    m.time_s.push_back(t);
    for (std::size_t k = 0; k < nm; ++k) {
      bool miss = false;
      double xyz[3] = {0, 0, 0};
      for (std::size_t c = 0; c < 3; ++c) {
        const std::size_t col = 2 + 3 * k + c;
        if (col >= f.size()) {
          miss = true;
          continue;
        }
        const Num r = parse_number(f[col], xyz[c]);
        if (r == Num::Bad) {
          throw fail(ln, "expected a number, NaN or a blank for " + m.labels[k] + " " +
                             static_cast<char>('X' + c) + " (field " + std::to_string(col + 1) +
                             "), found " + quoted(f[col]));
        }
        if (r != Num::Value) miss = true;
      }
      for (std::size_t c = 0; c < 3; ++c) {
        const double v = miss ? 0.0 : xyz[c] * factor;
        values.push_back(std::isfinite(v) ? v : 0.0);
        if (!std::isfinite(v)) miss = true;
      }
      if (miss) std::fill(values.end() - 3, values.end(), 0.0);
      missing.push_back(miss ? 1 : 0);
    }
  }
  const std::size_t nf = m.time_s.size();
  if (extra_rows > 0) {
    m.warnings.push_back(std::to_string(extra_rows) + " data rows (the first on line " +
                         std::to_string(first_extra_line) + ") hold values beyond the " +
                         std::to_string(ncols) + " fields of the " + std::to_string(nm) +
                         " declared markers; those values were ignored");
  }
  if (num_frames) {
    const auto declared = static_cast<std::size_t>(*num_frames);
    if (nf == 0 && declared > 0) {
      throw fail(lines.size() + 1, "expected " + std::to_string(declared) +
                                       " data rows (NumFrames), the file holds none");
    }
    if (nf < declared) {
      m.warnings.push_back("NumFrames is " + std::to_string(declared) + " but the file holds " +
                           std::to_string(nf) + " data rows (truncated?); read " +
                           std::to_string(nf));
    }
    if (nf > declared) {
      m.warnings.push_back("NumFrames is " + std::to_string(declared) + " but the file holds " +
                           std::to_string(nf) + " data rows; all rows were read");
    }
  }
  m.xyz.resize(static_cast<Eigen::Index>(nf), static_cast<Eigen::Index>(3 * nm));
  m.missing.resize(static_cast<Eigen::Index>(nf), static_cast<Eigen::Index>(nm));
  for (std::size_t r = 0; r < nf; ++r) {
    for (std::size_t c = 0; c < 3 * nm; ++c) {
      m.xyz(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(c)) = values[r * 3 * nm + c];
    }
    for (std::size_t k = 0; k < nm; ++k) {
      m.missing(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(k)) = missing[r * nm + k] != 0;
    }
  }

  // Rate: the header's, unless the time column says otherwise (median step, > 1 % apart).
  m.rate_hz = *rate;
  if (nf >= 2) {
    // Times are often printed with 3 decimals (60 Hz -> steps of 0.017), so the mean step over
    // the whole column must disagree too before the header is overruled.
    std::vector<double> steps;
    for (std::size_t r = 1; r < nf; ++r) steps.push_back(m.time_s[r] - m.time_s[r - 1]);
    std::nth_element(steps.begin(), steps.begin() + static_cast<std::ptrdiff_t>(steps.size() / 2), steps.end());
    const double median = steps[steps.size() / 2];
    const double mean = (m.time_s[nf - 1] - m.time_s[0]) / static_cast<double>(nf - 1);
    if (median > 0 && mean > 0 && std::isfinite(1.0 / median)) {
      const double time_rate = 1.0 / median;
      const auto off = [&](double r) { return std::abs(r - *rate) > 0.01 * *rate; };
      if (off(time_rate) && off(1.0 / mean)) {
        m.warnings.push_back("header DataRate " + detail::fmt(*rate) +
                             " Hz disagrees with the time column (median step " +
                             detail::fmt(median) + " s = " + detail::fmt(time_rate) +
                             " Hz); rate_hz is taken from the time column");
        m.rate_hz = time_rate;
      }
    }
  }
  return m;
}

RawMotion read_trc(const std::string& path) {
  const auto bytes = detail::read_file_bytes(path);
  const std::string_view text(reinterpret_cast<const char*>(bytes.data()), bytes.size());
  return read_trc_text(text, path);
}

// ------------------------------------------------------------------------------------------
// Writer

namespace {

std::string shortest(double v) {
  std::array<char, 64> buf{};
  const auto r = std::to_chars(buf.data(), buf.data() + buf.size(), v);
  return std::string(buf.data(), r.ptr);
}

void append_fixed6(std::string& out, double v) {
  std::array<char, 400> buf{};
  const int n = std::snprintf(buf.data(), buf.size(), "%.6f", v);
  if (n > 0) out.append(buf.data(), std::min<std::size_t>(static_cast<std::size_t>(n), buf.size() - 1));
}

}  // namespace

std::string write_trc_text(const RawMotion& m, const std::string& file_name) {
  const auto np = static_cast<Eigen::Index>(m.labels.size());
  const Eigen::Index nf = m.xyz.rows();
  if (m.xyz.cols() != 3 * np) {
    throw Error("write_trc: xyz has " + std::to_string(m.xyz.cols()) + " columns, expected 3 x " +
                std::to_string(np) + " labels");
  }
  if (m.missing.rows() != nf || m.missing.cols() != np) {
    throw Error("write_trc: missing is " + std::to_string(m.missing.rows()) + " x " +
                std::to_string(m.missing.cols()) + ", expected " + std::to_string(nf) + " x " +
                std::to_string(np));
  }
  if (!std::isfinite(m.rate_hz) || m.rate_hz <= 0.0) {
    throw Error("write_trc: rate_hz must be positive and finite, got " + detail::fmt(m.rate_hz));
  }
  for (const auto& l : m.labels) {
    if (l.empty()) throw Error("write_trc: empty marker label");
    if (l != trim(l)) throw Error("write_trc: marker label '" + l + "' has leading or trailing blanks");
    for (char c : l) {
      if (static_cast<unsigned char>(c) < 0x20) {
        throw Error("write_trc: marker label '" + l + "' holds a tab, line break or control character");
      }
    }
  }
  const bool use_times = m.time_s.size() == static_cast<std::size_t>(nf);
  if (use_times) {
    for (double t : m.time_s) {
      if (!std::isfinite(t)) throw Error("write_trc: time_s holds a non-finite value");
    }
  }
  std::string name = file_name;
  if (const auto slash = name.find_last_of("/\\"); slash != std::string::npos) name = name.substr(slash + 1);
  for (auto& c : name) {
    if (static_cast<unsigned char>(c) < 0x20) c = '_';
  }

  std::string out;
  const std::string rate = shortest(m.rate_hz);
  out += "PathFileType\t4\t(X/Y/Z)\t" + name + "\n";
  out += "DataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\tOrigDataRate\tOrigDataStartFrame\tOrigNumFrames\n";
  out += rate + "\t" + rate + "\t" + std::to_string(nf) + "\t" + std::to_string(np) + "\tmm\t" + rate +
         "\t1\t" + std::to_string(nf) + "\n";
  out += "Frame#\tTime";
  for (const auto& l : m.labels) out += "\t" + l + "\t\t";
  out += "\n\t";
  for (Eigen::Index k = 1; k <= np; ++k) {
    const auto s = std::to_string(k);
    out += "\tX" + s + "\tY" + s + "\tZ" + s;
  }
  out += "\n\n";
  for (Eigen::Index f = 0; f < nf; ++f) {
    out += std::to_string(f + 1);
    out += '\t';
    if (use_times) {
      out += shortest(m.time_s[static_cast<std::size_t>(f)]);
    } else {
      out += shortest(std::round(static_cast<double>(f) / m.rate_hz * 1e9) / 1e9);
    }
    for (Eigen::Index k = 0; k < np; ++k) {
      bool miss = m.missing(f, k);
      for (int c = 0; c < 3; ++c) {
        if (!std::isfinite(m.xyz(f, 3 * k + c) * 1000.0)) miss = true;
      }
      for (int c = 0; c < 3; ++c) {
        out += '\t';
        if (miss) {
          out += "NaN";
        } else {
          append_fixed6(out, m.xyz(f, 3 * k + c) * 1000.0);
        }
      }
    }
    out += '\n';
  }
  return out;
}

void write_trc(const RawMotion& motion, const std::string& path) {
  const std::string text = write_trc_text(motion, path);
  detail::write_file_bytes(path, text.data(), text.size());
}

}  // namespace mopred::io
