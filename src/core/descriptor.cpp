#include "mopred/descriptor/descriptor.hpp"

#include <algorithm>
#include <array>
#include <cmath>

namespace mopred {
namespace {

double logit(double q, double eps) {
  const double c = std::clamp(q, eps, 1.0 - eps);
  return std::log(c / (1.0 - c));
}

double sigmoid(double x) {
  // Stable for large |x|; the result lies in [0, 1] and is never NaN for finite x.
  if (x >= 0.0) return 1.0 / (1.0 + std::exp(-x));
  const double e = std::exp(x);
  return e / (1.0 + e);
}

double median(std::vector<double>& v) {
  const auto n = v.size();
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(n / 2), v.end());
  const double hi = v[n / 2];
  if (n % 2 == 1) return hi;
  const double lo = *std::max_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(n / 2));
  return 0.5 * (lo + hi);
}

bool is_stretch(ParamKind k) { return k == ParamKind::Qs || k == ParamKind::Qd || k == ParamKind::Q; }

std::string fmt(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

// The smallest rotation taking the rest direction -Z onto the unit axis u, applied to v
// (inverse: its transpose). R = I + [k] + [k]^2 / (1 + c), k = -Z x u, c = -Z . u (Rodrigues);
// bounded for c > -1 (|k|^2 = 1 - c^2). For u (nearly) +Z, 1 + c <= 1e-9, the half turn about +X
// (its own inverse): finite everywhere, discontinuous only there.
Vec3 transport(const Vec3& u, const Vec3& v, bool inverse) {
  const double c = -u.z();
  if (!(1.0 + c > 1e-9)) return Vec3(v.x(), -v.y(), -v.z());
  Vec3 k(u.y(), -u.x(), 0.0);  // (-Z) x u
  if (inverse) k = -k;
  const Vec3 kv = k.cross(v);
  return v + kv + k.cross(kv) / (1.0 + c);
}

// Unit axis proximal -> distal of the main chain, -Z (no rotation) when they (nearly) coincide.
Vec3 main_axis(const Vec3& proximal, const Vec3& distal) {
  const Vec3 d = distal - proximal;
  const double n = d.norm();
  return n > 1e-12 ? Vec3(d / n) : Vec3(-Vec3::UnitZ());
}

}  // namespace

void DescriptorOptions::validate() const {
  if (!(logit_epsilon > 0.0 && logit_epsilon < 0.5))
    throw ParameterError("descriptor options: logit_epsilon must be in (0, 0.5), got " + fmt(logit_epsilon));
  trajectory.validate();
}

DescriptorPlan::DescriptorPlan(const Linkage& linkage, int m, DescriptorOptions options)
    : body_(linkage), basis_(m), options_(options) {
  options_.validate();
  const Linkage& lk = body_.linkage();
  const auto& paths = lk.input_paths();
  path_offsets_.assign(paths.size(), 0);
  // The end marker's trajectory first, then the other input paths in input order.
  for (int pass = 0; pass < 2; ++pass)
    for (std::size_t i = 0; i < paths.size(); ++i) {
      const InputPath& p = paths[i];
      if ((p.kind == PathKind::Endpoint) != (pass == 0)) continue;
      path_offsets_[i] = static_cast<int>(kinds_.size());
      const std::string& name = lk.marker_name(p.marker);
      if (p.kind == PathKind::Endpoint && options_.radial == RadialCoding::Vector) {
        for (auto [k, s] : {std::pair{CurveKind::Progress, ".p"}, {CurveKind::RadialZero, ".w1"},
                            {CurveKind::RadialQuarter, ".w2"}}) {
          kinds_.push_back(k);
          names_.push_back(name + s);
        }
      } else if (p.kind == PathKind::Endpoint) {
        for (auto [k, s] : {std::pair{CurveKind::Progress, ".p"}, {CurveKind::Radial, ".r"},
                            {CurveKind::CosPhi, ".cos_phi"}, {CurveKind::SinPhi, ".sin_phi"}}) {
          kinds_.push_back(k);
          names_.push_back(name + s);
        }
      } else {
        for (auto [k, s] : {std::pair{CurveKind::PathX, ".x"}, {CurveKind::PathY, ".y"}, {CurveKind::PathZ, ".z"}}) {
          kinds_.push_back(k);
          names_.push_back(name + s);
        }
      }
    }
  body_offset_ = static_cast<int>(kinds_.size());
  for (int c = 0; c < body_.chain_count(); ++c) {
    const ChainPlan* cp = body_.closed_plan(c);
    for (int j = 0; j < body_.chain_param_count(c); ++j) {
      CurveKind k = CurveKind::Direction;
      if (cp != nullptr) {
        const ParamKind pk = cp->param_kind(j);
        k = is_stretch(pk) ? CurveKind::LogitQ : CurveKind::Normal;
      }
      kinds_.push_back(k);
      names_.push_back(body_.param_name(body_.chain_offset(c) + j));
    }
  }
  if (options_.normals == NormalFrame::Transport) {
    const ChainPlan* main = body_.closed_plan(0);
    if (main == nullptr) throw ParameterError("descriptor options: transport normals need a closed main chain");
    for (const PivotStep& st : main->steps())
      if (st.parent < 0) transported_normal_ = body_.chain_offset(0) + st.param_offset + st.stretch_count();
    for (int k = 0; k < 3; ++k) {
      std::string& n = names_[static_cast<std::size_t>(body_offset_ + transported_normal_ + k)];
      n[n.size() - 2] = 't';  // ".nx" -> ".tx"
    }
  }
}

std::string coding_name(const DescriptorOptions& o) {
  return std::string(o.radial == RadialCoding::Vector ? "vector" : "polar") + "+" +
         (o.normals == NormalFrame::Transport ? "transport" : "world");
}

std::string DescriptorPlan::coding_name() const { return mopred::coding_name(options_); }

void parse_coding(const std::string& text, DescriptorOptions& options) {
  const auto plus = text.find('+');
  const std::string r = text.substr(0, plus), n = plus == std::string::npos ? "" : text.substr(plus + 1);
  if ((r != "polar" && r != "vector") || (n != "world" && n != "transport"))
    throw ParameterError("descriptor coding: expected polar+world, vector+world, polar+transport or vector+transport, got '" +
                         text + "'");
  options.radial = r == "vector" ? RadialCoding::Vector : RadialCoding::Polar;
  options.normals = n == "transport" ? NormalFrame::Transport : NormalFrame::World;
}

Descriptor encode_descriptor(const DescriptorPlan& plan, const Motion& motion, BSplineFitCache* cache) {
  const Linkage& lk = plan.linkage();
  if (motion.marker_count() != lk.marker_count())
    throw ParameterError("encode descriptor: the motion has " + std::to_string(motion.marker_count()) +
                         " markers; linkage '" + lk.id() + "' has " + std::to_string(lk.marker_count()));
  for (int i = 0; i < lk.marker_count(); ++i)
    if (motion.markers()[i] != lk.marker_name(i))
      throw ParameterError("encode descriptor: marker " + std::to_string(i) + " of the motion is '" +
                           motion.markers()[i] + "', linkage '" + lk.id() + "' expects '" +
                           lk.marker_name(i) + "' (motions must be in linkage marker order)");
  const int frames = motion.frame_count();
  const int m = plan.m();
  if (frames < m)
    throw ParameterError("encode descriptor: the motion has " + std::to_string(frames) +
                         " frames; a descriptor with " + std::to_string(m) + " coefficients needs at least " +
                         std::to_string(m));
  std::optional<BSplineFit> own;
  if (cache != nullptr && cache->basis().size() != m)
    throw ParameterError("encode descriptor: the fit cache has m = " + std::to_string(cache->basis().size()) +
                         ", the plan m = " + std::to_string(m));
  const BSplineFit& fit = cache != nullptr ? cache->get(frames) : own.emplace(plan.basis(), frames);

  Descriptor d;
  d.linkage_id = lk.id();
  d.linkage_version = lk.version();
  d.radial = plan.options().radial;
  d.normals = plan.options().normals;
  d.rate_hz = motion.rate_hz();
  d.frame_count = frames;
  d.duration_s = motion.duration_s();
  const int end = lk.end_marker();
  d.start = motion.at(0, end);
  d.target = motion.at(frames - 1, end);
  d.coefficients.resize(m, plan.curve_count());

  // Segment lengths: the median over frames of each link's measured length.
  {
    std::vector<std::vector<double>> per_link(lk.link_count());
    for (int f = 0; f < frames; ++f) {
      const std::vector<double> l = measure_link_lengths(lk, motion.frame(f));
      for (int k = 0; k < lk.link_count(); ++k) per_link[k].push_back(l[k]);
    }
    for (auto& v : per_link) d.link_lengths_m.push_back(median(v));
  }

  // Input paths.
  const auto& paths = lk.input_paths();
  for (std::size_t i = 0; i < paths.size(); ++i) {
    const InputPath& p = paths[i];
    d.anchors.push_back(motion.at(0, p.marker));
    const int off = plan.path_offset(static_cast<int>(i));
    Eigen::MatrixXd xyz(frames, 3);
    for (int f = 0; f < frames; ++f) xyz.row(f) = motion.at(f, p.marker).transpose();
    if (p.kind == PathKind::Endpoint) {
      if (plan.options().radial == RadialCoding::Vector)
        d.coefficients.middleCols(off, EndpointVectorCurve::count) =
            encode_endpoint_vector_coefficients(xyz, d.start, d.target, fit, plan.options().trajectory);
      else
        d.coefficients.middleCols(off, EndpointCurve::count) =
            encode_endpoint_coefficients(xyz, d.start, d.target, fit, plan.options().trajectory);
      continue;
    }
    if (p.kind == PathKind::Displacement) xyz.rowwise() -= d.anchors.back().transpose();
    if (p.kind == PathKind::Relative)
      for (int f = 0; f < frames; ++f) xyz.row(f) -= motion.at(f, p.relative_to).transpose();
    d.coefficients.middleCols(off, 3) = fit.fit(xyz);
  }

  // Body parameters, frame by frame.
  const BodyPlan& body = plan.body();
  Eigen::MatrixXd samples(frames, body.param_count());
  BodyWorkspace ws(body);
  Eigen::VectorXd params(body.param_count());
  const int tn = plan.transported_normal();
  const Chain& main_chain = lk.chains()[0];
  for (int f = 0; f < frames; ++f) {
    encode_body(body, motion.frame(f), params, ws);
    if (tn >= 0) {
      const Vec3 u = main_axis(motion.at(f, main_chain.markers.front()), motion.at(f, main_chain.markers.back()));
      params.segment<3>(tn) = transport(u, params.segment<3>(tn), true);
    }
    samples.row(f) = params.transpose();
  }
  const double eps = plan.options().logit_epsilon;
  for (int j = 0; j < body.param_count(); ++j)
    if (plan.curve_kind(plan.body_offset() + j) == CurveKind::LogitQ)
      for (int f = 0; f < frames; ++f) samples(f, j) = logit(samples(f, j), eps);
  d.coefficients.middleCols(plan.body_offset(), body.param_count()) = fit.fit(samples);
  return d;
}

void check_descriptor(const DescriptorPlan& plan, const Descriptor& d) {
  const Linkage& lk = plan.linkage();
  auto bad = [](const std::string& what) { throw ParameterError("descriptor: " + what); };
  if (d.linkage_id != lk.id() || d.linkage_version != lk.version())
    bad("linkage " + d.linkage_id + " v" + std::to_string(d.linkage_version) + " does not match " + lk.id() +
        " v" + std::to_string(lk.version()));
  if (d.radial != plan.options().radial || d.normals != plan.options().normals) {
    DescriptorOptions o;
    o.radial = d.radial;
    o.normals = d.normals;
    bad("coded " + coding_name(o) + ", the plan codes " + plan.coding_name() + " (re-encode the motion)");
  }
  if (d.coefficients.rows() != plan.m() || d.coefficients.cols() != plan.curve_count())
    bad("coefficients are " + std::to_string(d.coefficients.rows()) + " x " + std::to_string(d.coefficients.cols()) +
        ", expected m x curves = " + std::to_string(plan.m()) + " x " + std::to_string(plan.curve_count()));
  if (!d.coefficients.allFinite()) bad("a coefficient is not finite");
  if (static_cast<int>(d.link_lengths_m.size()) != lk.link_count())
    bad(std::to_string(d.link_lengths_m.size()) + " link lengths, expected " + std::to_string(lk.link_count()));
  for (double l : d.link_lengths_m)
    if (!(std::isfinite(l) && l > 0.0)) bad("a link length is not finite and > 0");
  if (d.anchors.size() != lk.input_paths().size())
    bad(std::to_string(d.anchors.size()) + " anchors, expected " + std::to_string(lk.input_paths().size()));
  for (const Vec3& a : d.anchors)
    if (!a.allFinite()) bad("an anchor is not finite");
  if (!d.start.allFinite() || !d.target.allFinite()) bad("start or target is not finite");
  if (!(std::isfinite(d.duration_s) && d.duration_s > 0.0)) bad("duration_s must be finite and > 0, got " + fmt(d.duration_s));
  if (!(std::isfinite(d.rate_hz) && d.rate_hz > 0.0)) bad("rate_hz must be finite and > 0, got " + fmt(d.rate_hz));
}

DescriptorWorkspace::DescriptorWorkspace(const DescriptorPlan& plan)
    : body(plan.body()),
      values(plan.curve_count()),
      params(plan.body().param_count()),
      posture(3, plan.linkage().marker_count()),
      requested(3, plan.linkage().marker_count()) {
  posture.setZero();
  requested.setZero();
}

Motion decode_descriptor(const DescriptorPlan& plan, const Descriptor& d, const BodyLengths& lengths,
                         const DecodeRequest& request, DescriptorWorkspace& ws,
                         DescriptorDecodeReport* report) {
  check_descriptor(plan, d);
  const Linkage& lk = plan.linkage();
  const Vec3 start = request.start.value_or(d.start);
  const Vec3 target = request.target.value_or(d.target);
  const double duration = request.duration_s.value_or(d.duration_s);
  const double rate = request.rate_hz.value_or(d.rate_hz);
  if (!start.allFinite()) throw ParameterError("decode: start is not finite");
  if (!target.allFinite()) throw ParameterError("decode: target is not finite");
  if (!(std::isfinite(duration) && duration > 0.0))
    throw ParameterError("decode: duration_s must be finite and > 0, got " + fmt(duration));
  if (!(std::isfinite(rate) && rate > 0.0)) throw ParameterError("decode: rate_hz must be finite and > 0, got " + fmt(rate));
  if (duration * rate > 1e6) throw ParameterError("decode: duration x rate gives more than a million frames");
  if (static_cast<int>(lengths.links_m().size()) != lk.link_count())
    throw ParameterError("decode: lengths are for " + std::to_string(lengths.links_m().size()) + " links, linkage '" +
                         lk.id() + "' has " + std::to_string(lk.link_count()));
  const auto& paths = lk.input_paths();
  if (!request.anchors.empty() && request.anchors.size() != paths.size())
    throw ParameterError("decode: " + std::to_string(request.anchors.size()) + " anchors given, linkage '" + lk.id() +
                         "' has " + std::to_string(paths.size()) + " input paths");
  std::vector<Vec3> anchors = d.anchors;
  for (std::size_t i = 0; i < request.anchors.size(); ++i)
    if (request.anchors[i]) {
      if (!request.anchors[i]->allFinite()) throw ParameterError("decode: anchor of '" + lk.marker_name(paths[i].marker) + "' is not finite");
      anchors[i] = *request.anchors[i];
    }

  const int frames = std::max(2, static_cast<int>(std::lround(duration * rate)) + 1);
  const BSplineBasis& basis = plan.basis();
  const BodyPlan& body = plan.body();
  const int end = lk.end_marker();
  const Eigen::MatrixXd end_path =
      plan.options().radial == RadialCoding::Vector
          ? decode_endpoint_vector_coefficients(d.coefficients.middleCols(0, EndpointVectorCurve::count), basis,
                                                start, target, frames, plan.options().trajectory)
          : decode_endpoint_coefficients(d.coefficients.middleCols(0, EndpointCurve::count), basis, start, target,
                                         frames, plan.options().trajectory);
  const int tn = plan.transported_normal();
  const Chain& main_chain = lk.chains()[0];

  Eigen::Matrix3Xd data(3, static_cast<Eigen::Index>(frames) * lk.marker_count());
  DecodeOptions options;
  options.nearest_reachable = true;
  std::vector<ClampRecord> clamps;
  std::array<double, 4> b{};
  for (int f = 0; f < frames; ++f) {
    const double t = f == frames - 1 ? 1.0 : static_cast<double>(f) / (frames - 1);
    const int first = basis.evaluate_local(t, b);
    ws.values.noalias() = b[0] * d.coefficients.row(first).transpose();
    for (int k = 1; k < 4; ++k) ws.values.noalias() += b[k] * d.coefficients.row(first + k).transpose();
    // Inputs: the end marker first, then the others (a relative path after its reference).
    for (int pass = 0; pass < 2; ++pass)
      for (std::size_t i = 0; i < paths.size(); ++i) {
        const InputPath& p = paths[i];
        if ((p.kind == PathKind::Relative) != (pass == 1)) continue;
        Vec3 x;
        if (p.kind == PathKind::Endpoint) {
          x = end_path.row(f).transpose();
        } else {
          x = ws.values.segment<3>(plan.path_offset(static_cast<int>(i)));
          if (p.kind == PathKind::Displacement) x += anchors[i];
          if (p.kind == PathKind::Relative) x += ws.posture.col(p.relative_to);
        }
        ws.posture.col(p.marker) = x;
      }
    for (int j = 0; j < body.param_count(); ++j) {
      const double v = ws.values(plan.body_offset() + j);
      ws.params(j) = plan.curve_kind(plan.body_offset() + j) == CurveKind::LogitQ ? sigmoid(v) : v;
    }
    if (tn >= 0) {
      const Vec3 u = main_axis(ws.posture.col(main_chain.markers.front()), ws.posture.col(main_chain.markers.back()));
      ws.params.segment<3>(tn) = transport(u, ws.params.segment<3>(tn), false);
    }
    ws.requested = ws.posture;
    const BodyDecodeReport r = decode_body(body, lengths, ws.params, ws.posture, ws.body, options);
    if (r.clamped) {
      for (int c : r.clamped_chains) {
        const Chain& ch = lk.chains()[c];
        const int distal = ch.markers.back();
        if (c == 0 && (f == 0 || f == frames - 1)) {
          const double dist = (ws.requested.col(distal) - ws.requested.col(ch.markers.front())).norm();
          throw UnreachableError("decode: the " + std::string(f == 0 ? "start" : "target") + " of '" +
                                     lk.marker_name(end) + "' is " + fmt(dist) + " m from '" +
                                     lk.marker_name(ch.markers.front()) + "'; the main chain reaches " +
                                     fmt(lengths.closed(0)->min_reach_m()) + " to " +
                                     fmt(lengths.closed(0)->total_m()) + " m",
                                 dist, lengths.closed(0)->min_reach_m(), lengths.closed(0)->total_m());
        }
        const double shift = (ws.posture.col(distal) - ws.requested.col(distal)).norm();
        auto it = std::find_if(clamps.begin(), clamps.end(), [&](const ClampRecord& cr) { return cr.chain == ch.name; });
        if (it == clamps.end()) {
          clamps.push_back(ClampRecord{ch.name, f, f, 0, 0.0});
          it = clamps.end() - 1;
        }
        it->last_frame = f;
        it->frames += 1;
        it->max_shift_m = std::max(it->max_shift_m, shift);
      }
      // A relative path follows its reference as decoded; a clamp moved only the clamped distal.
    }
    data.middleCols(static_cast<Eigen::Index>(f) * lk.marker_count(), lk.marker_count()) = ws.posture;
  }
  if (report != nullptr) report->clamps = std::move(clamps);
  std::vector<std::string> names;
  for (int i = 0; i < lk.marker_count(); ++i) names.push_back(lk.marker_name(i));
  return Motion(std::move(names), rate, std::move(data));
}

}  // namespace mopred
