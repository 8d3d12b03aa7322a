#pragma once
/// @file eval_set.hpp
/// EvalSet: the observed trials an evaluation predicts and learns from, with what every fold
/// needs computed once (their time-normalised motions, starts and targets, measured segment
/// lengths, subject and task groups). Built from values (the CLI loads them from a database);
/// immutable afterwards and shared by the cross-validation, the baselines and the runner.
#include <cstdint>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "mopred/evaluation/eval_query.hpp"
#include "mopred/evaluation/motion_error.hpp"
#include "mopred/linkage/linkage.hpp"

namespace mopred {

/// One observed trial.
struct EvalTrial {
  std::int64_t id = 0;   ///< trial id, unique in the set (reported with every error)
  std::string subject;   ///< subject id, non-empty
  std::string task;      ///< task key, non-empty: trials with equal keys are the same task
  std::optional<double> stature_m;  ///< the subject's stature when known (finite, > 0)
  Motion motion;         ///< clean observed motion, markers in linkage order, >= 2 frames
  std::optional<std::string> sex = std::nullopt;  ///< the subject's sex when known
  /// Further covariates a regression formula may read (regression_method.hpp), as text: the
  /// trial's labels (e.g. from, to, task) and its subject's attributes (age, mass_kg, ...).
  std::map<std::string, std::string> labels = {};
};

class EvalSet {
 public:
  /// @param linkage  the linkage of every trial: its marker order, its links (segment lengths)
  ///                 and its main chain's distal marker (the end marker: start and target)
  /// @param trials   at least one trial
  /// @param samples  grid size of the time normalisation (>= 2)
  /// @throws ParameterError naming the trial: markers that are not the linkage's (in its order),
  ///   fewer than 2 frames, an empty subject or task, a duplicate id, a bad stature; and for no
  ///   trials or samples < 2.
  EvalSet(Linkage linkage, std::vector<EvalTrial> trials, int samples = kDefaultGridSamples);

  [[nodiscard]] int size() const noexcept { return static_cast<int>(trials_.size()); }
  [[nodiscard]] const Linkage& linkage() const noexcept { return linkage_; }
  [[nodiscard]] int samples() const noexcept { return samples_; }
  /// Index (linkage order) of the end marker, the main chain's distal marker.
  [[nodiscard]] int end_marker() const noexcept { return end_marker_; }

  [[nodiscard]] const EvalTrial& trial(int i) const { return trials_.at(static_cast<std::size_t>(i)); }
  /// Trial i's motion on the grid (time_normalize with samples()).
  [[nodiscard]] const Motion& normalized(int i) const { return normalized_.at(static_cast<std::size_t>(i)); }
  /// End marker at the first / last frame of trial i (metres).
  [[nodiscard]] const Vec3& start(int i) const { return queries_.at(static_cast<std::size_t>(i)).start; }
  [[nodiscard]] const Vec3& target(int i) const { return queries_.at(static_cast<std::size_t>(i)).target; }
  /// What a method is told when trial i is held out.
  [[nodiscard]] const EvalQuery& query(int i) const { return queries_.at(static_cast<std::size_t>(i)); }

  /// Subject ids and task keys, sorted; subject_index(i) / task_index(i) index into them.
  [[nodiscard]] const std::vector<std::string>& subjects() const noexcept { return subjects_; }
  [[nodiscard]] const std::vector<std::string>& tasks() const noexcept { return tasks_; }
  [[nodiscard]] int subject_index(int i) const { return subject_of_.at(static_cast<std::size_t>(i)); }
  [[nodiscard]] int task_index(int i) const { return task_of_.at(static_cast<std::size_t>(i)); }
  /// Index of a task key in tasks(), or nullopt.
  [[nodiscard]] std::optional<int> find_task(std::string_view task) const;

  /// Marker indices (linkage order) of a metric's markers; every marker for an empty list.
  /// @throws ParameterError naming the markers the linkage lacks (with the linkage's markers),
  ///   a marker listed twice, or a metric whose samples differ from samples().
  [[nodiscard]] std::vector<int> metric_markers(const ErrorMetric& metric) const;

 private:
  Linkage linkage_;
  std::vector<EvalTrial> trials_;
  int samples_;
  int end_marker_;
  std::vector<Motion> normalized_;
  std::vector<EvalQuery> queries_;
  std::vector<std::string> subjects_, tasks_;
  std::vector<int> subject_of_, task_of_;
};

}  // namespace mopred
