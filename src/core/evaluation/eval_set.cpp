// The trials of an evaluation. See include/mopred/evaluation/eval_set.hpp.
#include "mopred/evaluation/eval_set.hpp"

#include <algorithm>
#include <cmath>
#include <set>
#include <string>

#include "mopred/chain/body_plan.hpp"

namespace mopred {
namespace {

std::string joined(const std::vector<std::string>& names) {
  std::string s;
  for (const auto& n : names) s += (s.empty() ? "" : ", ") + n;
  return s;
}

std::vector<std::string> linkage_markers(const Linkage& lk) {
  std::vector<std::string> names;
  for (int m = 0; m < lk.marker_count(); ++m) names.push_back(lk.marker_name(m));
  return names;
}

double median_of(std::vector<double>& v) {
  const std::size_t mid = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(mid), v.end());
  const double upper = v[mid];
  if (v.size() % 2 == 1) return upper;
  return 0.5 * (*std::max_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(mid)) + upper);
}

// Per link, the median over frames of the measured length.
std::vector<double> median_link_lengths(const Linkage& lk, const Motion& motion) {
  const int frames = motion.frame_count();
  std::vector<std::vector<double>> per_link(static_cast<std::size_t>(lk.link_count()));
  for (auto& v : per_link) v.reserve(static_cast<std::size_t>(frames));
  for (int f = 0; f < frames; ++f) {
    const std::vector<double> l = measure_link_lengths(lk, motion.frame(f));
    for (std::size_t k = 0; k < l.size(); ++k) per_link[k].push_back(l[k]);
  }
  std::vector<double> out;
  for (auto& v : per_link) out.push_back(median_of(v));
  return out;
}

// Sorted distinct labels and the index of each item's label.
void group(const std::vector<std::string>& labels, std::vector<std::string>& names, std::vector<int>& index_of) {
  const std::set<std::string> distinct(labels.begin(), labels.end());
  names.assign(distinct.begin(), distinct.end());
  index_of.clear();
  for (const auto& l : labels)
    index_of.push_back(static_cast<int>(std::lower_bound(names.begin(), names.end(), l) - names.begin()));
}

}  // namespace

EvalSet::EvalSet(Linkage linkage, std::vector<EvalTrial> trials, int samples)
    : linkage_(std::move(linkage)), trials_(std::move(trials)), samples_(samples),
      end_marker_(linkage_.chains().front().markers.back()) {
  if (trials_.empty()) throw ParameterError("evaluation set: no trials");
  if (samples_ < 2)
    throw ParameterError("evaluation set: expected at least 2 grid samples, got " + std::to_string(samples_));
  const std::vector<std::string> names = linkage_markers(linkage_);
  std::set<std::int64_t> ids;
  std::vector<std::string> subject_labels, task_labels;
  for (const EvalTrial& t : trials_) {
    const std::string where = "evaluation set: trial " + std::to_string(t.id);
    if (!ids.insert(t.id).second) throw ParameterError(where + " appears twice");
    if (t.subject.empty()) throw ParameterError(where + " has no subject");
    if (t.task.empty()) throw ParameterError(where + " has no task key");
    if (t.motion.markers() != names)
      throw ParameterError(where + ": markers " + joined(t.motion.markers()) + " are not those of linkage '" +
                           linkage_.id() + "' in its order (" + joined(names) + ")");
    if (t.motion.frame_count() < 2)
      throw ParameterError(where + " has " + std::to_string(t.motion.frame_count()) +
                           " frame; expected at least 2");
    if (t.stature_m && !(std::isfinite(*t.stature_m) && *t.stature_m > 0.0))
      throw ParameterError(where + ": stature " + std::to_string(*t.stature_m) + " m; expected a finite stature > 0");
    subject_labels.push_back(t.subject);
    task_labels.push_back(t.task);
  }
  group(subject_labels, subjects_, subject_of_);
  group(task_labels, tasks_, task_of_);
  normalized_.reserve(trials_.size());
  queries_.reserve(trials_.size());
  for (std::size_t i = 0; i < trials_.size(); ++i) {
    const EvalTrial& t = trials_[i];
    normalized_.push_back(time_normalize(t.motion, samples_));
    EvalQuery q;
    q.index = static_cast<int>(i);
    q.trial_id = t.id;
    q.subject = t.subject;
    q.task = t.task;
    q.start = t.motion.at(0, end_marker_);
    q.target = t.motion.at(t.motion.frame_count() - 1, end_marker_);
    q.stature_m = t.stature_m;
    q.sex = t.sex;
    q.link_lengths_m = median_link_lengths(linkage_, t.motion);
    q.duration_s = t.motion.duration_s();
    q.labels = t.labels;
    for (const InputPath& p : linkage_.input_paths()) q.anchors.push_back(t.motion.at(0, p.marker));
    queries_.push_back(std::move(q));
  }
}

std::optional<int> EvalSet::find_task(std::string_view task) const {
  const auto it = std::lower_bound(tasks_.begin(), tasks_.end(), task);
  if (it == tasks_.end() || *it != task) return std::nullopt;
  return static_cast<int>(it - tasks_.begin());
}

std::vector<int> EvalSet::metric_markers(const ErrorMetric& metric) const {
  if (metric.samples != samples_)
    throw ParameterError("error metric: " + std::to_string(metric.samples) + " grid samples; the evaluation set uses " +
                         std::to_string(samples_));
  std::vector<int> idx;
  if (metric.markers.empty()) {
    for (int m = 0; m < linkage_.marker_count(); ++m) idx.push_back(m);
    return idx;
  }
  std::string missing;
  for (const auto& n : metric.markers) {
    const auto m = linkage_.find_marker(n);
    if (!m) missing += (missing.empty() ? "'" : ", '") + n + "'";
    else if (std::find(idx.begin(), idx.end(), *m) != idx.end())
      throw ParameterError("error metric: marker '" + n + "' is listed twice");
    else idx.push_back(*m);
  }
  if (!missing.empty())
    throw ParameterError("error metric: linkage '" + linkage_.id() + "' has no marker " + missing + " (markers: " +
                         joined(linkage_markers(linkage_)) + ")");
  return idx;
}

}  // namespace mopred
