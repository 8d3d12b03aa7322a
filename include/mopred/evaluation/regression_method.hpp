#pragma once
/// @file regression_method.hpp
/// The functional regression method under evaluation (Faraway 2003, docs/regression.md): for each
/// cross-validation fold the descriptor model (regression/descriptor_model.hpp, the fit behind
/// `mopred regress`) is refitted on the fold's training trials only, then the held-out trial's
/// descriptor is predicted from its covariates and decoded, as knn's average is, for its segment
/// lengths, start, target and Displacement anchors (predictor_methods.hpp, held_out_subject).
///
/// A fold is fitted once: the fit is kept with the training list it was made from and reused while
/// the runner asks for queries with the same list (evaluate() goes fold by fold), so
/// leave-one-subject-out fits once per subject and leave-one-motion-out once per trial. A fit that
/// fails (collinear covariates in the fold, a region too small, ...) fails every query of the fold
/// with its message, also without refitting.
///
/// Covariates (the names of `mopred regress`): stature, sex (factor f / m), subject (factor),
/// target_x .. target_z, start_x .. start_z (the end marker at the last / first frame), and any
/// other name from the trial's labels (EvalTrial::labels: metadata columns, subject attributes such
/// as age and mass_kg): numeric when every trial's value is a number, else a factor. The training
/// trials' values come from the set, the held-out trial's from its EvalQuery (never its motion but
/// its start and target, as knn). A factor level the fold has not seen (e.g. `subject` under
/// leave-one-subject-out) fails the query, naming the level. By region: the experimental target of
/// a trial is its `to` label.
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "mopred/evaluation/predictor_methods.hpp"
#include "mopred/regression/covariate_table.hpp"

namespace mopred {

/// The covariates the formula reads, in order of first appearance. @throws ParameterError when the
/// formula does not parse (the message names the token and position).
[[nodiscard]] std::vector<std::string> formula_covariates(const std::string& formula);

/// The covariate table of the set's trials `rows` for the covariates `names`.
/// @throws ParameterError for a name no trial offers (listing what they offer) or a trial lacking a
///   value (naming the trial and subject).
[[nodiscard]] regression::CovariateTable trial_covariates(const EvalSet& set, std::span<const int> rows,
                                                          const std::vector<std::string>& names);

/// The one-row covariate table of a held-out trial for a fitted model (its covariates by type).
/// @throws ParameterError for a covariate the query lacks, or a non-number for a numeric one.
[[nodiscard]] regression::CovariateTable query_covariates(const regression::DescriptorModel& model,
                                                          const EvalQuery& query);

/// Checks the settings of the regression method on a set before any fold is fitted: a formula,
/// that it parses, that every trial has every covariate it reads (trial_covariates over the whole
/// set), a `to` label on every trial for by_region, and the length source (check_length_source).
/// @throws ParameterError naming the problem.
void check_regression_params(const EvalSet& set, const MethodParams& params, const StatureModel* model);

/// The fold models and predictions of one configuration (not thread safe).
class HeldOutRegression {
 public:
  /// @throws as check_regression_params, or for params.m != d.m(). `d` and `model` must outlive this.
  HeldOutRegression(const EvalDescriptors& d, MethodParams params, const StatureModel* model = nullptr);

  /// The prediction of held-out trial `query` from the model of the training trials `training`
  /// (EvalSet indices; refitted only when the list differs from the last one's). Training trials
  /// without a descriptor are not fitted. @throws ParameterError (the fold's fit failed: "regression
  /// fit on the N training motions of trial T's fold: ..."; an unseen factor level; a training list
  /// containing the query), UnreachableError, LengthError: each a mopred::Error.
  [[nodiscard]] Prediction predict(const EvalQuery& query, std::span<const int> training);

  /// The trials (EvalSet indices, ascending) the current fold model was fitted on; empty before
  /// the first fit.
  [[nodiscard]] const std::vector<int>& fitted() const noexcept { return fitted_; }
  /// Fits made so far (successful or not).
  [[nodiscard]] int fits() const noexcept { return fits_; }
  /// The current fold model; nullptr before the first fit or when it failed.
  [[nodiscard]] const regression::DescriptorModel* model() const noexcept { return fold_model_.get(); }

 private:
  void refit(std::span<const int> training);

  const EvalDescriptors* d_;
  MethodParams params_;
  const StatureModel* stature_model_;
  std::vector<std::string> names_;
  std::vector<int> training_, fitted_;
  bool have_fold_ = false;
  int fits_ = 0;
  std::unique_ptr<regression::DescriptorModel> fold_model_;
  std::string fit_error_;
  DescriptorWorkspace ws_;
};

/// HeldOutRegression as a Predict (its motion). @throws as the constructor.
[[nodiscard]] Predict make_regression_method(const EvalDescriptors& d, const MethodParams& params,
                                             const StatureModel* model = nullptr);

}  // namespace mopred
