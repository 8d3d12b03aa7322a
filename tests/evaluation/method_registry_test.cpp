// Tests of include/mopred/evaluation/method_registry.hpp.
#include "mopred/evaluation/method_registry.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "hand_set.hpp"
#include "reach_set.hpp"
#include "mopred/evaluation/baselines.hpp"

namespace mopred {
namespace {

TEST(MethodRegistry, ListsTheBaselinesByName) {
  std::vector<std::string> names;
  for (const auto& m : prediction_methods()) {
    names.push_back(m.name);
    EXPECT_FALSE(m.description.empty());
  }
  EXPECT_EQ(names, (std::vector<std::string>{"mean", "mean-shifted", "nearest", "knn", "warp", "regression"}));
  EXPECT_FALSE(find_method("mean").uses_params);
  EXPECT_TRUE(find_method("knn").uses_params && find_method("knn").uses_k);
  EXPECT_TRUE(find_method("warp").uses_params && !find_method("warp").uses_k);
  EXPECT_TRUE(find_method("regression").uses_params && find_method("regression").uses_regression &&
              !find_method("regression").uses_k);
  EXPECT_FALSE(find_method("knn").uses_regression);
}

TEST(MethodRegistry, FactoriesBuildTheBaselines) {
  const EvalSet set = evaltest::hand_set();
  MethodContext context(set);
  const std::vector<int> training = {1, 2, 3, 4, 5, 6};
  EXPECT_EQ(find_method("mean").make(context, {})(set.query(0), training).data(),
            make_mean_baseline(set)(set.query(0), training).data());
  EXPECT_EQ(find_method("mean-shifted").make(context, {})(set.query(0), training).data(),
            make_mean_shifted_baseline(set)(set.query(0), training).data());
  EXPECT_EQ(find_method("nearest").make(context, {})(set.query(0), training).data(),
            make_nearest_baseline(set)(set.query(0), training).data());
}

TEST(MethodRegistry, KnnAndWarpAreThePredictorsOnTheContextsDescriptors) {
  const EvalSet set = evaltest::reach_set();
  MethodContext context(set);
  MethodParams p;
  p.k = 4;
  p.average = Average::WeightedMean;
  p.m = 6;
  std::vector<int> training;
  for (int i = 9; i < set.size(); ++i) training.push_back(i);
  const EvalDescriptors& d = context.descriptors(6);
  EXPECT_EQ(&context.descriptors(6), &d);  // encoded once per m
  EXPECT_EQ(d.m(), 6);
  for (const auto& [name, method] : {std::pair{"knn", Method::Knn}, std::pair{"warp", Method::Warp}})
    EXPECT_EQ(find_method(name).make(context, p)(set.query(0), training).data(),
              make_predictor_method(d, method, p)(set.query(0), training).data())
        << name;
  EXPECT_THROW((void)context.descriptors(2), ParameterError);
}

TEST(MethodRegistry, UnknownNameListsTheKnownOnes) {
  EXPECT_THAT([] { (void)find_method("lasso"); },
              ::testing::ThrowsMessage<ParameterError>(::testing::HasSubstr(
                  "unknown prediction method 'lasso' (known: mean, mean-shifted, nearest, knn, warp, regression)")));
}

}  // namespace
}  // namespace mopred
