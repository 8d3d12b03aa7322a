#pragma once
/// @file predictor_methods.hpp
/// The real prediction methods under evaluation: knn and warp of the core Predictor
/// (predict/predictor.hpp, docs/prediction.md), run on the descriptors of an EvalSet's trials so
/// that a held-out trial is predicted only from the training trials its fold allows.
///
/// What a held-out prediction is given (docs/accuracy.md): its start and target (the end marker at
/// its first and last frame), its subject's segment lengths (measured on the trial, or from the
/// subject's stature by a stature model), stature and sex for the neighbour choice, and the
/// first-frame position of every Displacement input path (arm3: the shoulder, where the subject
/// stands), a known input like start and target. Never its motion.
///
/// Neighbours are chosen only among the fold's training trials (a mask over the Predictor's
/// exemplars): never the held-out trial, and under leave-one-subject-out no trial of its subject.
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "mopred/anthropometry/stature_model.hpp"
#include "mopred/evaluation/eval_query.hpp"
#include "mopred/evaluation/eval_set.hpp"
#include "mopred/predict/predictor.hpp"
#include "mopred/regression/descriptor_model.hpp"

namespace mopred {

/// Where a held-out subject's segment lengths come from.
enum class LengthSource {
  measured,  ///< the held-out trial's own (EvalQuery::link_lengths_m)
  stature,   ///< a stature model at the subject's stature (and sex when known)
};

/// "measured" / "stature"; parse throws ParameterError for anything else.
[[nodiscard]] const char* length_source_name(LengthSource s) noexcept;
[[nodiscard]] LengthSource parse_length_source(const std::string& text);

/// The settings of knn / warp / regression (warp ignores k and average; regression reads only
/// m, lengths and its own three).
struct MethodParams {
  int k = 5;                                  ///< neighbours, >= 1
  Average average = Average::WeightedMedian;  ///< how knn combines its neighbours
  SimilarityScheme scheme;                    ///< neighbour ranking (neighbours.hpp)
  int m = 8;                                  ///< B-spline coefficients per descriptor curve, >= 4
  LengthSource lengths = LengthSource::measured;
  /// regression: the formula (docs/regression.md), its fit and one model per target region
  /// (regression_method.hpp); "" for the other methods.
  std::string formula;
  regression::FitMethod fit = regression::FitMethod::LeastSquares;
  bool by_region = false;
  /// Descriptor coding (radial and normals; parse_coding / coding_name: "polar+world", the
  /// paper's and the default, ... "vector+transport").
  DescriptorOptions coding;
  /// Candidates: false, every training motion (ranked by the similarity); true, only the training
  /// motions of the query's task key (EvalQuery::task), as `mopred predict --task` does.
  bool same_task = false;
  bool operator==(const MethodParams& o) const {
    return k == o.k && average == o.average && scheme.name() == o.scheme.name() && m == o.m && lengths == o.lengths &&
           formula == o.formula && fit == o.fit && by_region == o.by_region &&
           coding_name(coding) == coding_name(o.coding) && same_task == o.same_task;
  }
};

/// "median" / "mean"; parse throws ParameterError for anything else.
[[nodiscard]] const char* average_name(Average a) noexcept;
[[nodiscard]] Average parse_average(const std::string& text);

/// The descriptor (with m coefficients) of every trial of an EvalSet, and a Predictor over them
/// whose exemplars carry trial id, subject, stature, sex, task key, start and target. A trial
/// that cannot be encoded (fewer than m frames, coincident markers) is no exemplar: it is listed
/// in unencoded() and can never be a neighbour (it can still be predicted).
class EvalDescriptors {
 public:
  /// @throws ParameterError for m < 4 or an unknown coding. `set` must outlive this object.
  EvalDescriptors(const EvalSet& set, int m, const DescriptorOptions& coding = {});

  [[nodiscard]] const EvalSet& set() const noexcept { return *set_; }
  [[nodiscard]] int m() const noexcept { return m_; }
  /// coding_name() of the descriptors' coding.
  [[nodiscard]] const std::string& coding() const noexcept { return coding_; }
  [[nodiscard]] const Predictor& predictor() const noexcept { return predictor_; }
  /// Exemplar index of EvalSet trial i, or -1 when it could not be encoded.
  [[nodiscard]] int exemplar_of(int i) const { return exemplar_of_.at(static_cast<std::size_t>(i)); }
  /// EvalSet index of exemplar e.
  [[nodiscard]] int trial_of(int e) const { return trial_of_.at(static_cast<std::size_t>(e)); }
  /// Trials that could not be encoded: (trial id, reason).
  [[nodiscard]] const std::vector<std::pair<std::int64_t, std::string>>& unencoded() const noexcept {
    return unencoded_;
  }

 private:
  const EvalSet* set_;
  int m_;
  std::string coding_;
  std::vector<int> exemplar_of_, trial_of_;
  std::vector<std::pair<std::int64_t, std::string>> unencoded_;
  Predictor predictor_;
};

/// The subject a held-out trial is decoded for: lengths per `source` (measured, or `model`'s
/// prediction at the query's stature and sex), stature and sex, and the query's first-frame
/// position of every Displacement input path (EvalQuery::anchors). @throws ParameterError
/// (lengths from stature without a model or a stature, anchors that do not match the linkage).
[[nodiscard]] SubjectSpec held_out_subject(const Linkage& linkage, const EvalQuery& query, LengthSource source,
                                           const StatureModel* model);

/// Per-thread scratch of predict_held_out.
struct HeldOutWorkspace {
  explicit HeldOutWorkspace(const EvalDescriptors& d);
  std::vector<std::uint8_t> allowed;  ///< exemplar mask, all 0 between calls
  DescriptorWorkspace decode;
};

/// The prediction of held-out trial `query` by `method` from the trials `training` (EvalSet
/// indices) only. Lengths per params.lengths: measured, or `model`'s prediction at the query's
/// stature (and sex). Displacement anchors: the query's (EvalQuery::anchors).
/// @throws ParameterError (no training exemplar, lengths from stature without a model or a
///   stature, a bad k or scheme), LengthError, UnreachableError (start or target out of reach
///   for the lengths): every one a mopred::Error, so the runner counts the query as failed.
[[nodiscard]] Prediction predict_held_out(const EvalDescriptors& d, const EvalQuery& query,
                                          std::span<const int> training, Method method, const MethodParams& params,
                                          const StatureModel* model, HeldOutWorkspace& ws);

/// For lengths from stature: a model of the set's linkage and a stature for every trial.
/// @throws ParameterError naming the first trial without a stature, or for no model.
void check_length_source(const EvalSet& set, LengthSource source, const StatureModel* model);

/// predict_held_out as a Predict (its motion). `d` and `model` must outlive it.
/// @throws ParameterError at once when params.lengths is stature and there is no model or a
///   trial of the set has no stature (naming it), for k < 1, or a bad scheme.
[[nodiscard]] Predict make_predictor_method(const EvalDescriptors& d, Method method, const MethodParams& params,
                                            const StatureModel* model = nullptr);

}  // namespace mopred
