#include "mopred/chain/body_plan.hpp"

#include <cmath>

namespace mopred {
namespace {

// Local frame of a free chain from three placed markers; columns e1, e2, e3. Never NaN.
Eigen::Matrix3d free_frame(const Eigen::Ref<const Positions>& x, const std::array<int, 3>& f) {
  const Vec3 a = x.col(f[0]), b = x.col(f[1]), c = x.col(f[2]);
  Vec3 e1 = b - a;
  const double n1 = e1.norm();
  e1 = n1 > 1e-12 ? Vec3(e1 / n1) : Vec3::UnitZ();
  Vec3 e3 = e1.cross(c - a);
  const double n3 = e3.norm();
  if (n3 > 1e-12 * std::max(1.0, (c - a).norm())) e3 /= n3;
  else e3 = perpendicular_towards(e1, Vec3::UnitY());
  Eigen::Matrix3d r;
  r.col(0) = e1;
  r.col(1) = e3.cross(e1);
  r.col(2) = e3;
  return r;
}

void check_marker_count(const Linkage& lk, Eigen::Index columns, const std::string& what) {
  if (columns != lk.marker_count())
    throw ParameterError(what + "posture has " + std::to_string(columns) + " markers; linkage '" +
                         lk.id() + "' has " + std::to_string(lk.marker_count()));
}

// The argument checks shared by encode_body and decode_body (`what`: "encode" / "decode").
void check_shapes(const BodyPlan& plan, Eigen::Index columns, Eigen::Index params, const std::string& what) {
  check_marker_count(plan.linkage(), columns, what + ": ");
  if (params != plan.param_count())
    throw ParameterError(what + ": expected " + std::to_string(plan.param_count()) + " parameters, got " +
                         std::to_string(params));
}

std::string with_chain(const Chain& c, const std::string& msg) {
  return "chain '" + c.name + "': " + msg;
}

}  // namespace

BodyPlan::BodyPlan(const Linkage& linkage) : linkage_(linkage) {
  for (const Chain& c : linkage_.chains()) {
    offsets_.push_back(param_count_);
    if (c.kind == ChainKind::Closed) {
      closed_.emplace_back(ChainPlan(c.link_count(), c.pivots, c.markers));
      param_count_ += closed_.back()->param_count();
    } else {
      closed_.emplace_back(std::nullopt);
      param_count_ += 3 * c.link_count();
    }
  }
}

int BodyPlan::chain_param_count(int chain) const {
  const int next = chain + 1 < chain_count() ? offsets_.at(chain + 1) : param_count_;
  return next - offsets_.at(chain);
}

const ChainPlan* BodyPlan::closed_plan(int chain) const {
  const auto& p = closed_.at(chain);
  return p ? &*p : nullptr;
}

std::string BodyPlan::param_name(int i) const {
  if (i < 0 || i >= param_count_) throw ParameterError("parameter index " + std::to_string(i) + " out of range");
  int c = chain_count() - 1;
  while (offsets_[c] > i) --c;
  const Chain& ch = linkage_.chains()[c];
  const int local = i - offsets_[c];
  std::vector<std::string> names;
  for (int m : ch.markers) names.push_back(linkage_.marker_name(m));
  if (closed_[c]) return ch.name + "/" + mopred::param_name(*closed_[c], local, names);
  static const char* axes[3] = {".dx", ".dy", ".dz"};
  return ch.name + "/" + names[local / 3 + 1] + axes[local % 3];
}

std::vector<std::string> BodyPlan::param_names() const {
  std::vector<std::string> out;
  for (int i = 0; i < param_count_; ++i) out.push_back(param_name(i));
  return out;
}

BodyLengths::BodyLengths(const BodyPlan& plan, std::span<const double> link_lengths_m) {
  const Linkage& lk = plan.linkage();
  if (static_cast<int>(link_lengths_m.size()) != lk.link_count())
    throw LengthError("segment lengths: expected " + std::to_string(lk.link_count()) +
                      " link lengths for linkage '" + lk.id() + "', got " +
                      std::to_string(link_lengths_m.size()));
  links_.assign(link_lengths_m.begin(), link_lengths_m.end());
  for (int l = 0; l < lk.link_count(); ++l)
    if (!std::isfinite(links_[l]) || !(links_[l] > 0.0))
      throw LengthError("segment lengths: link " + lk.link_name(l) + " has length " +
                        std::to_string(links_[l]) + " m; expected a finite length > 0");
  for (int c = 0; c < plan.chain_count(); ++c) {
    const Chain& ch = lk.chains()[c];
    if (const ChainPlan* cp = plan.closed_plan(c)) {
      std::vector<double> ll;
      for (int l : ch.links) ll.push_back(links_[l]);
      closed_.emplace_back(ChainLengths(*cp, ll));
    } else {
      closed_.emplace_back(std::nullopt);
    }
  }
}

const ChainLengths* BodyLengths::closed(int chain) const {
  const auto& p = closed_.at(chain);
  return p ? &*p : nullptr;
}

BodyWorkspace::BodyWorkspace(const BodyPlan& plan) {
  for (int c = 0; c < plan.chain_count(); ++c) {
    if (const ChainPlan* cp = plan.closed_plan(c)) chains.emplace_back(ChainWorkspace(*cp));
    else chains.emplace_back(std::nullopt);
  }
}

std::vector<double> measure_link_lengths(const Linkage& linkage,
                                         const Eigen::Ref<const Positions>& positions) {
  check_marker_count(linkage, positions.cols(), "");
  std::vector<double> out;
  for (const Link& l : linkage.links())
    out.push_back((positions.col(l.distal) - positions.col(l.proximal)).norm());
  return out;
}

void encode_body(const BodyPlan& plan, const Eigen::Ref<const Positions>& positions,
                 Eigen::Ref<Eigen::VectorXd> params, BodyWorkspace& ws) {
  const Linkage& lk = plan.linkage();
  check_shapes(plan, positions.cols(), params.size(), "encode");
  for (int m = 0; m < lk.marker_count(); ++m)
    if (!positions.col(m).allFinite())
      throw ParameterError("encode: marker '" + lk.marker_name(m) + "' is not finite");
  for (int c = 0; c < plan.chain_count(); ++c) {
    const Chain& ch = lk.chains()[c];
    auto block = params.segment(plan.chain_offset(c), plan.chain_param_count(c));
    if (const ChainPlan* cp = plan.closed_plan(c)) {
      try {
        encode_chain(*cp, positions, block, *ws.chains[c]);
      } catch (const LengthError& e) {
        throw LengthError(with_chain(ch, e.what()));
      }
      continue;
    }
    const Eigen::Matrix3d r = free_frame(positions, ch.frame);
    for (int i = 0; i < ch.link_count(); ++i) {
      const Vec3 d = positions.col(ch.markers[i + 1]) - positions.col(ch.markers[i]);
      const double n = d.norm();
      if (!(n > 0.0))
        throw LengthError(with_chain(ch, "markers '" + lk.marker_name(ch.markers[i]) + "' and '" +
                                             lk.marker_name(ch.markers[i + 1]) + "' coincide"));
      block.segment<3>(3 * i) = r.transpose() * (d / n);
    }
  }
}

BodyDecodeReport decode_body(const BodyPlan& plan, const BodyLengths& lengths,
                             const Eigen::Ref<const Eigen::VectorXd>& params,
                             Eigen::Ref<Positions> positions, BodyWorkspace& ws,
                             const DecodeOptions& options) {
  const Linkage& lk = plan.linkage();
  check_shapes(plan, positions.cols(), params.size(), "decode");
  BodyDecodeReport report;
  for (int c = 0; c < plan.chain_count(); ++c) {
    const Chain& ch = lk.chains()[c];
    const auto block = params.segment(plan.chain_offset(c), plan.chain_param_count(c));
    if (const ChainPlan* cp = plan.closed_plan(c)) {
      DecodeReport r;
      try {
        r = decode_chain(*cp, *lengths.closed(c), block, positions, *ws.chains[c], options);
      } catch (const UnreachableError& e) {
        throw UnreachableError(with_chain(ch, e.what()), e.distance_m(), e.min_reach_m(),
                               e.max_reach_m());
      } catch (const ParameterError& e) {
        throw ParameterError(with_chain(ch, e.what()));
      }
      if (r.clamped) {
        report.clamped = true;
        report.clamped_chains.push_back(c);
      }
      continue;
    }
    if (!block.allFinite()) throw ParameterError(with_chain(ch, "decode: a direction is not finite"));
    const Eigen::Matrix3d r = free_frame(positions, ch.frame);
    for (int i = 0; i < ch.link_count(); ++i) {
      Vec3 d = block.segment<3>(3 * i);
      const double n = d.norm();
      d = n > 1e-300 ? Vec3(d / n) : Vec3::UnitX();
      positions.col(ch.markers[i + 1]) =
          positions.col(ch.markers[i]) + lengths.links_m()[ch.links[i]] * (r * d);
    }
  }
  return report;
}

}  // namespace mopred
