#include "mopred/predict/predictor.hpp"

#include <algorithm>
#include <cmath>

namespace mopred {

const char* method_name(Method m) noexcept {
  switch (m) {
    case Method::Knn: return "knn";
    case Method::Warp: return "warp";
    case Method::Regression: return "regression";
  }
  return "knn";
}

Method parse_method(const std::string& text) {
  if (text == "knn") return Method::Knn;
  if (text == "warp") return Method::Warp;
  if (text == "regression") return Method::Regression;
  throw ParameterError("method: expected knn, warp or regression, got '" + text + "'");
}

Predictor::Predictor(const Linkage& linkage, int m, std::vector<Exemplar> exemplars,
                     std::vector<Descriptor> descriptors, double blend_fraction,
                     const DescriptorOptions& options)
    : plan_(linkage, m, options),
      exemplars_(std::move(exemplars)),
      descriptors_(std::move(descriptors)),
      table_(exemplars_) {
  if (exemplars_.size() != descriptors_.size())
    throw ParameterError("predictor: " + std::to_string(exemplars_.size()) + " exemplars for " +
                         std::to_string(descriptors_.size()) + " descriptors");
  for (std::size_t i = 0; i < descriptors_.size(); ++i) {
    try {
      check_descriptor(plan_, descriptors_[i]);
    } catch (const ParameterError& e) {
      throw ParameterError("predictor: trial " + std::to_string(exemplars_[i].trial_id) + ": " + e.what());
    }
  }
  std::map<std::string, std::vector<int>> by_task;
  for (int i = 0; i < static_cast<int>(exemplars_.size()); ++i) by_task[exemplars_[i].task].push_back(i);
  for (const auto& [task, rows] : by_task) task_tables_.emplace(task, NeighbourTable(exemplars_, rows));
  if (!(blend_fraction > 0.0 && blend_fraction <= 1.0))
    throw ParameterError("predictor: blend_fraction must be in (0, 1]");
  // The fading offset profile 1 - s(t / blend) (s: minimum jerk), fitted with its ends fixed.
  const int samples = 401;
  Eigen::MatrixXd g(samples, 1);
  for (int i = 0; i < samples; ++i) {
    const double u = std::min(1.0, static_cast<double>(i) / (samples - 1) / blend_fraction);
    g(i, 0) = 1.0 - u * u * u * (10.0 - 15.0 * u + 6.0 * u * u);
  }
  const BSplineFit fit(plan_.basis(), samples);
  blend_ = fit.fit_with_ends(g, Eigen::VectorXd::Ones(1), Eigen::VectorXd::Zero(1)).col(0);
}

int Predictor::find_trial(std::int64_t trial_id) const noexcept {
  for (int i = 0; i < size(); ++i)
    if (exemplars_[i].trial_id == trial_id) return i;
  return -1;
}

Prediction Predictor::predict(const SubjectSpec& subject, const std::optional<Vec3>& start,
                              std::span<const PhaseSpec> phases, const PredictOptions& options,
                              DescriptorWorkspace& ws) const {
  if (options.method == Method::Regression)
    throw ParameterError("predict: the regression method needs a fitted model (mopred regress), not the stored motions");
  if (options.k < 1) throw ParameterError("predict: k must be >= 1, got " + std::to_string(options.k));
  if (options.warp_trial && (options.method != Method::Warp || phases.size() != 1))
    throw ParameterError("predict: a warp trial is for the warp method with a single phase");
  const auto choose = [&](std::size_t i, const PhaseSpec& ph, const std::optional<Vec3>& phase_start) {
    PhasePrediction pp;
    pp.task = ph.task.value_or("");
    NeighbourQuery q{ph.target, phase_start, subject.stature_m, subject.sex, subject.age, ph.task};
    const std::string phase_name =
        phases.size() > 1 ? "phase " + std::to_string(i + 1) + (ph.task ? " (" + *ph.task + ")" : "") : "the task";
    if (options.warp_trial) {
      const int idx = find_trial(*options.warp_trial);
      if (idx < 0) throw ParameterError("predict: no stored descriptor for trial " + std::to_string(*options.warp_trial));
      pp.neighbours.push_back(Neighbour{idx, *options.warp_trial, 1, 0.0, 1.0,
                                        ph.target ? (exemplars_[idx].target - *ph.target).norm() : 0.0});
    } else {
      // A task's candidates are read from its own table (contiguous, no string compare per motion).
      const int k = options.method == Method::Warp ? 1 : options.k;
      if (ph.task) {
        auto it = task_tables_.find(*ph.task);
        q.task.reset();
        if (it != task_tables_.end()) pp.neighbours = select_neighbours(it->second, q, options.scheme, k, options.allowed);
      } else {
        pp.neighbours = select_neighbours(table_, q, options.scheme, k, options.allowed);
      }
    }
    if (pp.neighbours.empty())
      throw ParameterError("predict: no stored motion " + (ph.task ? "with task '" + *ph.task + "' " : std::string()) +
                           "to predict " + phase_name + " from");
    std::vector<const Descriptor*> ds;
    std::vector<double> w;
    for (const Neighbour& nb : pp.neighbours) {
      ds.push_back(&descriptors_[nb.index]);
      w.push_back(nb.weight);
    }
    pp.descriptor = ds.size() == 1 ? *ds[0] : combine_descriptors(ds, w, options.average);
    return pp;
  };
  return predict(subject, start, phases, options, choose, ws);
}

Prediction Predictor::predict(const SubjectSpec& subject, const std::optional<Vec3>& start,
                              std::span<const PhaseSpec> phases, const PredictOptions& options,
                              const PhaseDescriptorSource& source, DescriptorWorkspace& ws) const {
  const Linkage& lk = plan_.linkage();
  if (phases.empty()) throw ParameterError("predict: no phases");
  if (options.rate_hz && !(std::isfinite(*options.rate_hz) && *options.rate_hz > 0.0))
    throw ParameterError("predict: rate_hz must be finite and > 0");
  if (static_cast<int>(subject.lengths_m.size()) != lk.link_count())
    throw ParameterError("predict: " + std::to_string(subject.lengths_m.size()) + " segment lengths given, linkage '" +
                         lk.id() + "' has " + std::to_string(lk.link_count()) + " links");
  if (!subject.anchors.empty() && subject.anchors.size() != lk.input_paths().size())
    throw ParameterError("predict: " + std::to_string(subject.anchors.size()) + " anchors given, linkage '" + lk.id() +
                         "' has " + std::to_string(lk.input_paths().size()) + " input paths");
  const BodyLengths lengths(plan_.body(), subject.lengths_m);  // throws LengthError for bad lengths

  std::vector<PhasePrediction> done;
  std::vector<Motion> pieces;
  std::optional<Vec3> phase_start = start;
  double rate = options.rate_hz.value_or(0.0);
  const int m = plan_.m();
  for (std::size_t i = 0; i < phases.size(); ++i) {
    const PhaseSpec& ph = phases[i];
    PhasePrediction pp = source(i, ph, phase_start);
    DecodeRequest req;
    req.start = phase_start.value_or(pp.descriptor.start);
    req.target = ph.target.value_or(pp.descriptor.target);
    req.duration_s = ph.duration_s;
    if (rate <= 0.0) rate = pp.descriptor.rate_hz;
    req.rate_hz = rate;
    if (i == 0) {
      req.anchors = subject.anchors;
    } else {
      // Continuity: every curve but the end marker's starts where the previous phase ended.
      const PhasePrediction& prev = done.back();
      Descriptor& d = pp.descriptor;
      for (Eigen::Index c = plan_.end_curve_count(); c < d.coefficients.cols(); ++c) {
        const double delta = prev.descriptor.coefficients(m - 1, c) - d.coefficients(0, c);
        d.coefficients.col(c) += delta * blend_;
      }
      d.anchors = prev.descriptor.anchors;
    }
    pp.start = *req.start;
    pp.target = *req.target;
    DescriptorDecodeReport rep;
    pieces.push_back(decode_descriptor(plan_, pp.descriptor, lengths, req, ws, &rep));
    pp.clamps = std::move(rep.clamps);
    phase_start = *req.target;
    done.push_back(std::move(pp));
  }
  // Concatenate: a later phase's first frame is the previous phase's last.
  const int markers = lk.marker_count();
  int total = pieces[0].frame_count();
  for (std::size_t i = 1; i < pieces.size(); ++i) total += pieces[i].frame_count() - 1;
  Eigen::Matrix3Xd data(3, static_cast<Eigen::Index>(total) * markers);
  int at = 0;
  for (std::size_t i = 0; i < pieces.size(); ++i) {
    const int skip = i == 0 ? 0 : 1;
    const int n = pieces[i].frame_count() - skip;
    data.middleCols(static_cast<Eigen::Index>(at) * markers, static_cast<Eigen::Index>(n) * markers) =
        pieces[i].data().middleCols(static_cast<Eigen::Index>(skip) * markers, static_cast<Eigen::Index>(n) * markers);
    done[i].first_frame = i == 0 ? 0 : at - 1;
    done[i].last_frame = at + n - 1;
    at += n;
  }
  // Clamps are reported in whole-motion frames.
  for (std::size_t i = 1; i < done.size(); ++i)
    for (ClampRecord& c : done[i].clamps) {
      c.first_frame += done[i].first_frame;
      c.last_frame += done[i].first_frame;
    }
  // Every phase is decoded at the same rate.
  return Prediction{Motion(pieces[0].markers(), pieces[0].rate_hz(), std::move(data)), std::move(done)};
}

}  // namespace mopred
