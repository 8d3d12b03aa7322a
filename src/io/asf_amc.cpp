// ASF/AMC reader (see include/mopred/io/asf_amc.hpp and docs/skeletal-formats.md).
//
// ASF:  :version / :name / :units (mass, length, angle deg|rad) / :documentation /
//       :root (order, axis, position, orientation) / :bonedata (begin id name direction length
//       axis dof limits ... end)* / :hierarchy (begin <parent> <child>... end)
// AMC:  '#' comments and ':' header lines, then per frame a line holding the frame number and
//       one line per bone with dofs: "<bone> <value>..."
#include "mopred/io/asf_amc.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <numbers>
#include <sstream>
#include <vector>

#include <Eigen/Geometry>

#include "detail/file_util.hpp"
#include "detail/skeletal_axes.hpp"
#include "detail/text_util.hpp"

namespace mopred::io {
namespace {

using detail::fmt;
using detail::is_blank;
using detail::lower;
using detail::quoted;

// Lines split into whitespace-separated tokens.
std::vector<std::vector<std::string_view>> tokenize(std::string_view text) {
  std::vector<std::vector<std::string_view>> lines;
  for (const std::string_view l : detail::split_lines(text)) {
    auto& toks = lines.emplace_back();
    std::size_t i = 0;
    while (i < l.size()) {
      while (i < l.size() && is_blank(l[i])) ++i;
      std::size_t e = i;
      while (e < l.size() && !is_blank(l[e])) ++e;
      if (e > i) toks.push_back(l.substr(i, e - i));
      i = e;
    }
  }
  return lines;
}

using detail::Num;
using detail::parse_number;

// Degrees of freedom of a bone: rotations about x, y, z, translations along x, y, z, length.
enum Dof : std::uint8_t { RX, RY, RZ, TX, TY, TZ, L };

bool dof_from(std::string_view s, Dof& d) {
  static const std::map<std::string, Dof> names = {{"rx", RX}, {"ry", RY}, {"rz", RZ}, {"tx", TX},
                                                   {"ty", TY}, {"tz", TZ}, {"l", L}};
  const auto it = names.find(lower(s));
  if (it == names.end()) return false;
  d = it->second;
  return true;
}

Eigen::Matrix3d axis_rotation(int axis, double a) {
  const double c = std::cos(a), s = std::sin(a);
  Eigen::Matrix3d r;
  switch (axis) {
    case 0: r << 1, 0, 0, 0, c, -s, 0, s, c; break;
    case 1: r << c, 0, s, 0, 1, 0, -s, 0, c; break;
    default: r << c, -s, 0, s, c, 0, 0, 0, 1; break;
  }
  return r;
}

// "XYZ" (any permutation, any case) -> axis indices, in application order.
bool axis_order(std::string_view s, int out[3]) {
  if (s.size() != 3) return false;
  bool seen[3] = {false, false, false};
  for (int i = 0; i < 3; ++i) {
    const int a = std::tolower(static_cast<unsigned char>(s[static_cast<std::size_t>(i)])) - 'x';
    if (a < 0 || a > 2 || seen[a]) return false;
    seen[a] = true;
    out[i] = a;
  }
  return true;
}

// Rotation applying angles[order[0]] first, then order[1], then order[2] (radians).
Eigen::Matrix3d euler(const double angles[3], const int order[3]) {
  return axis_rotation(order[2], angles[order[2]]) * axis_rotation(order[1], angles[order[1]]) *
         axis_rotation(order[0], angles[order[0]]);
}

struct Bone {
  std::string name;
  bool has_name = false, has_direction = false, has_length = false;
  Eigen::Vector3d direction = Eigen::Vector3d::Zero();
  double length = 0;
  Eigen::Matrix3d C = Eigen::Matrix3d::Identity();
  std::vector<Dof> dofs;
  int parent = -1;  // -1: the root; -2: not yet in the hierarchy
  std::size_t line = 0;
};

struct Skeleton {
  double angle_scale = std::numbers::pi / 180.0;  // ASF angle unit -> radians
  double length_unit = 1.0;                        // :units length, as declared
  std::vector<Dof> root_order = {TX, TY, TZ, RX, RY, RZ};
  Eigen::Vector3d root_position = Eigen::Vector3d::Zero();
  Eigen::Matrix3d root_C = Eigen::Matrix3d::Identity();
  std::vector<Bone> bones;
  std::vector<int> fk_order;  // bones, parents before children
};

Skeleton parse_asf(std::string_view text, const std::string& name) {
  const auto lines = tokenize(text);
  const auto fail = [&](std::size_t li, const std::string& detail) {
    return ParseError::at_line(name, li + 1, detail);
  };
  const auto number = [&](std::size_t li, std::string_view t, const std::string& what) {
    double v = 0;
    if (parse_number(t, v) != Num::Value) throw fail(li, "expected a finite number for " + what + ", found " + quoted(t));
    return v;
  };
  const auto need = [&](std::size_t li, std::size_t n, const std::string& what) {
    if (lines[li].size() < n + 1) {
      throw fail(li, "expected " + what + " after '" + std::string(lines[li][0]) + "'");
    }
  };
  Skeleton sk;
  std::map<std::string, int> index;
  std::string section;
  bool any_section = false, seen_bonedata = false, seen_hierarchy = false;
  double root_orientation[3] = {0, 0, 0};
  int root_axis[3] = {0, 1, 2};
  int block = 0;  // inside a bonedata / hierarchy begin ... end
  Bone bone;
  std::vector<std::array<double, 3>> axis_angles;  // per bone, in ASF angle units
  std::vector<std::array<int, 3>> axis_orders;
  std::array<double, 3> cur_axis{0, 0, 0};
  std::array<int, 3> cur_order{0, 1, 2};
  std::size_t limits_left = 0;
  for (std::size_t li = 0; li < lines.size(); ++li) {
    const auto& t = lines[li];
    if (t.empty() || t[0].front() == '#') continue;
    if (t[0].front() == ':') {
      if (block != 0) throw fail(li, "expected 'end' before the next section " + quoted(t[0]));
      section = lower(t[0]);
      any_section = true;
      static const char* known[] = {":version", ":name", ":units", ":documentation", ":root", ":bonedata", ":hierarchy"};
      if (std::find_if(std::begin(known), std::end(known), [&](const char* k) { return section == k; }) == std::end(known)) {
        throw fail(li, "expected an ASF section (:version, :name, :units, :documentation, :root, :bonedata, "
                       ":hierarchy), found " + quoted(t[0]));
      }
      if (section == ":bonedata") seen_bonedata = true;
      if (section == ":hierarchy") {
        if (!seen_bonedata) throw fail(li, "expected :bonedata before :hierarchy");
        seen_hierarchy = true;
      }
      continue;
    }
    if (!any_section) throw fail(li, "expected an ASF section keyword such as ':version' or ':units', found " + quoted(t[0]));
    const std::string k = lower(t[0]);
    if (section == ":version" || section == ":name" || section == ":documentation") continue;
    if (section == ":units") {
      if (k == "length") {
        need(li, 1, "a number");
        sk.length_unit = number(li, t[1], "the length unit");
      } else if (k == "angle") {
        need(li, 1, "deg or rad");
        const auto a = lower(t[1]);
        if (a == "deg" || a == "degree" || a == "degrees") {
          sk.angle_scale = std::numbers::pi / 180.0;
        } else if (a == "rad" || a == "radian" || a == "radians") {
          sk.angle_scale = 1.0;
        } else {
          throw fail(li, "expected angle deg or rad, found " + quoted(t[1]));
        }
      } else if (k == "mass") {
        need(li, 1, "a number");
        (void)number(li, t[1], "the mass unit");
      } else {
        throw fail(li, "expected mass, length or angle in :units, found " + quoted(t[0]));
      }
      continue;
    }
    if (section == ":root") {
      if (k == "order") {
        sk.root_order.clear();
        bool seen[7] = {};
        for (std::size_t i = 1; i < t.size(); ++i) {
          Dof d{};
          if (!dof_from(t[i], d) || d == L || seen[d]) {
            throw fail(li, "expected root order channels TX TY TZ RX RY RZ (each once), found " + quoted(t[i]));
          }
          seen[d] = true;
          sk.root_order.push_back(d);
        }
      } else if (k == "axis") {
        need(li, 1, "an axis order such as XYZ");
        if (!axis_order(t[1], root_axis)) throw fail(li, "expected an axis order such as XYZ, found " + quoted(t[1]));
      } else if (k == "position" || k == "orientation") {
        need(li, 3, "three numbers");
        for (int c = 0; c < 3; ++c) {
          const double v = number(li, t[static_cast<std::size_t>(c) + 1], "the root " + k);
          if (k == "position") {
            sk.root_position[c] = v;
          } else {
            root_orientation[c] = v;
          }
        }
      } else {
        throw fail(li, "expected order, axis, position or orientation in :root, found " + quoted(t[0]));
      }
      continue;
    }
    if (section == ":bonedata") {
      if (block == 0) {
        if (k != "begin") throw fail(li, "expected 'begin' of a bone, found " + quoted(t[0]));
        block = 1;
        bone = Bone{};
        bone.line = li;
        cur_axis = {0, 0, 0};
        cur_order = {0, 1, 2};
        limits_left = 0;
        continue;
      }
      if (k == "end") {
        if (!bone.has_name) throw fail(li, "expected a 'name' in the bone that ends here");
        if (!bone.has_direction) throw fail(li, "expected a 'direction' in bone '" + bone.name + "'");
        if (!bone.has_length) throw fail(li, "expected a 'length' in bone '" + bone.name + "'");
        if (lower(bone.name) == "root" || !index.emplace(bone.name, static_cast<int>(sk.bones.size())).second) {
          throw fail(bone.line, "expected a unique bone name other than 'root', found '" + bone.name + "' again");
        }
        bone.parent = -2;
        sk.bones.push_back(std::move(bone));
        axis_angles.push_back(cur_axis);
        axis_orders.push_back(cur_order);
        block = 0;
        continue;
      }
      double scratch = 0;
      if (limits_left > 0 && (t[0].front() == '(' || parse_number(t[0], scratch) == Num::Value)) {
        --limits_left;  // a continuation line of 'limits' (the limits are not applied)
        continue;
      }
      limits_left = 0;
      if (k == "id") {
        need(li, 1, "a bone id");
      } else if (k == "name") {
        need(li, 1, "a bone name");
        bone.name = std::string(t[1]);
        bone.has_name = true;
      } else if (k == "direction") {
        need(li, 3, "three numbers");
        for (int c = 0; c < 3; ++c) bone.direction[c] = number(li, t[static_cast<std::size_t>(c) + 1], "the direction");
        bone.has_direction = true;
      } else if (k == "length") {
        need(li, 1, "a number");
        bone.length = number(li, t[1], "the bone length");
        bone.has_length = true;
      } else if (k == "axis") {
        need(li, 4, "three angles and an axis order (e.g. 0 0 20 XYZ)");
        for (int c = 0; c < 3; ++c) cur_axis[static_cast<std::size_t>(c)] = number(li, t[static_cast<std::size_t>(c) + 1], "the axis");
        int o[3];
        if (!axis_order(t[4], o)) throw fail(li, "expected an axis order such as XYZ, found " + quoted(t[4]));
        cur_order = {o[0], o[1], o[2]};
      } else if (k == "dof") {
        bool seen[7] = {};
        for (std::size_t i = 1; i < t.size(); ++i) {
          Dof d{};
          if (!dof_from(t[i], d) || seen[d]) throw fail(li, "expected dof names rx ry rz tx ty tz l (each once), found " + quoted(t[i]));
          seen[d] = true;
          bone.dofs.push_back(d);
        }
      } else if (k == "limits") {
        limits_left = bone.dofs.size() > 0 ? bone.dofs.size() - 1 : 0;
      } else if (k == "bodymass" || k == "cofmass") {
        need(li, 1, "a number");
      } else {
        throw fail(li, "expected a bone field (id, name, direction, length, axis, dof, limits) or 'end', found " + quoted(t[0]));
      }
      continue;
    }
    // :hierarchy
    if (section == ":hierarchy-done") {
      throw fail(li, "expected a section keyword after the end of the hierarchy, found " + quoted(t[0]));
    }
    if (block == 0) {
      if (k != "begin") throw fail(li, "expected 'begin' of the hierarchy, found " + quoted(t[0]));
      block = 2;
      continue;
    }
    if (k == "end") {
      block = 0;
      section = ":hierarchy-done";
      continue;
    }
    if (t.size() < 2) throw fail(li, "expected a parent followed by its children, found only " + quoted(t[0]));
    int parent = -1;
    if (lower(t[0]) != "root") {
      const auto it = index.find(std::string(t[0]));
      if (it == index.end()) throw fail(li, "expected 'root' or a bone of :bonedata as parent, found " + quoted(t[0]));
      parent = it->second;
    }
    for (std::size_t i = 1; i < t.size(); ++i) {
      const auto it = index.find(std::string(t[i]));
      if (it == index.end()) throw fail(li, "expected a bone of :bonedata as child, found " + quoted(t[i]));
      Bone& b = sk.bones[static_cast<std::size_t>(it->second)];
      if (b.parent != -2) throw fail(li, "expected each bone to have one parent; '" + b.name + "' already has one");
      if (it->second == parent) throw fail(li, "expected a bone not to be its own parent: " + quoted(t[i]));
      b.parent = parent;
    }
  }
  const std::size_t end_line = lines.size();
  if (block == 1) throw fail(end_line, "expected 'end' of the bone, but the file ends (truncated?)");
  if (block == 2 || (seen_hierarchy && section == ":hierarchy")) {
    throw fail(end_line, "expected 'end' of the hierarchy, but the file ends (truncated?)");
  }
  if (!seen_bonedata) throw fail(end_line, "expected a :bonedata section, the file ends without one");
  if (!seen_hierarchy && !sk.bones.empty()) throw fail(end_line, "expected a :hierarchy section, the file ends without one");
  // FK order: breadth first from the root; a bone not reached is outside the hierarchy (or in a cycle).
  std::vector<std::vector<int>> children(sk.bones.size() + 1);
  for (std::size_t b = 0; b < sk.bones.size(); ++b) {
    const int p = sk.bones[b].parent;
    if (p == -2) throw fail(sk.bones[b].line, "expected bone '" + sk.bones[b].name + "' in the :hierarchy");
    children[static_cast<std::size_t>(p + 1)].push_back(static_cast<int>(b));
  }
  std::vector<int> queue = children[0];
  for (std::size_t q = 0; q < queue.size(); ++q) {
    sk.fk_order.push_back(queue[q]);
    for (int c : children[static_cast<std::size_t>(queue[q] + 1)]) queue.push_back(c);
  }
  if (sk.fk_order.size() != sk.bones.size()) {
    for (std::size_t b = 0; b < sk.bones.size(); ++b) {
      if (std::find(sk.fk_order.begin(), sk.fk_order.end(), static_cast<int>(b)) == sk.fk_order.end()) {
        throw fail(sk.bones[b].line, "expected bone '" + sk.bones[b].name + "' to be reachable from the root "
                                     "(the :hierarchy holds a cycle)");
      }
    }
  }
  for (std::size_t b = 0; b < sk.bones.size(); ++b) {
    const double a[3] = {axis_angles[b][0] * sk.angle_scale, axis_angles[b][1] * sk.angle_scale,
                         axis_angles[b][2] * sk.angle_scale};
    sk.bones[b].C = euler(a, axis_orders[b].data());
  }
  const double ro[3] = {root_orientation[0] * sk.angle_scale, root_orientation[1] * sk.angle_scale,
                        root_orientation[2] * sk.angle_scale};
  sk.root_C = euler(ro, root_axis);
  return sk;
}

}  // namespace

RawMotion read_asf_amc_text(std::string_view asf_text, const std::string& asf_name, std::string_view amc_text,
                            const std::string& amc_name, double unit_to_m, const AsfAmcOptions& options) {
  if (!std::isfinite(unit_to_m) || unit_to_m <= 0.0) {
    throw Error("read_asf_amc: unit_to_m must be positive and finite, got " + fmt(unit_to_m));
  }
  if (!std::isfinite(options.rate_hz) || options.rate_hz <= 0.0) {
    throw Error("read_asf_amc: rate_hz must be positive and finite, got " + fmt(options.rate_hz));
  }
  const Skeleton sk = parse_asf(asf_text, asf_name);
  const std::size_t nb = sk.bones.size();
  std::map<std::string, int> index;  // -1: root
  index.emplace("root", -1);
  for (std::size_t b = 0; b < nb; ++b) index.emplace(sk.bones[b].name, static_cast<int>(b));

  RawMotion m;
  m.source = amc_name;
  m.rate_hz = options.rate_hz;
  m.source_units = "ASF length unit (:units length " + fmt(sk.length_unit) + ") x " + fmt(unit_to_m) +
                   " m (factor given by the caller)";
  m.labels.push_back("root");
  for (const auto& b : sk.bones) m.labels.push_back(b.name);
  const std::size_t np = nb + 1;

  const Eigen::Matrix3d P = detail::skeletal_output_matrix(options.axes, unit_to_m);  // out = P * in

  const auto lines = tokenize(amc_text);
  const auto fail = [&](std::size_t li, const std::string& detail) {
    return ParseError::at_line(amc_name, li + 1, detail);
  };
  double angle_scale = sk.angle_scale;
  // Per frame: values of root and bones (NaN when non-finite), which were seen.
  std::vector<std::vector<double>> vals(np);
  vals[0].assign(sk.root_order.size(), 0.0);
  for (std::size_t b = 0; b < nb; ++b) vals[b + 1].assign(sk.bones[b].dofs.size(), 0.0);
  std::vector<char> seen(np, 0);
  std::vector<double> out;       // frames x 3 np
  std::vector<char> miss;        // frames x np
  std::vector<Eigen::Matrix3d> G(nb);
  std::vector<Eigen::Vector3d> end(nb);
  std::vector<char> bad(nb);
  bool in_frame = false;
  std::size_t frame_line = 0;
  double frame_no = 0, last_no = 0;
  bool warned_numbering = false;
  const auto finish_frame = [&](std::size_t at_line) {
    if (!seen[0]) throw fail(at_line, "expected a 'root' line in frame " + fmt(frame_no) + " (line " +
                                          std::to_string(frame_line + 1) + ")");
    for (std::size_t b = 0; b < nb; ++b) {
      if (!sk.bones[b].dofs.empty() && !seen[b + 1]) {
        throw fail(at_line, "expected a line for bone '" + sk.bones[b].name + "' in frame " + fmt(frame_no) +
                                " (line " + std::to_string(frame_line + 1) + ")" +
                                (at_line >= lines.size() ? " but the file ends (truncated?)" : ""));
      }
    }
    // Root.
    double rot[3] = {0, 0, 0};
    Eigen::Vector3d tr = sk.root_position;
    bool root_bad = false;
    for (std::size_t i = 0; i < sk.root_order.size(); ++i) {
      const double v = vals[0][i];
      if (!std::isfinite(v)) root_bad = true;
      const Dof d = sk.root_order[i];
      if (d <= RZ) {
        rot[d] = v * angle_scale;
      } else {
        tr[d - TX] += v;
      }
    }
    // Root rotation: the order's rotations in the order listed.
    Eigen::Matrix3d M = Eigen::Matrix3d::Identity();
    for (const Dof d : sk.root_order) {
      if (d <= RZ) M = axis_rotation(d, rot[d]) * M;
    }
    const Eigen::Matrix3d Groot = sk.root_C * M * sk.root_C.transpose();
    const std::size_t base = out.size();
    out.resize(base + 3 * np, 0.0);
    miss.resize(miss.size() + np, 0);
    const std::size_t mbase = miss.size() - np;
    const auto store = [&](std::size_t k, const Eigen::Vector3d& p, bool b) {
      const Eigen::Vector3d o = P * p;
      if (b || !o.allFinite()) {
        miss[mbase + k] = 1;
        return true;
      }
      out[base + 3 * k] = o.x();
      out[base + 3 * k + 1] = o.y();
      out[base + 3 * k + 2] = o.z();
      return false;
    };
    root_bad = store(0, tr, root_bad);
    for (const int bi : sk.fk_order) {
      const auto b = static_cast<std::size_t>(bi);
      const Bone& bone = sk.bones[b];
      const bool parent_root = bone.parent < 0;
      const auto pb = static_cast<std::size_t>(std::max(bone.parent, 0));
      const Eigen::Matrix3d& Gp = parent_root ? Groot : G[pb];
      const Eigen::Vector3d& start = parent_root ? tr : end[pb];
      bool bb = parent_root ? root_bad : bad[pb] != 0;
      Eigen::Matrix3d Mb = Eigen::Matrix3d::Identity();
      Eigen::Vector3d t = Eigen::Vector3d::Zero();
      double dl = 0;
      const auto& v = vals[b + 1];
      for (std::size_t i = 0; i < bone.dofs.size(); ++i) {
        if (!std::isfinite(v[i])) {
          bb = true;
          continue;
        }
        const Dof d = bone.dofs[i];
        if (d <= RZ) {
          Mb = axis_rotation(d, v[i] * angle_scale) * Mb;
        } else if (d == L) {
          dl = v[i];
        } else {
          t[d - TX] = v[i];
        }
      }
      G[b] = Gp * bone.C * Mb * bone.C.transpose();
      end[b] = start + G[b] * (bone.direction * (bone.length + dl)) + G[b] * bone.C * t;
      bad[b] = store(b + 1, end[b], bb) ? 1 : 0;
    }
  };

  for (std::size_t li = 0; li < lines.size(); ++li) {
    const auto& t = lines[li];
    if (t.empty() || t[0].front() == '#') continue;
    if (t[0].front() == ':') {
      if (in_frame) throw fail(li, "expected a bone line or a frame number, found the header line " + quoted(t[0]));
      const auto k = lower(t[0]);
      if (k == ":degrees") angle_scale = std::numbers::pi / 180.0;
      if (k == ":radians") angle_scale = 1.0;
      continue;
    }
    double v = 0;
    if (t.size() == 1 && parse_number(t[0], v) == Num::Value) {
      if (std::floor(v) != v) throw fail(li, "expected a whole frame number, found " + quoted(t[0]));
      if (in_frame) finish_frame(li);
      if (in_frame && v != last_no + 1 && !warned_numbering) {
        m.warnings.push_back("frame numbers are not consecutive (frame " + fmt(v) + " after " + fmt(last_no) +
                             ", line " + std::to_string(li + 1) + ")");
        warned_numbering = true;
      }
      in_frame = true;
      frame_line = li;
      frame_no = v;
      last_no = v;
      std::fill(seen.begin(), seen.end(), 0);
      continue;
    }
    if (!in_frame) throw fail(li, "expected a frame number before the first bone line, found " + quoted(t[0]));
    const auto it = index.find(std::string(t[0]));
    if (it == index.end()) throw fail(li, "expected 'root' or a bone of the skeleton, found " + quoted(t[0]));
    const auto k = static_cast<std::size_t>(it->second + 1);
    if (seen[k]) throw fail(li, "expected each bone once per frame; '" + std::string(t[0]) + "' repeats in frame " + fmt(frame_no));
    seen[k] = 1;
    auto& dst = vals[k];
    if (t.size() - 1 != dst.size()) {
      throw fail(li, "expected " + std::to_string(dst.size()) + " values for '" + std::string(t[0]) + "' (its dof), found " +
                         std::to_string(t.size() - 1));
    }
    for (std::size_t i = 0; i < dst.size(); ++i) {
      const Num r = parse_number(t[i + 1], dst[i]);
      if (r == Num::Bad) throw fail(li, "expected a number for '" + std::string(t[0]) + "' value " + std::to_string(i + 1) + ", found " + quoted(t[i + 1]));
      if (r == Num::NonFinite) dst[i] = std::numeric_limits<double>::quiet_NaN();
    }
  }
  if (in_frame) finish_frame(lines.size());

  const std::size_t nf = np == 0 ? 0 : miss.size() / np;
  m.xyz.resize(static_cast<Eigen::Index>(nf), static_cast<Eigen::Index>(3 * np));
  m.missing.resize(static_cast<Eigen::Index>(nf), static_cast<Eigen::Index>(np));
  for (std::size_t f = 0; f < nf; ++f) {
    for (std::size_t c = 0; c < 3 * np; ++c) m.xyz(static_cast<Eigen::Index>(f), static_cast<Eigen::Index>(c)) = out[f * 3 * np + c];
    for (std::size_t k = 0; k < np; ++k) m.missing(static_cast<Eigen::Index>(f), static_cast<Eigen::Index>(k)) = miss[f * np + k] != 0;
  }
  return m;
}

RawMotion read_asf_amc(const std::string& asf_path, const std::string& amc_path, double unit_to_m,
                       const AsfAmcOptions& options) {
  const auto asf = detail::read_file_bytes(asf_path);
  const auto amc = detail::read_file_bytes(amc_path);
  return read_asf_amc_text(std::string_view(reinterpret_cast<const char*>(asf.data()), asf.size()), asf_path,
                           std::string_view(reinterpret_cast<const char*>(amc.data()), amc.size()), amc_path,
                           unit_to_m, options);
}

}  // namespace mopred::io
