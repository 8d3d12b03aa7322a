#pragma once
/// @file method_registry.hpp
/// The one table of prediction methods that `mopred evaluate --method` (and its sweeps) know by
/// name: name -> factory of a Predict function over an EvalSet. The baselines (baselines.hpp) and
/// the core Predictor's knn and warp (predictor_methods.hpp) and the functional regression
/// refitted per fold (regression_method.hpp) are registered here; a new method is
/// one more entry in src/core/evaluation/method_registry.cpp.
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "mopred/evaluation/eval_query.hpp"
#include "mopred/evaluation/eval_set.hpp"
#include "mopred/evaluation/predictor_methods.hpp"

namespace mopred {

/// What the factories of one evaluation share: the set, an optional stature model (lengths from
/// stature) and the descriptors of the set's trials, encoded once per m on first use (a sweep
/// over k reuses them). Not thread safe; must outlive the Predict functions made from it.
class MethodContext {
 public:
  /// `set` and `model` (may be null) must outlive the context.
  explicit MethodContext(const EvalSet& set, const StatureModel* model = nullptr) : set_(set), model_(model) {}
  [[nodiscard]] const EvalSet& set() const noexcept { return set_; }
  [[nodiscard]] const StatureModel* stature_model() const noexcept { return model_; }
  /// The set's descriptors with m coefficients in a coding (encoded on first call).
  /// @throws ParameterError for m < 4 or an unknown coding.
  [[nodiscard]] const EvalDescriptors& descriptors(int m, const DescriptorOptions& coding = {});

 private:
  const EvalSet& set_;
  const StatureModel* model_;
  std::map<std::pair<int, std::string>, std::unique_ptr<EvalDescriptors>> descriptors_;
};

/// Builds a method's Predict (which needs `context` to outlive it). Methods that take no
/// settings (the baselines) ignore `params`.
using MethodFactory = std::function<Predict(MethodContext& context, const MethodParams& params)>;

struct MethodInfo {
  std::string name;         ///< e.g. "mean-shifted"
  std::string description;  ///< one line, for --help and reports
  MethodFactory make;
  bool uses_params = false;  ///< reads MethodParams (k, average, scheme, m, lengths): sweeps vary it
  bool uses_k = false;       ///< reads k and average (knn; warp uses one motion)
  /// Reads formula, fit and by_region and neither k, average nor the similarity (regression).
  bool uses_regression = false;
};

/// Every registered method, in registration order (the baselines first).
[[nodiscard]] const std::vector<MethodInfo>& prediction_methods();

/// The method called `name`. @throws ParameterError naming it and listing the known names.
[[nodiscard]] const MethodInfo& find_method(std::string_view name);

}  // namespace mopred
