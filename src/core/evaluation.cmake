# Evaluation of mopred::core (issue 7): time normalisation, error metric, cross-validation,
# natural variation, baselines, the runner and the method table. Explicit source list.
target_sources(mopred_core PRIVATE
  src/core/evaluation/time_normalize.cpp
  src/core/evaluation/motion_error.cpp
  src/core/evaluation/summary.cpp
  src/core/evaluation/eval_set.cpp
  src/core/evaluation/cross_validation.cpp
  src/core/evaluation/natural_variation.cpp
  src/core/evaluation/baselines.cpp
  src/core/evaluation/evaluate.cpp
  src/core/evaluation/duplicates.cpp
  src/core/evaluation/method_registry.cpp
  src/core/evaluation/predictor_methods.cpp
  src/core/evaluation/regression_method.cpp
)
