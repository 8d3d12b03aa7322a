// BVH reader (see include/mopred/io/bvh.hpp and docs/skeletal-formats.md).
//
//   HIERARCHY
//   ROOT <name> { OFFSET x y z  CHANNELS n <channel>...  (JOINT <name> {...} | End Site {...})* }
//   (more ROOTs)
//   MOTION
//   Frames: <n>
//   Frame Time: <seconds>
//   <one line of values per frame, the channels of every joint in hierarchy order>
#include "mopred/io/bvh.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <sstream>
#include <unordered_set>
#include <vector>

#include <Eigen/Geometry>

#include "detail/file_util.hpp"
#include "detail/skeletal_axes.hpp"
#include "detail/text_util.hpp"

namespace mopred::io {
namespace {

using detail::fmt;
using detail::is_blank;
using detail::quoted;
using detail::split_lines;

using detail::Num;
using detail::parse_number;

struct Token {
  std::string_view text;
  std::size_t line = 0;  // 0-based index into lines
};

// Whitespace-separated tokens of the lines, in order, with their line.
class Tokens {
 public:
  Tokens(const std::vector<std::string_view>& lines, const std::string& name) : lines_(lines), name_(name) {}

  // Next token, or an empty token (line = lines.size()) at the end of the text.
  Token next() {
    while (line_ < lines_.size()) {
      const auto l = lines_[line_];
      while (pos_ < l.size() && is_blank(l[pos_])) ++pos_;
      if (pos_ < l.size()) {
        std::size_t e = pos_;
        while (e < l.size() && !is_blank(l[e])) ++e;
        Token t{l.substr(pos_, e - pos_), line_};
        pos_ = e;
        return t;
      }
      ++line_;
      pos_ = 0;
    }
    return Token{{}, lines_.size()};
  }
  Token peek() {
    const auto l = line_;
    const auto p = pos_;
    const Token t = next();
    line_ = l;
    pos_ = p;
    return t;
  }
  // The rest of the current line (trimmed), consumed.
  std::string_view rest_of_line() {
    if (line_ >= lines_.size()) return {};
    auto r = lines_[line_].substr(std::min(pos_, lines_[line_].size()));
    while (!r.empty() && is_blank(r.front())) r.remove_prefix(1);
    while (!r.empty() && is_blank(r.back())) r.remove_suffix(1);
    pos_ = lines_[line_].size();
    return r;
  }
  // Line (1-based) for an error at token t; the line after the last one at the end.
  std::uint64_t line_no(const Token& t) const { return t.line + 1; }
  ParseError error(const Token& t, const std::string& expected) const {
    if (t.text.empty()) {
      return ParseError::at_line(name_, lines_.size() + 1,
                                 "expected " + expected + " but the file ends after line " +
                                     std::to_string(lines_.size()));
    }
    return ParseError::at_line(name_, line_no(t), "expected " + expected + ", found " + quoted(t.text));
  }
  double number(const char* what) {
    const Token t = next();
    double v = 0;
    if (t.text.empty() || parse_number(t.text, v) != Num::Value) throw error(t, std::string("a finite number for ") + what);
    return v;
  }
  std::size_t line() const { return line_; }
  std::size_t pos() const { return pos_; }

 private:
  const std::vector<std::string_view>& lines_;
  const std::string& name_;
  std::size_t line_ = 0;
  std::size_t pos_ = 0;
};

enum Channel : std::uint8_t { Xpos, Ypos, Zpos, Xrot, Yrot, Zrot };

bool channel_from(std::string_view s, Channel& c) {
  static constexpr std::array<std::string_view, 6> names = {"xposition", "yposition", "zposition",
                                                           "xrotation", "yrotation", "zrotation"};
  if (s.size() != 9) return false;
  std::string low(s);
  for (auto& ch : low) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (low == names[i]) {
      c = static_cast<Channel>(i);
      return true;
    }
  }
  return false;
}

struct Joint {
  std::string name;
  int parent = -1;
  bool end_site = false;
  bool has_offset = false;
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();
  std::vector<Channel> channels;
  std::size_t first_channel = 0;  // index of its first value in a frame line
};

bool iequal(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (std::tolower(static_cast<unsigned char>(a[i])) != std::tolower(static_cast<unsigned char>(b[i]))) return false;
  }
  return true;
}

}  // namespace

RawMotion read_bvh_text(std::string_view text, const std::string& name, double unit_to_m,
                        const BvhOptions& options) {
  if (!std::isfinite(unit_to_m) || unit_to_m <= 0.0) {
    throw Error("read_bvh: unit_to_m must be positive and finite, got " + fmt(unit_to_m));
  }
  const auto lines = split_lines(text);
  Tokens tok(lines, name);

  // ---- HIERARCHY
  {
    const Token t = tok.next();
    if (!iequal(t.text, "HIERARCHY")) throw tok.error(t, "'HIERARCHY' at the start of a BVH file");
  }
  std::vector<Joint> joints;
  std::unordered_set<std::string> names;
  std::size_t channel_count = 0;
  const auto add_name = [&](const std::string& n, const Token& at) {
    if (!names.insert(n).second) {
      throw ParseError::at_line(name, tok.line_no(at), "expected a unique joint name, '" + n +
                                                           "' appears twice");
    }
  };
  while (true) {
    const Token t = tok.next();
    if (iequal(t.text, "MOTION")) {
      if (joints.empty()) throw tok.error(t, "a ROOT joint before MOTION");
      break;
    }
    if (!iequal(t.text, "ROOT")) {
      throw tok.error(t, joints.empty() ? "'ROOT'" : "'ROOT' or 'MOTION' after the end of a ROOT block");
    }
    // One ROOT block, parsed with an explicit stack (no recursion: any nesting depth is safe).
    std::vector<int> stack;
    Token kw = t;
    while (true) {
      if (iequal(kw.text, "ROOT") || iequal(kw.text, "JOINT") || iequal(kw.text, "End")) {
        if (!stack.empty() && joints[static_cast<std::size_t>(stack.back())].end_site) {
          throw tok.error(kw, "'OFFSET' or '}' inside an End Site");
        }
        if (iequal(kw.text, "ROOT") != stack.empty()) {
          throw tok.error(kw, stack.empty() ? "'ROOT'" : "'JOINT', 'End Site', 'OFFSET', 'CHANNELS' or '}'");
        }
        Joint j;
        j.parent = stack.empty() ? -1 : stack.back();
        if (iequal(kw.text, "End")) {
          const Token s = tok.next();
          if (!iequal(s.text, "Site") && !iequal(s.text, "Site{")) throw tok.error(s, "'Site' after 'End'");
          j.end_site = true;
          j.name = joints[static_cast<std::size_t>(j.parent)].name + "_End";
          if (iequal(s.text, "Site{")) {
            add_name(j.name, kw);
            joints.push_back(std::move(j));
            stack.push_back(static_cast<int>(joints.size() - 1));
            kw = tok.next();
            continue;
          }
        } else {
          const Token first = tok.peek();
          if (first.line != kw.line || first.text.empty() || first.text == "{") {
            throw ParseError::at_line(name, tok.line_no(kw),
                                      "expected a joint name after " + std::string(kw.text));
          }
          std::string_view n = tok.rest_of_line();
          if (!n.empty() && n.back() == '{') {  // "JOINT name {" on one line
            n.remove_suffix(1);
            while (!n.empty() && is_blank(n.back())) n.remove_suffix(1);
            j.name = std::string(n);
            add_name(j.name, kw);
            joints.push_back(std::move(j));
            stack.push_back(static_cast<int>(joints.size() - 1));
            kw = tok.next();
            continue;
          }
          j.name = std::string(n);
        }
        add_name(j.name, kw);
        const Token brace = tok.next();
        if (brace.text != "{") throw tok.error(brace, "'{' after " + quoted(j.name));
        joints.push_back(std::move(j));
        stack.push_back(static_cast<int>(joints.size() - 1));
      } else if (iequal(kw.text, "OFFSET")) {
        if (stack.empty()) throw tok.error(kw, "'ROOT'");
        Joint& j = joints[static_cast<std::size_t>(stack.back())];
        if (j.has_offset) throw tok.error(kw, "one OFFSET per joint ('" + j.name + "' has two)");
        for (int c = 0; c < 3; ++c) j.offset[c] = tok.number("an OFFSET component");
        j.has_offset = true;
      } else if (iequal(kw.text, "CHANNELS")) {
        if (stack.empty()) throw tok.error(kw, "'ROOT'");
        Joint& j = joints[static_cast<std::size_t>(stack.back())];
        if (j.end_site) throw tok.error(kw, "'OFFSET' or '}' inside an End Site");
        if (!j.channels.empty()) throw tok.error(kw, "one CHANNELS line per joint ('" + j.name + "' has two)");
        const Token nt = tok.next();
        double n = 0;
        if (nt.text.empty() || parse_number(nt.text, n) != Num::Value || n < 0 || n > 6 || std::floor(n) != n) {
          throw tok.error(nt, "a channel count 0..6 after CHANNELS");
        }
        bool seen[6] = {false, false, false, false, false, false};
        for (int c = 0; c < static_cast<int>(n); ++c) {
          const Token ct = tok.next();
          Channel ch{};
          if (!channel_from(ct.text, ch)) {
            throw tok.error(ct, "a channel name (Xposition, Yposition, Zposition, Xrotation, Yrotation, Zrotation)");
          }
          if (seen[ch]) throw tok.error(ct, "each channel at most once per joint");
          seen[ch] = true;
          j.channels.push_back(ch);
        }
        j.first_channel = channel_count;
        channel_count += j.channels.size();
      } else if (kw.text == "}") {
        if (stack.empty()) throw tok.error(kw, "'ROOT' or 'MOTION'");
        const Joint& j = joints[static_cast<std::size_t>(stack.back())];
        if (!j.has_offset) throw tok.error(kw, "an OFFSET in '" + j.name + "' before its '}'");
        stack.pop_back();
        if (stack.empty()) break;
      } else {
        throw tok.error(kw, stack.empty() ? "'ROOT'" : "'JOINT', 'End Site', 'OFFSET', 'CHANNELS' or '}'");
      }
      kw = tok.next();
    }
  }

  // ---- MOTION header
  double frames_d = 0;
  {
    Token t = tok.next();
    if (iequal(t.text, "Frames")) {  // "Frames :" with a space
      const Token c = tok.next();
      if (c.text != ":") throw tok.error(c, "':' after 'Frames'");
    } else if (!iequal(t.text, "Frames:")) {
      throw tok.error(t, "'Frames:' after MOTION");
    }
    t = tok.next();
    if (t.text.empty() || parse_number(t.text, frames_d) != Num::Value || frames_d < 0 ||
        std::floor(frames_d) != frames_d || frames_d > 1e9) {
      throw tok.error(t, "a whole frame count >= 0 after 'Frames:'");
    }
    t = tok.next();
    if (!iequal(t.text, "Frame")) throw tok.error(t, "'Frame Time:' after the frame count");
    t = tok.next();
    if (iequal(t.text, "Time")) {
      const Token c = tok.next();
      if (c.text != ":") throw tok.error(c, "':' after 'Frame Time'");
    } else if (!iequal(t.text, "Time:")) {
      throw tok.error(t, "'Frame Time:' after the frame count");
    }
  }
  const Token ft_tok = tok.next();
  double frame_time = 0;
  if (ft_tok.text.empty() || parse_number(ft_tok.text, frame_time) != Num::Value || !(frame_time > 0) ||
      !std::isfinite(1.0 / frame_time)) {
    throw tok.error(ft_tok, "a positive Frame Time in seconds");
  }
  const auto nf = static_cast<std::size_t>(frames_d);
  const std::size_t nj = joints.size();
  if (nf > 0 && channel_count == 0) {
    throw ParseError::at_line(name, tok.line_no(ft_tok),
                              "expected CHANNELS in the hierarchy for a motion of " + std::to_string(nf) + " frames");
  }
  // The rest of the Frame Time line must be empty; frame lines follow.
  if (!tok.rest_of_line().empty()) {
    throw ParseError::at_line(name, tok.line_no(ft_tok), "expected nothing after the Frame Time on its line");
  }

  RawMotion m;
  m.source = std::string(name);
  {
    std::ostringstream os;
    os << "BVH units x " << fmt(unit_to_m) << " m (factor given by the caller)";
    m.source_units = os.str();
  }
  m.rate_hz = 1.0 / frame_time;
  for (const auto& j : joints) m.labels.push_back(j.name);
  const auto np = static_cast<Eigen::Index>(nj);

  // Frame lines: count the non-blank ones first, so a header that promises more frames than the
  // file holds is rejected before anything is allocated.
  std::vector<std::size_t> frame_lines;
  frame_lines.reserve(std::min<std::size_t>(nf, lines.size()));
  for (std::size_t i = ft_tok.line + 1; i < lines.size(); ++i) {
    const auto l = lines[i];
    if (std::all_of(l.begin(), l.end(), is_blank)) continue;
    if (frame_lines.size() == nf) {
      m.warnings.push_back("the file holds lines after the " + std::to_string(nf) +
                           " frames Frames declares (from line " + std::to_string(i + 1) + "); they were ignored");
      break;
    }
    frame_lines.push_back(i);
  }
  if (frame_lines.size() < nf) {
    throw ParseError::at_line(name, lines.size() + 1,
                              "expected " + std::to_string(nf) + " frame lines (Frames:), the file ends after " +
                                  std::to_string(frame_lines.size()) + " (truncated?)");
  }

  m.xyz.setZero(static_cast<Eigen::Index>(nf), 3 * np);
  m.missing.setConstant(static_cast<Eigen::Index>(nf), np, false);

  const Eigen::Matrix3d P = detail::skeletal_output_matrix(options.axes, unit_to_m);  // out = P * in
  const bool replace = options.position_channels == BvhPositionChannels::replace_offset;
  constexpr double deg = std::numbers::pi / 180.0;

  std::vector<double> values(channel_count);
  std::vector<Eigen::Matrix3d> R(nj);
  std::vector<Eigen::Vector3d> p(nj);
  std::vector<char> bad(nj);
  for (std::size_t f = 0; f < nf; ++f) {
    const std::size_t li = frame_lines[f];
    const auto l = lines[li];
    std::size_t k = 0, i = 0;
    bool nonfinite = false;
    while (true) {
      while (i < l.size() && is_blank(l[i])) ++i;
      if (i >= l.size()) break;
      std::size_t e = i;
      while (e < l.size() && !is_blank(l[e])) ++e;
      const auto t = l.substr(i, e - i);
      if (k >= channel_count) {
        throw ParseError::at_line(name, li + 1, "expected " + std::to_string(channel_count) +
                                                    " channel values in frame " + std::to_string(f + 1) +
                                                    ", found more (" + quoted(t) + " ...)");
      }
      double v = 0;
      const Num r = parse_number(t, v);
      if (r == Num::Bad) {
        throw ParseError::at_line(name, li + 1, "expected a number for channel " + std::to_string(k + 1) +
                                                    " of frame " + std::to_string(f + 1) + ", found " + quoted(t));
      }
      if (r == Num::NonFinite) {
        nonfinite = true;
        v = std::numeric_limits<double>::quiet_NaN();
      }
      values[k++] = v;
      i = e;
    }
    if (k < channel_count) {
      throw ParseError::at_line(name, li + 1, "expected " + std::to_string(channel_count) +
                                                  " channel values in frame " + std::to_string(f + 1) +
                                                  ", found " + std::to_string(k));
    }
    const auto fr = static_cast<Eigen::Index>(f);
    for (std::size_t jx = 0; jx < nj; ++jx) {
      const Joint& j = joints[jx];
      Eigen::Vector3d t = j.offset;
      Eigen::Matrix3d Rl = Eigen::Matrix3d::Identity();
      bool b = j.parent >= 0 && bad[static_cast<std::size_t>(j.parent)] != 0;
      for (std::size_t c = 0; c < j.channels.size(); ++c) {
        const double v = values[j.first_channel + c];
        if (nonfinite && !std::isfinite(v)) {
          b = true;
          continue;
        }
        const Channel ch = j.channels[c];
        if (ch <= Zpos) {
          if (replace) {
            t[ch] = v;
          } else {
            t[ch] += v;
          }
        } else {
          const double a = std::fmod(v, 360.0) * deg;
          const double ca = std::cos(a), sa = std::sin(a);
          Eigen::Matrix3d Rc;
          switch (ch) {
            case Xrot: Rc << 1, 0, 0, 0, ca, -sa, 0, sa, ca; break;
            case Yrot: Rc << ca, 0, sa, 0, 1, 0, -sa, 0, ca; break;
            default: Rc << ca, -sa, 0, sa, ca, 0, 0, 0, 1; break;
          }
          Rl = Rl * Rc;
        }
      }
      if (j.parent < 0) {
        p[jx] = t;
        R[jx] = Rl;
      } else {
        const auto pj = static_cast<std::size_t>(j.parent);
        p[jx] = p[pj] + R[pj] * t;
        R[jx] = R[pj] * Rl;
      }
      const Eigen::Vector3d out = P * p[jx];
      if (!out.allFinite()) b = true;
      bad[jx] = b ? 1 : 0;
      const auto col = 3 * static_cast<Eigen::Index>(jx);
      if (b) {
        m.missing(fr, static_cast<Eigen::Index>(jx)) = true;
      } else {
        m.xyz(fr, col) = out.x();
        m.xyz(fr, col + 1) = out.y();
        m.xyz(fr, col + 2) = out.z();
      }
    }
  }
  return m;
}

RawMotion read_bvh(const std::string& path, double unit_to_m, const BvhOptions& options) {
  const auto bytes = detail::read_file_bytes(path);
  const std::string_view text(reinterpret_cast<const char*>(bytes.data()), bytes.size());
  return read_bvh_text(text, path, unit_to_m, options);
}

}  // namespace mopred::io
