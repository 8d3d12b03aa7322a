#include "mopred/chain/chain_plan.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace mopred {
namespace {

std::string fmt(double v) {
  std::ostringstream o;
  o.precision(9);
  o << v;
  return o.str();
}

StepKind kind_of(int left, int right) {
  if (left >= 2 && right >= 2) return StepKind::StretchBoth;
  if (left >= 2) return StepKind::StretchProximal;
  if (right >= 2) return StepKind::StretchDistal;
  return StepKind::NormalOnly;
}

// Axis of a step: unit vector proximal -> distal, or a fallback when the endpoints coincide.
inline Vec3 step_axis(const Vec3& diff, double dist, double scale, const ChainWorkspace& ws,
                      int parent) {
  if (dist > 1e-12 * scale && dist > 0.0) return diff / dist;
  return parent >= 0 ? Vec3(ws.axis[parent].normalized()) : Vec3::UnitZ();
}

// The normal a parent step used: its stored normal vector projected onto the plane orthogonal to
// its axis (decode stores the raw inputs and leaves this work to the rare degenerate case).
// The argument checks shared by encode_chain and decode_chain (`what`: "encode" / "decode").
void check_shapes(const ChainPlan& plan, Eigen::Index params, Eigen::Index columns, const char* what) {
  if (params != plan.param_count())
    throw ParameterError(std::string(what) + ": expected a parameter vector of " +
                         std::to_string(plan.param_count()) + " values, got " + std::to_string(params));
  if (plan.max_column() >= columns)
    throw ParameterError(std::string(what) + ": posture has " + std::to_string(columns) +
                         " markers; the chain needs column " + std::to_string(plan.max_column()));
}

inline Vec3 reference_normal(const ChainWorkspace& ws, int parent) {
  if (parent < 0) return Vec3::UnitY();
  const Vec3 a = ws.axis[parent].normalized();
  return ws.normal[parent] - ws.normal[parent].dot(a) * a;
}

}  // namespace

ChainPlan::ChainPlan(int links, std::span<const int> precedence, std::span<const int> columns)
    : links_(links) {
  if (links < 2)
    throw ParameterError("chain plan: a chain needs at least two links, got " +
                         std::to_string(links));
  std::vector<char> listed(links + 1, 0);
  for (int p : precedence) {
    if (p <= 0 || p >= links)
      throw ParameterError("chain plan: pivot index " + std::to_string(p) +
                           " is not interior (expected 1.." + std::to_string(links - 1) + ")");
    if (listed[p]) throw ParameterError("chain plan: pivot index " + std::to_string(p) + " twice");
    listed[p] = 1;
  }
  if (columns.empty()) {
    for (int i = 0; i <= links; ++i) columns_.push_back(i);
  } else {
    if (static_cast<int>(columns.size()) != links + 1)
      throw ParameterError("chain plan: expected " + std::to_string(links + 1) +
                           " columns, got " + std::to_string(columns.size()));
    columns_.assign(columns.begin(), columns.end());
  }
  for (int c : columns_) {
    if (c < 0) throw ParameterError("chain plan: negative column " + std::to_string(c));
    max_column_ = std::max(max_column_, c);
  }
  // Pre-order recursion: a step is listed before the steps of its two halves.
  struct Pending { int i, j, parent; };
  std::vector<Pending> stack{{0, links, -1}};
  while (!stack.empty()) {
    const Pending sub = stack.back();
    stack.pop_back();
    if (sub.j - sub.i < 2) continue;
    int k = -1;
    for (int p : precedence)
      if (p > sub.i && p < sub.j) { k = p; break; }
    if (k < 0) k = sub.i + (sub.j - sub.i) / 2;
    PivotStep step{sub.i, k, sub.j, kind_of(k - sub.i, sub.j - k), param_count_, sub.parent};
    const int index = static_cast<int>(steps_.size());
    const ParamKind stretch_kinds[2] = {step.kind == StepKind::StretchBoth ? ParamKind::Qs : ParamKind::Q,
                                        ParamKind::Qd};
    for (int s = 0; s < step.stretch_count(); ++s) kinds_.push_back(stretch_kinds[s]);
    for (ParamKind n : {ParamKind::Nx, ParamKind::Ny, ParamKind::Nz}) kinds_.push_back(n);
    param_count_ += step.stretch_count() + 3;
    param_step_.resize(param_count_, index);
    steps_.push_back(step);
    stack.push_back({k, sub.j, index});  // distal half popped second
    stack.push_back({sub.i, k, index});
  }
  for (PivotStep& st : steps_)
    if (st.parent >= 0) st.span_slot = 2 * st.parent + (st.proximal == steps_[st.parent].medial ? 1 : 0);
  std::vector<int> depth(steps_.size(), 0);
  for (std::size_t i = 0; i < steps_.size(); ++i)
    if (steps_[i].parent >= 0) depth[i] = depth[steps_[i].parent] + 1;
  for (std::size_t i = 0; i < steps_.size(); ++i) level_order_.push_back(static_cast<int>(i));
  std::stable_sort(level_order_.begin(), level_order_.end(),
                   [&](int a, int b) { return depth[a] < depth[b]; });
}

ChainLengths::ChainLengths(const ChainPlan& plan, std::span<const double> link_lengths_m)
    : links_(plan.link_count(), 0.0), halves_(2 * plan.steps().size()),
      constants_(plan.steps().size()) {
  assign(plan, link_lengths_m);
}

void ChainLengths::assign(const ChainPlan& plan, std::span<const double> link_lengths_m) {
  if (static_cast<int>(link_lengths_m.size()) != plan.link_count())
    throw LengthError("segment lengths: expected " + std::to_string(plan.link_count()) +
                      " link lengths, got " + std::to_string(link_lengths_m.size()));
  for (std::size_t i = 0; i < link_lengths_m.size(); ++i) {
    const double l = link_lengths_m[i];
    if (!std::isfinite(l) || !(l > 0.0))
      throw LengthError("segment lengths: link " + std::to_string(i) + " has length " + fmt(l) +
                        " m; expected a finite length > 0");
  }
  std::copy(link_lengths_m.begin(), link_lengths_m.end(), links_.begin());
  auto half = [&](int from, int to) {
    double sum = 0.0, longest = 0.0;
    for (int i = from; i < to; ++i) {
      sum += links_[i];
      longest = std::max(longest, links_[i]);
    }
    return HalfChain{sum, to - from >= 2 ? min_reach(sum, longest) : sum};
  };
  const auto& steps = plan.steps();
  for (std::size_t s = 0; s < steps.size(); ++s) {
    halves_[2 * s] = half(steps[s].proximal, steps[s].medial);
    halves_[2 * s + 1] = half(steps[s].medial, steps[s].distal);
    constants_[s] = PivotConstants(halves_[2 * s], halves_[2 * s + 1]);
  }
  const HalfChain whole = half(0, plan.link_count());
  total_ = whole.total_m;
  min_reach_ = whole.min_reach_m;
}

ChainWorkspace::ChainWorkspace(const ChainPlan& plan)
    : axis(plan.steps().size(), Vec3::Zero()),
      normal(plan.steps().size(), Vec3::Zero()),
      span(2 * plan.steps().size(), 0.0),
      measured(plan.link_count(), 1.0),
      measured_lengths(plan, measured) {}

void encode_chain(const ChainPlan& plan, const Eigen::Ref<const Positions>& positions,
                  Eigen::Ref<Eigen::VectorXd> params, ChainWorkspace& ws) {
  const auto& cols = plan.columns();
  check_shapes(plan, params.size(), positions.cols(), "encode");
  for (int i = 0; i <= plan.link_count(); ++i)
    if (!positions.col(cols[i]).allFinite())
      throw ParameterError("encode: marker " + std::to_string(i) + " of the chain is not finite");
  for (int i = 0; i < plan.link_count(); ++i) {
    ws.measured[i] = (positions.col(cols[i + 1]) - positions.col(cols[i])).norm();
    if (!(ws.measured[i] > 0.0))
      throw LengthError("encode: markers " + std::to_string(i) + " and " + std::to_string(i + 1) +
                        " of the chain coincide (zero-length link)");
  }
  ws.measured_lengths.assign(plan, ws.measured);
  const ChainLengths& len = ws.measured_lengths;
  const auto& steps = plan.steps();
  for (std::size_t si = 0; si < steps.size(); ++si) {
    const PivotStep& s = steps[si];
    const Vec3 P = positions.col(cols[s.proximal]);
    const Vec3 M = positions.col(cols[s.medial]);
    const Vec3 D = positions.col(cols[s.distal]);
    const HalfChain hp = len.proximal_half(static_cast<int>(si));
    const HalfChain hd = len.distal_half(static_cast<int>(si));
    const Vec3 diff = D - P;
    const double dist = diff.norm();
    const Vec3 u = step_axis(diff, dist, hp.total_m + hd.total_m, ws, s.parent);
    const Vec3 pm = M - P;
    const double lp = pm.norm(), ld = (D - M).norm();
    double* out = params.data() + s.param_offset;
    switch (s.kind) {
      case StepKind::NormalOnly: break;
      case StepKind::StretchProximal:
        *out++ = to_unit(lp, one_sided_range(hd.total_m, hp, dist));
        break;
      case StepKind::StretchDistal:
        *out++ = to_unit(ld, one_sided_range(hp.total_m, hd, dist));
        break;
      case StepKind::StretchBoth: {
        const PivotConstants& pc = len.pivot_constants(static_cast<int>(si));
        const double sum = lp / hp.total_m + ld / hd.total_m;
        const Interval sr = sum_range(pc, dist);
        const double qs = to_unit(sum, sr);
        // Use the sum as decode will reconstruct it, so q_d refers to the same d-range.
        const double s_dec = from_unit(qs, sr);
        *out++ = qs;
        *out++ = to_unit(ld / hd.total_m - lp / hp.total_m, difference_range(s_dec, pc, dist));
        break;
      }
    }
    const Vec3 v = pm - pm.dot(u) * u;
    const double nv = v.norm();
    Vec3 n;
    if (nv > 1e-12 * (lp + ld)) n = u.cross(v) / nv;
    else n = perpendicular_towards(u, reference_normal(ws, s.parent));
    out[0] = n.x();
    out[1] = n.y();
    out[2] = n.z();
    ws.axis[si] = u;
    ws.normal[si] = n;
  }
}

DecodeReport decode_chain(const ChainPlan& plan, const ChainLengths& lengths,
                          const Eigen::Ref<const Eigen::VectorXd>& params,
                          Eigen::Ref<Positions> positions, ChainWorkspace& ws,
                          const DecodeOptions& options) {
  const auto& cols = plan.columns();
  const int L = plan.link_count();
  check_shapes(plan, params.size(), positions.cols(), "decode");
  // (x * 0) sums to 0 for finite x and to NaN otherwise; vectorises, unlike allFinite().
  if (!((params.array() * 0.0).sum() == 0.0)) {
    int bad = 0;
    while (std::isfinite(params[bad])) ++bad;
    throw ParameterError("decode: parameter " + std::to_string(bad) + " is not finite");
  }
  if (lengths.links_m().size() != static_cast<std::size_t>(L))
    throw LengthError("decode: lengths are bound to a chain of " +
                      std::to_string(lengths.links_m().size()) + " links, the plan has " +
                      std::to_string(L));
  if (!positions.col(cols[0]).allFinite() || !positions.col(cols[L]).allFinite())
    throw ParameterError("decode: an endpoint of the chain is not finite");

  DecodeReport report;
  double root_dist = 0.0;  // the distance between the chain's endpoints, after any clamp
  {
    const Vec3 P = positions.col(cols[0]);
    const Vec3 diff = positions.col(cols[L]) - P;
    const double dist = diff.norm();
    root_dist = dist;
    const double total = lengths.total_m(), rmin = lengths.min_reach_m();
    const double tol = options.reach_tolerance * total;
    report.requested_distance_m = report.achieved_distance_m = dist;
    if (dist > total + tol || dist < rmin - tol) {
      if (!options.nearest_reachable)
        throw UnreachableError(
            "decode: endpoints " + fmt(dist) + " m apart; the chain spans " + fmt(rmin) + " to " +
                fmt(total) + " m (" + (dist > total ? "too far" : "too close") + ")",
            dist, rmin, total);
      const double target = std::clamp(dist, rmin, total);
      const Vec3 u = dist > 0.0 ? Vec3(diff / dist) : Vec3::UnitZ();
      positions.col(cols[L]) = P + target * u;
      report.clamped = true;
      report.achieved_distance_m = target;
      root_dist = (positions.col(cols[L]) - P).norm();
    }
  }
  const auto& steps = plan.steps();
  for (const int si : plan.level_order()) {
    const PivotStep& s = steps[si];
    const Vec3 P = positions.col(cols[s.proximal]);
    const Vec3 diff = positions.col(cols[s.distal]) - P;
    const HalfChain hp = lengths.proximal_half(si);
    const HalfChain hd = lengths.distal_half(si);
    const double scale = hp.total_m + hd.total_m;
    // The endpoints' distance is the one the parent step placed them at (exactly |diff| up to
    // rounding): known before the parent's medial position is, so the ranges and the lengths
    // below need not wait for it (and no square root per step).
    const double dist = s.span_slot < 0 ? root_dist : ws.span[static_cast<std::size_t>(s.span_slot)];
    const double dist2 = dist * dist;
    const double* q = params.data() + s.param_offset;
    double lp = hp.total_m, ld = hd.total_m;
    switch (s.kind) {
      case StepKind::NormalOnly: break;
      case StepKind::StretchProximal:
        lp = from_unit(*q++, one_sided_range(ld, hp, dist));
        break;
      case StepKind::StretchDistal:
        ld = from_unit(*q++, one_sided_range(lp, hd, dist));
        break;
      case StepKind::StretchBoth: {
        const PivotConstants& pc = lengths.pivot_constants(si);
        const double sum = from_unit(q[0], sum_range(pc, dist));
        const double dif = from_unit(q[1], difference_range(sum, pc, dist));
        q += 2;
        lp = std::clamp(0.5 * (sum - dif) * hp.total_m, hp.min_reach_m, hp.total_m);
        ld = std::clamp(0.5 * (sum + dif) * hd.total_m, hd.min_reach_m, hd.total_m);
        break;
      }
    }
    const Vec3 n_in(q[0], q[1], q[2]);
    // In-plane direction towards the medial: w = (n x u) normalised = (n x diff) normalised,
    // which needs no explicit axis. M = P + c diff + h w with c = a / dist.
    const Vec3 nxd = n_in.cross(diff);
    const double nxd2 = nxd.squaredNorm();
    if (dist > 1e-12 * scale && nxd2 > 1e-24 * n_in.squaredNorm() * dist2 && nxd2 > 1e-300) {
      const double inv_dist2 = 1.0 / dist2;
      const double c = 0.5 * (1.0 + (lp - ld) * (lp + ld) * inv_dist2);
      const double a = c * dist;
      const double h = std::sqrt(std::max(0.0, (lp - a) * (lp + a)));
      const Vec3 w = nxd * (1.0 / std::sqrt(nxd2));
      positions.col(cols[s.medial]) = P + c * diff + h * w;
      ws.axis[si] = diff;   // raw: only a degenerate child needs them (reference_normal)
      ws.normal[si] = n_in;
      ws.span[2 * static_cast<std::size_t>(si)] = lp;  // |M - P| = |c diff + h w| = lp
      ws.span[2 * static_cast<std::size_t>(si) + 1] = ld;
      continue;
    }
    // Degenerate: coincident endpoints (axis from the parent) or a normal along the axis (the
    // fallback normal). Never NaN (docs/stretch-pivot.md, degenerate cases).
    const double span = diff.norm();  // measured here: this path must not trust rounding
    const bool has_axis = span > 1e-12 * scale;
    const Vec3 u = has_axis ? Vec3(diff / span) : step_axis(diff, 0.0, scale, ws, s.parent);
    Vec3 n = n_in - n_in.dot(u) * u;
    const double nn2 = n.squaredNorm();
    if (nn2 > 1e-24 * n_in.squaredNorm() && nn2 > 1e-300) n *= 1.0 / std::sqrt(nn2);
    else n = perpendicular_towards(u, reference_normal(ws, s.parent));
    double a = 0.0, h = lp;
    if (has_axis) {
      a = 0.5 * (span + (lp - ld) * (lp + ld) / span);
      h = std::sqrt(std::max(0.0, (lp - a) * (lp + a)));
    }
    const Vec3 M = P + a * u + h * n.cross(u);
    positions.col(cols[s.medial]) = M;
    ws.axis[si] = u;
    ws.normal[si] = n;
    ws.span[2 * static_cast<std::size_t>(si)] = (M - P).norm();  // rare: measured, not assumed
    ws.span[2 * static_cast<std::size_t>(si) + 1] = (positions.col(cols[s.distal]) - M).norm();
  }
  return report;
}

std::string param_name(const ChainPlan& plan, int i, std::span<const std::string> marker_names) {
  const PivotStep& s = plan.steps().at(plan.param_step(i));
  std::string base = static_cast<int>(marker_names.size()) > s.medial
                         ? marker_names[s.medial]
                         : "m" + std::to_string(s.medial);
  switch (plan.param_kind(i)) {
    case ParamKind::Qs: return base + ".qs";
    case ParamKind::Qd: return base + ".qd";
    case ParamKind::Q: return base + ".q";
    case ParamKind::Nx: return base + ".nx";
    case ParamKind::Ny: return base + ".ny";
    case ParamKind::Nz: return base + ".nz";
  }
  return base;
}

}  // namespace mopred
