// Tests of include/mopred/io/evaluation_report.hpp on the hand-made set (hand_set.hpp).
#include "mopred/io/evaluation_report.hpp"

#include <algorithm>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "hand_set.hpp"
#include "mopred/evaluation/baselines.hpp"

namespace mopred {
namespace {

using ::testing::HasSubstr;
using nlohmann::json;

struct HandRun {
  EvalSet set = evaltest::hand_set();
  CrossValidation cv = CrossValidation::leave_one_motion_out(7);
  NaturalVariation nv = natural_variation(set);
  std::vector<io::MethodEvaluation> methods;
  io::EvaluationContext context{"mopred evaluate --db hand.db --cv motion", "hand.db", "from->to", "measured"};
  HandRun() {
    methods.push_back({"mean", "the mean", evaluate(set, cv, make_mean_baseline(set), nv)});
    methods.push_back({"nearest", "the nearest", evaluate(set, cv, make_nearest_baseline(set), nv)});
  }
};

TEST(EvaluationReport, JsonListsEveryPredictionAndPair) {
  const HandRun run;
  const json doc = json::parse(io::evaluation_report_json(run.context, run.set, run.cv, run.nv, run.methods));
  EXPECT_EQ(doc["format"], "mopred-evaluation");
  EXPECT_EQ(doc["format_version"], 1);
  EXPECT_EQ(doc["command"], run.context.command);
  EXPECT_EQ(doc["linkage"]["id"], "arm3");
  EXPECT_EQ(doc["metric"]["markers"], (std::vector<std::string>{"RSHOULDER", "RELBOW", "RWRIST"}));
  EXPECT_EQ(doc["metric"]["grid_samples"], 101);
  EXPECT_EQ(doc["cv"]["scheme"], "leave-one-motion-out");
  EXPECT_TRUE(doc["cv"]["seed"].is_null());
  EXPECT_EQ(doc["data"]["subjects"], (std::vector<std::string>{"A", "B"}));
  ASSERT_EQ(doc["natural_variation"]["pairs"].size(), 4U);
  EXPECT_EQ(doc["natural_variation"]["pairs"][3]["trial_a"], 14);
  EXPECT_EQ(doc["natural_variation"]["pairs"][3]["trial_b"], 15);
  EXPECT_NEAR(doc["natural_variation"]["summary"]["median_m"].get<double>(), 0.25, 1e-12);
  ASSERT_EQ(doc["methods"].size(), 2U);
  const json& mean = doc["methods"][0];
  EXPECT_EQ(mean["name"], "mean");
  ASSERT_EQ(mean["predictions"].size(), 7U);
  const auto& r = run.methods[0].result;
  std::vector<double> errors;
  for (std::size_t i = 0; i < 7; ++i) {
    const json& p = mean["predictions"][i];
    EXPECT_EQ(p["trial"], r.errors[i].trial_id);
    EXPECT_EQ(p["subject"], r.errors[i].subject);
    EXPECT_EQ(p["task"], r.errors[i].task);
    EXPECT_EQ(p["error_m"].get<double>(), r.errors[i].error_m);  // full precision
    errors.push_back(p["error_m"].get<double>());
  }
  // Anyone can recompute the summary from the list: median of 7 is the 4th smallest.
  std::nth_element(errors.begin(), errors.begin() + 3, errors.end());
  EXPECT_EQ(errors[3], mean["summary"]["median_m"].get<double>());
  EXPECT_NEAR(mean["ratio_to_natural_variation"].get<double>(), 0.9, 1e-12);
  EXPECT_TRUE(mean["failures"].empty());
}

TEST(EvaluationReport, MarkdownNamesDataMarkersCommandAndRatios) {
  const HandRun run;
  const std::string md = io::evaluation_report_markdown(run.context, run.set, run.cv, run.nv, run.methods);
  EXPECT_THAT(md, HasSubstr("`mopred evaluate --db hand.db --cv motion`"));
  EXPECT_THAT(md, HasSubstr("`hand.db`: 7 trials, 2 subjects (A, B), 2 task keys (from->to), linkage arm3 v1"));
  EXPECT_THAT(md, HasSubstr("leave-one-motion-out, 7 folds"));
  EXPECT_THAT(md, HasSubstr("markers RSHOULDER, RELBOW, RWRIST and 101 samples"));
  EXPECT_THAT(md, HasSubstr("4 replicate pairs (same subject, same task key): median **25.00 cm**"));
  // Medians and ratios of evaluate_test: mean 0.225 m (0.9), nearest 0.15 m (0.6).
  EXPECT_THAT(md, ::testing::ContainsRegex("\\| mean \\| 7 \\| 0 \\| 22\\.50 \\|[^\n]*\\| 0\\.90 \\|\n"));
  EXPECT_THAT(md, ::testing::ContainsRegex("\\| nearest \\| 7 \\| 0 \\| 15\\.00 \\|[^\n]*\\| 0\\.60 \\|\n"));
}

TEST(EvaluationReport, NoPairsAndFailuresAreSaidNotHidden) {
  std::vector<EvalTrial> t = evaltest::hand_eval_trials();
  std::vector<EvalTrial> singles;
  singles.push_back(std::move(t[0]));
  singles.push_back(std::move(t[3]));
  const EvalSet set(evaltest::arm3(), std::move(singles));
  const auto cv = CrossValidation::leave_one_motion_out(2);
  const NaturalVariation nv = natural_variation(set);
  std::vector<io::MethodEvaluation> methods;
  methods.push_back({"mean", "the mean", evaluate(set, cv, make_mean_baseline(set), nv)});
  const io::EvaluationContext context{"cmd", "db", "task", "measured"};
  const json doc = json::parse(io::evaluation_report_json(context, set, cv, nv, methods));
  EXPECT_TRUE(doc["natural_variation"]["summary"].is_null());
  EXPECT_TRUE(doc["methods"][0]["summary"].is_null());
  EXPECT_TRUE(doc["methods"][0]["ratio_to_natural_variation"].is_null());
  ASSERT_EQ(doc["methods"][0]["failures"].size(), 2U);
  EXPECT_THAT(doc["methods"][0]["failures"][0]["message"].get<std::string>(), HasSubstr("no training motion of task 'x'"));
  const std::string md = io::evaluation_report_markdown(context, set, cv, nv, methods);
  EXPECT_THAT(md, HasSubstr("No replicate pairs"));
  EXPECT_THAT(md, HasSubstr("| mean | 0 | 2 | - | - | - | - | - |"));
  EXPECT_THAT(md, HasSubstr("mean failed on 2 trials (counted, left out of its summary; all in the JSON report):\n\n"
                            "- trial 10 (A, x): mean: no training motion of task 'x' for trial 10\n"
                            "- trial 13 (A, y): mean: no training motion of task 'y' for trial 13\n"));
  EXPECT_TRUE(doc["best"].is_null());
}

TEST(EvaluationReport, SettingsOfEachConfigurationAndTheBest) {
  HandRun run;
  auto with = [&](const std::string& name, std::vector<double> errors, int k) {
    io::MethodEvaluation m{name, "knn", {}, "knn", MethodParams{}};
    m.params->k = k;
    for (std::size_t i = 0; i < errors.size(); ++i)
      m.result.errors.push_back({static_cast<int>(i), 10 + static_cast<std::int64_t>(i), "A", "x", 0, errors[i]});
    m.result.summary = summarize(errors);
    return m;
  };
  run.methods.push_back(with("knn k=1", {0.3, 0.1, 0.2}, 1));   // median 0.2, mean 0.2
  run.methods.push_back(with("knn k=2", {0.2, 0.2, 0.05}, 2));  // median 0.2, mean 0.15: best (tie on median)
  run.methods.push_back(with("knn k=3", {0.3, 0.25, 0.4}, 3));
  // The baselines (no settings) are never the best, though the nearest's median (0.15) is lower.
  EXPECT_EQ(io::best_configuration(run.methods), std::optional<std::size_t>(3));
  run.context.not_encoded = {{12, "too few frames"}};
  const json doc = json::parse(io::evaluation_report_json(run.context, run.set, run.cv, run.nv, run.methods));
  EXPECT_TRUE(doc["methods"][0]["params"].is_null());
  EXPECT_EQ(doc["methods"][3]["method"], "knn");
  EXPECT_EQ(doc["methods"][3]["params"]["k"], 2);
  EXPECT_EQ(doc["methods"][3]["params"]["average"], "median");
  EXPECT_EQ(doc["methods"][3]["params"]["similarity"], SimilarityScheme{}.name());
  EXPECT_EQ(doc["methods"][3]["params"]["m"], 8);
  EXPECT_EQ(doc["methods"][3]["params"]["segment_lengths"], "measured");
  EXPECT_EQ(doc["best"]["name"], "knn k=2");
  EXPECT_EQ(doc["best"]["params"]["k"], 2);
  EXPECT_EQ(doc["best"]["median_m"].get<double>(), 0.2);
  EXPECT_EQ(doc["data"]["not_encoded"][0]["trial"], 12);
  const std::string md = io::evaluation_report_markdown(run.context, run.set, run.cv, run.nv, run.methods);
  EXPECT_THAT(md, HasSubstr("**Best by cross-validated median error** (knn / warp): **knn k=2**, 20.00 cm"));
  EXPECT_THAT(md, HasSubstr("- knn k=3 settings: k 3, average median, similarity " + SimilarityScheme{}.name() +
                            ", m 8, segment lengths measured, coding polar+world, candidates all\n"));
  EXPECT_THAT(md, HasSubstr("- not encoded (never a neighbour of knn / warp): 1 trials, e.g. trial 12: too few frames"));
}

}  // namespace
}  // namespace mopred
