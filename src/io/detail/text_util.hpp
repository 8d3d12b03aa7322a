#pragma once
// Private text helpers shared by the text-format readers of mopred::io (TRC, BVH, ASF/AMC, CSV,
// JSON motion) and the C3D reader's messages: one definition each.
#include <cctype>
#include <charconv>
#include <cmath>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

namespace mopred::io::detail {

inline bool is_blank(char c) {
  return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\f' || c == '\v' || c == '\0';
}

// A token for an error message: quoted, at most 40 characters, control characters as '?'.
inline std::string quoted(std::string_view s) {
  std::string q = "'";
  for (char c : s.substr(0, 40)) q += (static_cast<unsigned char>(c) < 0x20 ? '?' : c);
  if (s.size() > 40) q += "...";
  return q + "'";
}

// A number for an error message, 9 significant digits.
inline std::string fmt(double v) {
  std::ostringstream os;
  os.precision(9);
  os << v;
  return os.str();
}

// Without leading and trailing spaces, tabs, line breaks and NULs (C3D pads with either).
inline std::string_view trim(std::string_view s) {
  const auto blank = [](char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\0'; };
  while (!s.empty() && blank(s.front())) s.remove_prefix(1);
  while (!s.empty() && blank(s.back())) s.remove_suffix(1);
  return s;
}

inline std::string upper(std::string_view s) {
  std::string u(s);
  for (auto& c : u) {
    if (c >= 'a' && c <= 'z') c = static_cast<char>(c - 'a' + 'A');
  }
  return u;
}

// Metres per unit of a length unit name (mm, cm, dm, m; any case, blanks ignored); 0 if unknown.
inline double unit_factor(std::string_view units) {
  const std::string u = upper(trim(units));
  if (u == "MM") return 1e-3;
  if (u == "CM") return 1e-2;
  if (u == "DM") return 1e-1;
  if (u == "M") return 1.0;
  return 0.0;
}

inline std::string lower(std::string_view s) {
  std::string l(s);
  for (auto& c : l) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return l;
}

// Lines of a text (LF or CRLF; CR alone when the text has no LF at all), without a UTF-8 BOM.
inline std::vector<std::string_view> split_lines(std::string_view text) {
  if (text.size() >= 3 && static_cast<unsigned char>(text[0]) == 0xEF &&
      static_cast<unsigned char>(text[1]) == 0xBB && static_cast<unsigned char>(text[2]) == 0xBF) {
    text.remove_prefix(3);
  }
  std::vector<std::string_view> lines;
  const char sep = text.find('\n') == std::string_view::npos ? '\r' : '\n';
  std::size_t start = 0;
  while (start < text.size()) {
    auto end = text.find(sep, start);
    if (end == std::string_view::npos) end = text.size();
    std::string_view l = text.substr(start, end - start);
    if (!l.empty() && l.back() == '\r') l.remove_suffix(1);
    lines.push_back(l);
    start = end + 1;
  }
  return lines;
}

// Number token: finite value, non-finite (nan/inf/overflow: a missing sample) or not a number.
enum class Num { Value, NonFinite, Bad };

inline Num parse_number(std::string_view tok, double& out) {
  if (!tok.empty() && tok.front() == '+') tok.remove_prefix(1);
  if (tok.empty()) return Num::Bad;
  const auto res = std::from_chars(tok.data(), tok.data() + tok.size(), out);
  if (res.ec == std::errc::result_out_of_range) {
    out = 0.0;
    return Num::NonFinite;
  }
  if (res.ec != std::errc() || res.ptr != tok.data() + tok.size()) return Num::Bad;
  return std::isfinite(out) ? Num::Value : Num::NonFinite;
}

}  // namespace mopred::io::detail
