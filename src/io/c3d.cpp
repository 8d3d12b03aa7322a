// C3D reader and writer (see include/mopred/io/c3d.hpp and docs/formats.md).
//
// Layout reminders (C3D User Guide, www.c3d.org): the file is made of 512-byte blocks. Block 1 is
// the header; byte 0 holds the block number (1-based) of the parameter section, byte 1 the key
// 0x50. The parameter section starts with 4 bytes (reserved, reserved, block count, processor
// type 83+n) followed by group and parameter records. The 3D/analog data start at block
// DATA_START; each frame holds POINT:USED x (X, Y, Z, residual word) followed by the analog
// samples of that frame, as int16 (POINT:SCALE > 0) or float (POINT:SCALE < 0). All multi-byte
// values use the processor's byte order and, for DEC, VAX F-floats.
#include "mopred/io/c3d.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <limits>
#include <map>
#include <optional>
#include <sstream>

#include "detail/file_util.hpp"
#include "detail/text_util.hpp"

namespace mopred::io {
namespace {

using detail::trim;
using detail::unit_factor;
using detail::upper;

constexpr std::uint64_t kBlock = 512;

enum class Processor { Intel, Dec, Mips };

std::string hex_byte(unsigned v) {
  static const char* digits = "0123456789abcdef";
  std::string s = "0x";
  s += digits[(v >> 4) & 0xF];
  s += digits[v & 0xF];
  return s;
}

// Bounds-checked access to the bytes of a C3D file. Every read names what it expected so an
// out-of-range read becomes a ParseError at the offset where the file ends.
class Bytes {
 public:
  Bytes(std::span<const std::uint8_t> data, const std::string& name) : d_(data), name_(name) {}

  [[nodiscard]] std::uint64_t size() const noexcept { return d_.size(); }
  void set_processor(Processor p) noexcept { proc_ = p; }
  [[nodiscard]] Processor processor() const noexcept { return proc_; }

  [[noreturn]] void fail(std::uint64_t offset, const std::string& detail) const {
    throw ParseError::at_byte(name_, offset, detail);
  }

  void need(std::uint64_t offset, std::uint64_t n, const char* what) const {
    if (offset > d_.size() || n > d_.size() - offset) {
      fail(std::min<std::uint64_t>(offset, d_.size()),
           std::string("expected ") + what + " (" + std::to_string(n) + " bytes at byte " +
               std::to_string(offset) + ") but the file ends at byte " +
               std::to_string(d_.size()));
    }
  }

  [[nodiscard]] std::uint8_t u8(std::uint64_t off, const char* what) const {
    need(off, 1, what);
    return d_[off];
  }
  [[nodiscard]] std::int8_t i8(std::uint64_t off, const char* what) const {
    return static_cast<std::int8_t>(u8(off, what));
  }
  [[nodiscard]] std::uint16_t u16(std::uint64_t off, const char* what) const {
    need(off, 2, what);
    return raw_u16(off);
  }
  [[nodiscard]] std::int16_t i16(std::uint64_t off, const char* what) const {
    return static_cast<std::int16_t>(u16(off, what));
  }
  // A 4-byte float in the processor's format, as double; NaN for a VAX reserved operand.
  [[nodiscard]] double f32(std::uint64_t off, const char* what) const {
    need(off, 4, what);
    return raw_f32(off);
  }
  [[nodiscard]] std::string chars(std::uint64_t off, std::uint64_t n, const char* what) const {
    need(off, n, what);
    return std::string(reinterpret_cast<const char*>(d_.data() + off), n);
  }

  // Unchecked versions, for the data section after one global bounds check.
  [[nodiscard]] std::uint16_t raw_u16(std::uint64_t off) const noexcept {
    const unsigned b0 = d_[off], b1 = d_[off + 1];
    return static_cast<std::uint16_t>(proc_ == Processor::Mips ? (b0 << 8) | b1 : (b1 << 8) | b0);
  }
  [[nodiscard]] double raw_f32(std::uint64_t off) const noexcept {
    const std::uint32_t b0 = d_[off], b1 = d_[off + 1], b2 = d_[off + 2], b3 = d_[off + 3];
    switch (proc_) {
      case Processor::Intel:
        return static_cast<double>(std::bit_cast<float>(b0 | (b1 << 8) | (b2 << 16) | (b3 << 24)));
      case Processor::Mips:
        return static_cast<double>(std::bit_cast<float>((b0 << 24) | (b1 << 16) | (b2 << 8) | b3));
      case Processor::Dec: {
        // VAX F-float: two little-endian 16-bit words, the high word (sign, 8-bit exponent with
        // bias 128, top 7 fraction bits) first; value = 0.1f x 2^(e-128) = 1.f x 2^(e-129).
        const std::uint32_t w = b2 | (b3 << 8) | (b0 << 16) | (b1 << 24);
        const std::uint32_t sign = w >> 31, exponent = (w >> 23) & 0xFFu, fraction = w & 0x7FFFFFu;
        if (exponent == 0) {
          return sign ? std::numeric_limits<double>::quiet_NaN() : 0.0;  // reserved operand / 0
        }
        const double mant = 1.0 + static_cast<double>(fraction) / 8388608.0;
        const double v = std::ldexp(mant, static_cast<int>(exponent) - 129);
        return sign ? -v : v;
      }
    }
    return 0.0;
  }

 private:
  std::span<const std::uint8_t> d_;
  const std::string& name_;
  Processor proc_ = Processor::Intel;
};

struct Param {
  int group_id = 0;
  std::string name;          // upper case
  int type = 0;              // -1 char, 1 byte, 2 int16, 4 float
  std::vector<int> dims;
  std::uint64_t record_offset = 0;
  std::uint64_t data_offset = 0;
  std::uint64_t count = 1;   // number of elements (product of dims)
};

class Parameters {
 public:
  Parameters(const Bytes& bytes, std::uint64_t start, std::uint64_t limit,
             std::vector<std::string>& warnings)
      : b_(bytes) {
    walk(start, limit, warnings);
  }

  [[nodiscard]] const Param* find(const std::string& group, const std::string& name) const {
    const auto g = group_ids_.find(group);
    if (g == group_ids_.end()) return nullptr;
    const auto it = params_.find({g->second, name});
    return it == params_.end() ? nullptr : &it->second;
  }

  // Element i of a numeric parameter as double (int16 as signed or, with `as_unsigned`, as
  // unsigned 16-bit), nullopt when absent or not numeric.
  [[nodiscard]] std::optional<double> number(const std::string& group, const std::string& name,
                                             std::uint64_t i = 0, bool as_unsigned = false) const {
    const Param* p = find(group, name);
    if (!p || i >= p->count) return std::nullopt;
    switch (p->type) {
      case 1: return static_cast<double>(b_.u8(p->data_offset + i, "a byte parameter value"));
      case 2: {
        const std::uint16_t u = b_.u16(p->data_offset + 2 * i, "an int16 parameter value");
        return as_unsigned ? static_cast<double>(u)
                           : static_cast<double>(static_cast<std::int16_t>(u));
      }
      case 4: return b_.f32(p->data_offset + 4 * i, "a float parameter value");
      default: return std::nullopt;
    }
  }

  // The strings of a character parameter: dims[0] is the length, the rest the count.
  [[nodiscard]] std::vector<std::string> strings(const Param& p) const {
    std::vector<std::string> out;
    if (p.type != -1) return out;
    if (p.dims.empty()) {
      out.push_back(b_.chars(p.data_offset, 1, "a character parameter value"));
      return out;
    }
    const auto len = static_cast<std::uint64_t>(p.dims[0]);
    if (len == 0) return out;
    const std::uint64_t n = p.count / len;
    for (std::uint64_t i = 0; i < n; ++i) {
      out.emplace_back(trim(b_.chars(p.data_offset + i * len, len, "a character parameter value")));
    }
    return out;
  }

  [[nodiscard]] std::string where(const Param& p) const {
    return "parameter " + group_name(p.group_id) + ":" + p.name + " (record at byte " +
           std::to_string(p.record_offset) + ")";
  }

 private:
  [[nodiscard]] std::string group_name(int id) const {
    for (const auto& [n, gid] : group_ids_) {
      if (gid == id) return n;
    }
    return "group" + std::to_string(id);
  }

  void walk(std::uint64_t start, std::uint64_t limit, std::vector<std::string>& warnings) {
    std::uint64_t pos = start;
    const auto stop = [&](const std::string& why) {
      warnings.push_back("C3D parameter section: " + why + "; parameters from byte " +
                         std::to_string(pos) + " on are ignored");
    };
    std::map<int, std::string> group_names;
    while (true) {
      if (pos + 2 > limit) {
        if (pos < limit) stop("no end marker before byte " + std::to_string(limit));
        break;
      }
      const int name_len = std::abs(static_cast<int>(b_.i8(pos, "a parameter name length")));
      const int gid = b_.i8(pos + 1, "a parameter group id");
      if (name_len == 0) break;  // end of the parameter section
      if (gid == 0) {
        stop("a record with group id 0 at byte " + std::to_string(pos));
        break;
      }
      const std::uint64_t off_pos = pos + 2 + static_cast<std::uint64_t>(name_len);
      if (off_pos + 2 > limit) {
        stop("a record runs past byte " + std::to_string(limit));
        break;
      }
      const std::string name = upper(b_.chars(pos + 2, static_cast<std::uint64_t>(name_len), "a parameter name"));
      const int off = b_.i16(off_pos, "a parameter offset");
      bool last = off == 0;
      std::uint64_t next = off_pos + static_cast<std::uint64_t>(std::max(off, 0));
      if (off < 0 || (!last && next > limit)) {
        // A broken offset field (seen: written in the wrong byte order). Accept the record if
        // its own structure (type, dimensions, data, description) fits before the limit.
        const auto end = structural_end(off_pos, gid < 0, limit);
        if (!end) {
          stop("the record at byte " + std::to_string(pos) + " (" + name + ") has offset " +
               std::to_string(off) + ", pointing outside the section [" + std::to_string(start) +
               ", " + std::to_string(limit) + ")");
          break;
        }
        warnings.push_back("C3D parameter record at byte " + std::to_string(pos) + " (" + name +
                           ") has an invalid offset " + std::to_string(off) +
                           "; its end was taken from its own structure (byte " +
                           std::to_string(*end) + ")");
        next = *end;
        last = false;
      }
      const std::uint64_t rec_end = last ? limit : next;
      if (gid < 0) {
        group_names.emplace(-gid, name);
      } else {
        Param p;
        p.group_id = gid;
        p.name = name;
        p.record_offset = pos;
        bool ok = off_pos + 4 <= rec_end;
        if (ok) {
          p.type = b_.i8(off_pos + 2, "a parameter type");
          const int nd = b_.u8(off_pos + 3, "a parameter dimension count");
          ok = (p.type == -1 || p.type == 1 || p.type == 2 || p.type == 4) &&
               off_pos + 4 + static_cast<std::uint64_t>(nd) <= rec_end;
          if (ok) {
            for (int i = 0; i < nd; ++i) {
              const int dim = b_.u8(off_pos + 4 + static_cast<std::uint64_t>(i), "a parameter dimension");
              p.dims.push_back(dim);
              p.count *= static_cast<std::uint64_t>(dim);
            }
            p.data_offset = off_pos + 4 + static_cast<std::uint64_t>(nd);
            const std::uint64_t data_len = p.count * static_cast<std::uint64_t>(std::abs(p.type));
            ok = p.data_offset + data_len <= rec_end;
          }
        }
        if (!ok) {
          if (last || rec_end == limit) {
            stop("the record at byte " + std::to_string(pos) + " (" + name +
                 ") runs past the end of the section at byte " + std::to_string(limit));
            break;
          }
          warnings.push_back("C3D parameter " + name + " at byte " + std::to_string(pos) +
                             ": its type/dimensions do not fit before the next record at byte " +
                             std::to_string(next) + "; ignored");
        } else {
          raw_.push_back(p);
        }
      }
      if (last) break;
      pos = next;
    }
    for (const auto& [id, n] : group_names) group_ids_.emplace(n, id);
    for (auto& p : raw_) params_.emplace(std::make_pair(p.group_id, p.name), p);  // first wins
  }

  // End of a record from its contents (after the offset field at `off_pos`), if within `limit`.
  [[nodiscard]] std::optional<std::uint64_t> structural_end(std::uint64_t off_pos, bool is_group,
                                                           std::uint64_t limit) const {
    std::uint64_t p = off_pos + 2;
    if (!is_group) {
      if (p + 2 > limit) return std::nullopt;
      const int type = b_.i8(p, "a parameter type");
      const std::uint64_t nd = b_.u8(p + 1, "a parameter dimension count");
      if (type != -1 && type != 1 && type != 2 && type != 4) return std::nullopt;
      if (p + 2 + nd > limit) return std::nullopt;
      std::uint64_t count = 1;
      for (std::uint64_t i = 0; i < nd; ++i) count *= b_.u8(p + 2 + i, "a parameter dimension");
      p += 2 + nd + count * static_cast<std::uint64_t>(std::abs(type));
    }
    if (p + 1 > limit) return std::nullopt;
    p += 1 + static_cast<std::uint64_t>(b_.u8(p, "a description length"));
    if (p > limit) return std::nullopt;
    return p;
  }

  const Bytes& b_;
  std::vector<Param> raw_;
  std::map<std::string, int> group_ids_;
  std::map<std::pair<int, std::string>, Param> params_;
};

}  // namespace

RawMotion read_c3d_bytes(std::span<const std::uint8_t> data, const std::string& name) {
  Bytes b(data, name);
  RawMotion m;
  m.source = name;

  if (b.size() < kBlock) {
    b.fail(b.size(), "expected a 512-byte C3D header, the file has " + std::to_string(b.size()) +
                         " bytes");
  }
  const unsigned param_block = b.u8(0, "the parameter block number");
  const unsigned key = b.u8(1, "the C3D key");
  if (key != 0x50) b.fail(1, "expected the C3D key 0x50, found " + hex_byte(key));
  if (param_block < 2) {
    b.fail(0, "expected the parameter section block number (>= 2), found " +
                  std::to_string(param_block));
  }
  const std::uint64_t param_off = (param_block - 1) * kBlock;
  b.need(param_off, 4, "the 4-byte parameter section header");
  const unsigned proc_byte = b.u8(param_off + 3, "the processor type");
  switch (proc_byte) {
    case 84: b.set_processor(Processor::Intel); break;
    case 85: b.set_processor(Processor::Dec); break;
    case 86: b.set_processor(Processor::Mips); break;
    default:
      b.fail(param_off + 3, "expected processor type 84 (Intel), 85 (DEC) or 86 (SGI/MIPS), found " +
                                std::to_string(proc_byte));
  }

  // Header words (processor byte order).
  const std::uint16_t h_points = b.u16(2, "header word 2 (points)");
  const std::uint16_t h_analog = b.u16(4, "header word 3 (analog values per frame)");
  const std::uint16_t h_first = b.u16(6, "header word 4 (first frame)");
  const std::uint16_t h_last = b.u16(8, "header word 5 (last frame)");
  const double h_scale = b.f32(12, "header scale");
  const std::uint16_t h_data_start = b.u16(16, "header word 9 (data start block)");
  const double h_rate = b.f32(20, "header frame rate");

  const bool h_data_ok = h_data_start > param_block &&
                         (static_cast<std::uint64_t>(h_data_start) - 1) * kBlock <= b.size();
  const std::uint64_t limit =
      h_data_ok ? (static_cast<std::uint64_t>(h_data_start) - 1) * kBlock : b.size();
  Parameters params(b, param_off + 4, limit, m.warnings);

  // Points.
  std::uint64_t n_points = h_points;
  if (const auto used = params.number("POINT", "USED", 0, true)) {
    if (static_cast<std::uint64_t>(*used) != n_points) {
      m.warnings.push_back("POINT:USED " + detail::fmt(*used) + " disagrees with the header (" +
                           std::to_string(h_points) + "); using POINT:USED");
    }
    n_points = static_cast<std::uint64_t>(*used);
  }

  // Scale and storage.
  double scale = h_scale;
  const Param* scale_p = params.find("POINT", "SCALE");
  if (const auto s = params.number("POINT", "SCALE")) scale = *s;
  if (!std::isfinite(scale) || scale == 0.0) {
    b.fail(scale_p ? scale_p->data_offset : 12,
           "expected a finite non-zero POINT:SCALE, found " + detail::fmt(scale));
  }
  const bool is_float = scale < 0.0;
  const std::uint64_t word = is_float ? 4 : 2;

  // Rate.
  double rate = h_rate;
  const Param* rate_p = params.find("POINT", "RATE");
  if (const auto r = params.number("POINT", "RATE")) rate = *r;
  if (!std::isfinite(rate) || rate <= 0.0) {
    b.fail(rate_p ? rate_p->data_offset : 20,
           "expected a positive POINT:RATE (or header frame rate), found " + detail::fmt(rate));
  }
  m.rate_hz = rate;

  // Data start: the header word unless it is unusable, then POINT:DATA_START.
  std::uint64_t data_block = h_data_start;
  const auto p_data = params.number("POINT", "DATA_START", 0, true);
  if (!h_data_ok) {
    if (!p_data || *p_data <= param_block) {
      b.fail(16, "expected a data start block after the parameter section (block " +
                     std::to_string(param_block) + "), header has " +
                     std::to_string(h_data_start) + " and POINT:DATA_START " +
                     (p_data ? detail::fmt(*p_data) : std::string("is absent")));
    }
    data_block = static_cast<std::uint64_t>(*p_data);
  } else if (p_data && *p_data > 0 && static_cast<std::uint64_t>(*p_data) != data_block) {
    m.warnings.push_back("POINT:DATA_START " + detail::fmt(*p_data) +
                         " disagrees with the header (" + std::to_string(h_data_start) +
                         "); using the header");
  }
  const std::uint64_t data_off = (data_block - 1) * kBlock;

  // Analog values per frame: header word 3; ANALOG:USED x (ANALOG:RATE / POINT:RATE) if the
  // header's value does not fit the file and that one does.
  std::uint64_t analog = h_analog;
  std::optional<std::uint64_t> analog_p;
  if (const auto used = params.number("ANALOG", "USED", 0, true)) {
    const auto arate = params.number("ANALOG", "RATE");
    double ratio = arate && std::isfinite(*arate) && *arate > 0 ? std::round(*arate / rate) : 1.0;
    if (*used == 0) ratio = 0;
    if (ratio >= 0 && ratio < 65536) analog_p = static_cast<std::uint64_t>(*used * ratio);
  }

  // Frame count.
  const std::uint64_t n_hdr = h_last >= h_first ? static_cast<std::uint64_t>(h_last - h_first) + 1 : 0;
  std::uint64_t n_frames = n_hdr;
  const auto s0 = params.number("TRIAL", "ACTUAL_START_FIELD", 0, true);
  const auto s1 = params.number("TRIAL", "ACTUAL_START_FIELD", 1, true);
  const auto e0 = params.number("TRIAL", "ACTUAL_END_FIELD", 0, true);
  const auto e1 = params.number("TRIAL", "ACTUAL_END_FIELD", 1, true);
  std::optional<std::uint64_t> n_trial;
  if (s0 && s1 && e0 && e1) {
    const auto st = static_cast<std::uint64_t>(*s0) + 65536 * static_cast<std::uint64_t>(*s1);
    const auto en = static_cast<std::uint64_t>(*e0) + 65536 * static_cast<std::uint64_t>(*e1);
    if (en >= st) n_trial = en - st + 1;
  }
  std::optional<std::uint64_t> n_float;  // POINT:FRAMES stored as float, or POINT:LONG_FRAMES
  for (const char* pname : {"FRAMES", "LONG_FRAMES"}) {
    const Param* fp = params.find("POINT", pname);
    if (fp && fp->type == 4) {
      const auto v = params.number("POINT", pname);
      if (v && std::isfinite(*v) && *v > 65535 && *v < 4.3e9) n_float = static_cast<std::uint64_t>(*v);
    }
  }
  bool frames_from_size = false;
  if (n_trial && *n_trial > 65535) {
    n_frames = *n_trial;
  } else if (n_float) {
    n_frames = *n_float;
  } else if (h_last == 65535) {
    frames_from_size = true;  // header saturated and nothing else holds the count
  }

  const auto frame_bytes_for = [&](std::uint64_t a) { return (4 * n_points + a) * word; };
  const auto fits = [&](std::uint64_t a, std::uint64_t n) {
    return data_off <= b.size() && n * frame_bytes_for(a) <= b.size() - data_off;
  };
  if (analog_p && *analog_p != analog) {
    if (!fits(analog, n_frames) && fits(*analog_p, n_frames)) {
      m.warnings.push_back("header analog values per frame (" + std::to_string(analog) +
                           ") do not fit the file; using ANALOG:USED x ANALOG:RATE/POINT:RATE = " +
                           std::to_string(*analog_p));
      analog = *analog_p;
    } else {
      m.warnings.push_back("ANALOG:USED x ANALOG:RATE/POINT:RATE = " + std::to_string(*analog_p) +
                           " disagrees with the header (" + std::to_string(analog) +
                           " analog values per frame); using the header");
    }
  }
  const std::uint64_t frame_bytes = frame_bytes_for(analog);
  if (data_off > b.size()) {
    b.fail(b.size(), "expected the data section at byte " + std::to_string(data_off) +
                         " (block " + std::to_string(data_block) + ") but the file ends at byte " +
                         std::to_string(b.size()));
  }
  if (n_frames > static_cast<std::uint64_t>(std::numeric_limits<int>::max())) {
    b.fail(8, "expected at most 2^31-1 frames, the header/TRIAL parameters give " +
                  std::to_string(n_frames));
  }
  const std::uint64_t available = frame_bytes == 0 ? n_frames : (b.size() - data_off) / frame_bytes;
  if (frames_from_size) {
    const std::uint64_t padding = frame_bytes == 0 ? 0 : (kBlock - 1) / frame_bytes;
    if (available > n_hdr + padding) {
      n_frames = available;
      // Drop all-zero frames that lie in the padding of the last block.
      const auto all_zero = [&](std::uint64_t off) {
        for (std::uint64_t i = 0; i < frame_bytes; ++i) {
          if (b.u8(off + i, "a data byte") != 0) return false;
        }
        return true;
      };
      while (n_frames > n_hdr) {
        const std::uint64_t off = data_off + (n_frames - 1) * frame_bytes;
        if (off + kBlock < b.size() || !all_zero(off)) break;
        --n_frames;
      }
      m.warnings.push_back("header last frame is 65535 (saturated) and no TRIAL:ACTUAL_END_FIELD; "
                           "frame count " + std::to_string(n_frames) + " taken from the file size");
    }
  }
  if (n_frames > available) {
    // A header that promises more frames than the file holds: read the complete frames and say
    // so (vendor test files are often cut short); nothing at all is an error.
    const std::string detail = "expected " + std::to_string(n_frames) + " frames of " +
                               std::to_string(frame_bytes) + " bytes from byte " +
                               std::to_string(data_off) + " (to byte " +
                               std::to_string(data_off + n_frames * frame_bytes) +
                               ") but the file ends at byte " + std::to_string(b.size()) +
                               " (" + std::to_string(available) + " complete frames)";
    if (available == 0) b.fail(b.size(), detail);
    m.warnings.push_back("truncated data section: " + detail + "; read " +
                         std::to_string(available) + " frames");
    n_frames = available;
  }

  // Units.
  double factor = 1e-3;
  m.source_units = "mm";
  if (const Param* up = params.find("POINT", "UNITS")) {
    std::string u;
    for (const auto& s : params.strings(*up)) {
      if (!s.empty()) {
        u = s;
        break;
      }
    }
    if (u.empty()) {
      m.warnings.push_back("POINT:UNITS is empty; assuming mm");
    } else {
      factor = unit_factor(u);
      if (factor == 0.0) {
        b.fail(up->data_offset, "expected POINT:UNITS mm, cm, dm or m, found '" + u + "'");
      }
      m.source_units = u;
    }
  } else {
    m.warnings.push_back("no POINT:UNITS; assuming mm");
  }

  // Labels: POINT:LABELS, then LABELS2, LABELS3, ...
  std::vector<std::string> labels;
  for (int k = 1; labels.size() < n_points; ++k) {
    const std::string pname = k == 1 ? "LABELS" : "LABELS" + std::to_string(k);
    const Param* lp = params.find("POINT", pname);
    if (!lp) break;
    for (auto& s : params.strings(*lp)) {
      if (labels.size() == n_points) break;
      labels.push_back(std::move(s));
    }
  }
  if (labels.size() < n_points) {
    m.warnings.push_back("POINT:LABELS holds " + std::to_string(labels.size()) + " labels for " +
                         std::to_string(n_points) + " points; the others are named point_<n>");
    while (labels.size() < n_points) labels.push_back("point_" + std::to_string(labels.size() + 1));
  }
  m.labels = std::move(labels);

  // Data.
  const auto nf = static_cast<Eigen::Index>(n_frames);
  const auto np = static_cast<Eigen::Index>(n_points);
  m.xyz.setZero(nf, 3 * np);
  m.missing.setConstant(nf, np, false);
  for (Eigen::Index f = 0; np > 0 && f < nf; ++f) {
    const std::uint64_t frame_off = data_off + static_cast<std::uint64_t>(f) * frame_bytes;
    for (Eigen::Index p = 0; p < np; ++p) {
      const std::uint64_t off = frame_off + static_cast<std::uint64_t>(p) * 4 * word;
      double v[4];
      for (std::uint64_t c = 0; c < 4; ++c) {
        if (is_float) {
          v[c] = b.raw_f32(off + 4 * c);
        } else {
          v[c] = static_cast<double>(static_cast<std::int16_t>(b.raw_u16(off + 2 * c)));
        }
      }
      bool missing = !(v[3] >= 0.0);  // residual < 0 (or NaN): invalid sample
      double x[3];
      for (int c = 0; c < 3; ++c) {
        x[c] = (is_float ? v[c] : v[c] * scale) * factor;
        if (!std::isfinite(x[c])) missing = true;
      }
      if (missing) {
        m.missing(f, p) = true;
      } else {
        for (int c = 0; c < 3; ++c) m.xyz(f, 3 * p + c) = x[c];
      }
    }
  }
  return m;
}

RawMotion read_c3d(const std::string& path) {
  const auto bytes = detail::read_file_bytes(path);
  return read_c3d_bytes(bytes, path);
}

// ------------------------------------------------------------------------------------------
// Writer
namespace {

class ParamWriter {
 public:
  void group(int id, const std::string& name) {
    begin(-id, name);
    out_.push_back(0);  // description length
    end();
  }
  void int16s(int gid, const std::string& name, std::vector<int> dims, const std::vector<int>& values) {
    begin(gid, name);
    header(2, dims);
    for (int v : values) put16(static_cast<std::uint16_t>(v));
    out_.push_back(0);
    end();
  }
  void float32s(int gid, const std::string& name, std::vector<int> dims, const std::vector<float>& values) {
    begin(gid, name);
    header(4, dims);
    for (float v : values) put32(std::bit_cast<std::uint32_t>(v));
    out_.push_back(0);
    end();
  }
  void chars(int gid, const std::string& name, const std::vector<std::string>& values, int len) {
    begin(gid, name);
    if (values.size() == 1) {
      header(-1, {len});
    } else {
      header(-1, {len, static_cast<int>(values.size())});
    }
    for (const auto& s : values) {
      for (int i = 0; i < len; ++i) {
        out_.push_back(static_cast<std::uint8_t>(i < static_cast<int>(s.size()) ? s[static_cast<std::size_t>(i)] : ' '));
      }
    }
    out_.push_back(0);
    end();
  }
  // Finishes: the last record's offset becomes 0 (end of section). Returns the records.
  std::vector<std::uint8_t> finish() {
    if (last_offset_pos_) {
      out_[*last_offset_pos_] = 0;
      out_[*last_offset_pos_ + 1] = 0;
    }
    return out_;
  }

 private:
  void begin(int id, const std::string& name) {
    out_.push_back(static_cast<std::uint8_t>(name.size()));
    out_.push_back(static_cast<std::uint8_t>(static_cast<std::int8_t>(id)));
    out_.insert(out_.end(), name.begin(), name.end());
    offset_pos_ = out_.size();
    put16(0);
  }
  void header(int type, const std::vector<int>& dims) {
    out_.push_back(static_cast<std::uint8_t>(static_cast<std::int8_t>(type)));
    out_.push_back(static_cast<std::uint8_t>(dims.size()));
    for (int d : dims) out_.push_back(static_cast<std::uint8_t>(d));
  }
  void end() {
    const std::size_t off = out_.size() - offset_pos_;
    if (off > 32767) throw Error("C3D writer: a parameter record exceeds 32767 bytes");
    out_[offset_pos_] = static_cast<std::uint8_t>(off & 0xFF);
    out_[offset_pos_ + 1] = static_cast<std::uint8_t>(off >> 8);
    last_offset_pos_ = offset_pos_;
  }
  void put16(std::uint16_t v) {
    out_.push_back(static_cast<std::uint8_t>(v & 0xFF));
    out_.push_back(static_cast<std::uint8_t>(v >> 8));
  }
  void put32(std::uint32_t v) {
    for (int i = 0; i < 4; ++i) out_.push_back(static_cast<std::uint8_t>((v >> (8 * i)) & 0xFF));
  }

  std::vector<std::uint8_t> out_;
  std::size_t offset_pos_ = 0;
  std::optional<std::size_t> last_offset_pos_;
};

void put16_at(std::vector<std::uint8_t>& v, std::size_t off, std::uint16_t x) {
  v[off] = static_cast<std::uint8_t>(x & 0xFF);
  v[off + 1] = static_cast<std::uint8_t>(x >> 8);
}
void putf_at(std::vector<std::uint8_t>& v, std::size_t off, float x) {
  const auto u = std::bit_cast<std::uint32_t>(x);
  for (std::size_t i = 0; i < 4; ++i) v[off + i] = static_cast<std::uint8_t>((u >> (8 * i)) & 0xFF);
}

void check_writable(const RawMotion& m, const char* who) {
  const std::string w = who;
  const auto np = static_cast<Eigen::Index>(m.labels.size());
  if (m.xyz.cols() != 3 * np) {
    throw Error(w + ": xyz has " + std::to_string(m.xyz.cols()) + " columns, expected 3 x " +
                std::to_string(np) + " labels");
  }
  if (m.missing.rows() != m.xyz.rows() || m.missing.cols() != np) {
    throw Error(w + ": missing is " + std::to_string(m.missing.rows()) + " x " +
                std::to_string(m.missing.cols()) + ", expected " + std::to_string(m.xyz.rows()) +
                " x " + std::to_string(np));
  }
  if (!std::isfinite(m.rate_hz) || m.rate_hz <= 0.0) {
    throw Error(w + ": rate_hz must be positive and finite, got " + detail::fmt(m.rate_hz));
  }
  for (const auto& l : m.labels) {
    if (l.empty()) throw Error(w + ": empty marker label");
    if (l.front() == ' ' || l.back() == ' ') {
      throw Error(w + ": marker label '" + l + "' has leading or trailing blanks");
    }
    for (char c : l) {
      if (static_cast<unsigned char>(c) < 0x20 || c == 0x7F) {
        throw Error(w + ": marker label '" + l + "' holds a control character");
      }
    }
  }
}

}  // namespace

std::vector<std::uint8_t> write_c3d_bytes(const RawMotion& m) {
  check_writable(m, "write_c3d");
  const std::size_t np = m.labels.size();
  const auto nf = static_cast<std::uint64_t>(m.xyz.rows());
  if (np > 32767) throw Error("write_c3d: " + std::to_string(np) + " points, at most 32767");
  if (nf > 0xFFFFFFFFull) throw Error("write_c3d: too many frames");
  std::size_t label_len = 1;
  for (const auto& l : m.labels) {
    if (l.size() > 255) throw Error("write_c3d: marker label '" + l + "' is longer than 255 bytes");
    label_len = std::max(label_len, l.size());
  }
  const auto rate = static_cast<float>(m.rate_hz);
  if (!std::isfinite(rate) || rate <= 0.0f) {
    throw Error("write_c3d: rate_hz " + detail::fmt(m.rate_hz) + " does not fit a float");
  }

  // Parameter records; DATA_START is patched once the section size is known.
  const auto frames16 = static_cast<int>(std::min<std::uint64_t>(nf, 65535));
  const auto build = [&](int data_start) {
    ParamWriter pw;
    pw.group(1, "POINT");
    pw.group(2, "ANALOG");
    pw.group(3, "TRIAL");
    pw.int16s(1, "USED", {}, {static_cast<int>(np)});
    pw.int16s(1, "FRAMES", {}, {frames16});
    pw.int16s(1, "DATA_START", {}, {data_start});
    pw.float32s(1, "SCALE", {}, {-1.0f});
    pw.float32s(1, "RATE", {}, {rate});
    pw.chars(1, "UNITS", {"mm"}, 2);
    for (std::size_t k = 0; k * 255 < np || (np == 0 && k == 0); ++k) {
      const std::size_t b0 = k * 255, b1 = std::min(np, b0 + 255);
      std::vector<std::string> chunk(m.labels.begin() + static_cast<std::ptrdiff_t>(b0),
                                     m.labels.begin() + static_cast<std::ptrdiff_t>(b1));
      if (chunk.empty()) break;
      pw.chars(1, k == 0 ? "LABELS" : "LABELS" + std::to_string(k + 1), chunk,
               static_cast<int>(label_len));
    }
    pw.int16s(2, "USED", {}, {0});
    pw.float32s(2, "RATE", {}, {rate});
    pw.int16s(3, "ACTUAL_START_FIELD", {2}, {1, 0});
    pw.int16s(3, "ACTUAL_END_FIELD", {2},
              {static_cast<int>(nf & 0xFFFF), static_cast<int>((nf >> 16) & 0xFFFF)});
    return pw.finish();
  };
  std::vector<std::uint8_t> records = build(0);
  const std::size_t param_blocks = (4 + records.size() + 1 + kBlock - 1) / kBlock;
  if (param_blocks > 255) throw Error("write_c3d: the parameter section exceeds 255 blocks");
  const std::size_t data_start = 2 + param_blocks;
  if (data_start > 32767) throw Error("write_c3d: data start block out of range");
  records = build(static_cast<int>(data_start));

  const std::size_t frame_bytes = np * 16;
  const std::size_t data_bytes = frame_bytes * static_cast<std::size_t>(nf);
  const std::size_t total = ((data_start - 1) * kBlock + data_bytes + kBlock - 1) / kBlock * kBlock;
  std::vector<std::uint8_t> out(std::max<std::size_t>(total, (data_start - 1) * kBlock), 0);

  // Header.
  out[0] = 2;
  out[1] = 0x50;
  put16_at(out, 2, static_cast<std::uint16_t>(np));
  put16_at(out, 4, 0);
  put16_at(out, 6, 1);
  put16_at(out, 8, static_cast<std::uint16_t>(std::min<std::uint64_t>(nf, 65535)));
  put16_at(out, 10, 0);
  putf_at(out, 12, -1.0f);
  put16_at(out, 16, static_cast<std::uint16_t>(data_start));
  put16_at(out, 18, 0);
  putf_at(out, 20, rate);
  put16_at(out, 298, 12345);  // word 150: 4-character event labels supported (no events)

  // Parameter section.
  const std::size_t po = kBlock;
  out[po] = 1;
  out[po + 1] = 0x50;
  out[po + 2] = static_cast<std::uint8_t>(param_blocks);
  out[po + 3] = 84;
  std::copy(records.begin(), records.end(), out.begin() + static_cast<std::ptrdiff_t>(po + 4));

  // Data: float X, Y, Z in mm and residual 0 (valid) or -1 (missing).
  std::size_t off = (data_start - 1) * kBlock;
  for (Eigen::Index f = 0; f < m.xyz.rows(); ++f) {
    for (Eigen::Index p = 0; p < static_cast<Eigen::Index>(np); ++p) {
      bool missing = m.missing(f, p);
      float v[3];
      for (int c = 0; c < 3; ++c) {
        v[c] = static_cast<float>(m.xyz(f, 3 * p + c) * 1000.0);
        if (!std::isfinite(v[c])) missing = true;
      }
      for (int c = 0; c < 3; ++c) putf_at(out, off + 4 * static_cast<std::size_t>(c), missing ? 0.0f : v[c]);
      putf_at(out, off + 12, missing ? -1.0f : 0.0f);
      off += 16;
    }
  }
  return out;
}

void write_c3d(const RawMotion& motion, const std::string& path) {
  const auto bytes = write_c3d_bytes(motion);
  detail::write_file_bytes(path, bytes.data(), bytes.size());
}

}  // namespace mopred::io
