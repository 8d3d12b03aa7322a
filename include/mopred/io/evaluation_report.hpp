#pragma once
/// @file evaluation_report.hpp
/// Reports of an evaluation run (`mopred evaluate`): a JSON document that lists every prediction's
/// error with its trial id, subject and task, and every replicate pair, so that any summary can
/// be recomputed; and a Markdown page with the natural variation, each method's median error and
/// its ratio to the natural variation, naming the markers, the data and the command.
///
/// JSON layout ("format": "mopred-evaluation", "format_version": 1), lengths in metres:
///   command, database, linkage {id, version}, task_key, segment_lengths,
///   data {trials, subjects [...], tasks [...], left_out_duplicates [{trial, duplicate_of}]},
///   metric {markers [...], grid_samples, definition},
///   cv {scheme, folds, seed (k-fold only, else null)},
///   natural_variation {summary, pairs [{trial_a, trial_b, subject, task, distance_m}]},
///   data.not_encoded [{trial, reason}] (trials knn / warp could not use as neighbours),
///   test {database, trial_id_offset} | null (external test: the test trials' ids are offset),
///   methods [{name, method, description, params {k, average, similarity, m, segment_lengths
///             [, formula, fit, by_region: regression only]} | null,
///             summary, ratio_to_natural_variation,
///             predictions [{trial, subject, task, fold, error_m}],
///             failures [{trial, subject, task, fold, message}]}],
///   best {name, method, params, median_m, ratio_to_natural_variation} | null: the configuration
///   of knn or warp with the lowest median error (ties: lower mean, then the first), the one
///   `--save-choice` writes (a regression configuration is never the best: a choice file holds
///   no model)
/// where a summary is {count, min_m, q1_m, median_m, q3_m, max_m, mean_m} or null (no value),
/// and a ratio is a number or null.
#include <cstdint>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "mopred/evaluation/cross_validation.hpp"
#include "mopred/evaluation/eval_set.hpp"
#include "mopred/evaluation/evaluate.hpp"
#include "mopred/evaluation/natural_variation.hpp"
#include "mopred/evaluation/predictor_methods.hpp"

namespace mopred::io {

/// Where a report's figures come from.
struct EvaluationContext {
  std::string command;   ///< the exact command that produced the run
  std::string database;  ///< the data (database path)
  std::string task_key;  ///< how the task keys were formed, e.g. "from->to"
  std::string segment_lengths = "measured";  ///< what the methods were given as segment lengths
  /// Trials left out as exact copies of another (duplicates.hpp): (trial id, id of the original).
  std::vector<std::pair<std::int64_t, std::int64_t>> left_out_duplicates = {};
  /// Trials without a descriptor (no neighbour of knn / warp): (trial id, reason).
  std::vector<std::pair<std::int64_t, std::string>> not_encoded = {};
  std::string test_database = {};   ///< external test: the database predicted ("" none)
  std::int64_t test_id_offset = 0;  ///< external test: report id = test database id + this
};

/// One method's run.
/// One method's run (one configuration of a sweep).
struct MethodEvaluation {
  std::string name, description;  ///< name: the method, or in a sweep the method and its swept settings
  EvalResult result;
  std::string method = {};                      ///< registered method name ("" = name)
  std::optional<MethodParams> params = {};      ///< the settings of knn / warp; nullopt for the baselines
};

/// Index of the best configuration of knn or warp (params set, no formula): the lowest median
/// error, ties to the lower mean, then the first; nullopt when none has a summary.
[[nodiscard]] std::optional<std::size_t> best_configuration(std::span<const MethodEvaluation> methods);

[[nodiscard]] std::string evaluation_report_json(const EvaluationContext& context, const EvalSet& set,
                                                 const CrossValidation& cv, const NaturalVariation& nv,
                                                 std::span<const MethodEvaluation> methods);

[[nodiscard]] std::string evaluation_report_markdown(const EvaluationContext& context, const EvalSet& set,
                                                     const CrossValidation& cv, const NaturalVariation& nv,
                                                     std::span<const MethodEvaluation> methods);

}  // namespace mopred::io
