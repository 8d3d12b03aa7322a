// The table of prediction methods. See include/mopred/evaluation/method_registry.hpp.
#include "mopred/evaluation/method_registry.hpp"

#include "mopred/evaluation/baselines.hpp"
#include "mopred/evaluation/regression_method.hpp"

namespace mopred {

const EvalDescriptors& MethodContext::descriptors(int m, const DescriptorOptions& coding) {
  const std::pair<int, std::string> key{m, coding_name(coding)};
  auto& slot = descriptors_[key];
  if (!slot) {
    try {
      slot = std::make_unique<EvalDescriptors>(set_, m, coding);
    } catch (...) {
      descriptors_.erase(key);
      throw;
    }
  }
  return *slot;
}

namespace {

MethodFactory baseline(Predict (*make)(const EvalSet&)) {
  return [make](MethodContext& c, const MethodParams&) { return make(c.set()); };
}

MethodFactory predictor_method(Method method) {
  return [method](MethodContext& c, const MethodParams& p) {
    return make_predictor_method(c.descriptors(p.m, p.coding), method, p, c.stature_model());
  };
}

}  // namespace

const std::vector<MethodInfo>& prediction_methods() {
  static const std::vector<MethodInfo> methods = {
      {"mean", "baseline: Cartesian mean of the training motions of the query's task", baseline(make_mean_baseline)},
      {"mean-shifted", "baseline: that mean with the end marker's path shifted onto the query's start and target",
       baseline(make_mean_shifted_baseline)},
      {"nearest", "baseline: the training motion of the query's task nearest in start and target",
       baseline(make_nearest_baseline)},
      {"knn",
       "k nearest neighbours (Faraway 2003): the weighted median (or mean) of the descriptors of the k most similar "
       "training motions, decoded for the held-out subject's lengths, start and target",
       predictor_method(Method::Knn), true, true},
      {"warp", "the descriptor of the most similar training motion decoded for the held-out subject's lengths, start "
               "and target",
       predictor_method(Method::Warp), true, false},
      {"regression",
       "functional regression (Faraway 2003): the descriptor model of the formula refitted on each fold's training "
       "motions, predicted from the held-out trial's covariates and decoded for its lengths, start and target",
       [](MethodContext& c, const MethodParams& p) {
         return make_regression_method(c.descriptors(p.m), p, c.stature_model());
       },
       true, false, true},
  };
  return methods;
}

const MethodInfo& find_method(std::string_view name) {
  std::string known;
  for (const MethodInfo& m : prediction_methods()) {
    if (m.name == name) return m;
    known += (known.empty() ? "" : ", ") + m.name;
  }
  throw ParameterError("unknown prediction method '" + std::string(name) + "' (known: " + known + ")");
}

}  // namespace mopred
