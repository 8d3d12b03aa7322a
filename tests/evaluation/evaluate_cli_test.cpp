// `mopred evaluate` end to end on a tiny database holding the hand-made set (hand_set.hpp): the
// reported errors are the hand-computed ones of evaluate_test.cpp, and bad input gives exit 1
// with a message naming the problem.
#include <sys/wait.h>

#include <cstdlib>
#include <map>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "../db/db_test_util.hpp"
#include "hand_set.hpp"
#include "reach_set.hpp"
#include "mopred/db/database.hpp"
#include "mopred/evaluation/evaluate.hpp"
#include "mopred/evaluation/method_registry.hpp"
#include "mopred/io/json_util.hpp"
#include "mopred/predict/neighbours.hpp"

namespace mopred {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;
using nlohmann::json;

struct Output {
  int rc = -1;
  std::string out, err;
};

class EvaluateCli : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new dbtest::ScratchDir("evaluate_cli");
    auto d = db::Database::open(dir_->file("hand.db"));
    std::vector<db::TrialRecord> trials;
    int index = 0;
    for (const auto& h : evaltest::hand_trials()) {
      db::TrialRecord t = db::make_trial(evaltest::translated_motion(h.c, evaltest::task_velocity(h.task), h.frames),
                                         CleanReport{}, evaltest::arm3(), "hand.trc", "sha-hand");
      t.index_in_file = index++;
      t.subject_id = h.subject;
      t.task = h.task;
      t.from = "R";
      t.to = h.task == "x" ? "1" : "2";
      trials.push_back(std::move(t));
    }
    std::vector<db::Subject> subjects(2);
    subjects[0].id = "A";
    subjects[1].id = "B";
    subjects[0].stature_m = subjects[1].stature_m = 1.7;
    ids_ = d.store_file({"hand.trc", "sha-hand", "identity", "m", "arm3", 1, "{}"}, subjects, trials, {}).trial_ids;
    // dup.db: the same trials and an exact copy of the second one (another file, repetition).
    auto dup = db::Database::open(dir_->file("dup.db"));
    trials.push_back(trials[1]);
    trials.back().index_in_file = index;
    trials.back().repetition = 11;
    dup_ids_ = dup.store_file({"hand.trc", "sha-hand", "identity", "m", "arm3", 1, "{}"}, subjects, trials, {}).trial_ids;
    (void)db::Database::open(dir_->file("empty.db"));
    // reach.db: the reach set of reach_set.hpp (3 subjects with statures, 3 tasks, 3 replicates).
    auto reach = db::Database::open(dir_->file("reach.db"));
    std::vector<db::TrialRecord> reach_trials;
    index = 0;
    for (const EvalTrial& e : evaltest::reach_trials()) {
      db::TrialRecord t = db::make_trial(e.motion, CleanReport{}, evaltest::arm3(), "reach.trc", "sha-reach");
      t.index_in_file = index++;
      t.subject_id = e.subject;
      t.task = e.task;
      t.from = "R";
      t.to = e.task;
      reach_trials.push_back(std::move(t));
    }
    std::vector<db::Subject> reach_subjects(3);
    for (int s = 0; s < 3; ++s) {
      reach_subjects[static_cast<std::size_t>(s)].id = "S" + std::to_string(s);
      reach_subjects[static_cast<std::size_t>(s)].stature_m = evaltest::reach_stature(s);
    }
    (void)reach.store_file({"reach.trc", "sha-reach", "identity", "m", "arm3", 1, "{}"}, reach_subjects, reach_trials, {});
    // reach-s01.db (subjects S0, S1) and reach-s2.db (S2): the same trials in two databases.
    std::vector<db::TrialRecord> first, second;
    for (auto& t : reach_trials) (*t.subject_id == "S2" ? second : first).push_back(std::move(t));
    (void)db::Database::open(dir_->file("reach-s01.db"))
        .store_file({"reach.trc", "sha-reach", "identity", "m", "arm3", 1, "{}"}, {reach_subjects[0], reach_subjects[1]},
                    first, {});
    (void)db::Database::open(dir_->file("reach-s2.db"))
        .store_file({"reach.trc", "sha-reach", "identity", "m", "arm3", 1, "{}"}, {reach_subjects[2]}, second, {});
  }
  static void TearDownTestSuite() {
    delete dir_;
    dir_ = nullptr;
  }

  static Output run(const std::string& args) {
    const std::string out = dir_->file("stdout.txt"), err = dir_->file("stderr.txt");
    const std::string cmd = std::string("cd '") + dir_->path().string() + "' && '" + MOPRED_BINARY + "' " + args +
                            " >'" + out + "' 2>'" + err + "'";
    const int status = std::system(cmd.c_str());
    Output o;
    o.rc = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    o.out = io::read_text_file(out);
    o.err = io::read_text_file(err);
    return o;
  }
  static json report(const std::string& name) { return json::parse(io::read_text_file(dir_->file(name))); }

  // error_m of each stored trial (hand order) in a method's predictions.
  static std::vector<double> errors_by_hand_order(const json& method) {
    std::vector<double> e(ids_.size(), -1.0);
    for (const auto& p : method["predictions"])
      for (std::size_t i = 0; i < ids_.size(); ++i)
        if (p["trial"].get<std::int64_t>() == ids_[i]) e[i] = p["error_m"].get<double>();
    return e;
  }

  static inline dbtest::ScratchDir* dir_ = nullptr;
  static inline std::vector<std::int64_t> ids_, dup_ids_;
};

void expect_near_all(const std::vector<double>& got, const std::vector<double>& expected) {
  ASSERT_EQ(got.size(), expected.size());
  for (std::size_t i = 0; i < got.size(); ++i) EXPECT_NEAR(got[i], expected[i], 1e-12) << "hand trial " << i;
}

TEST_F(EvaluateCli, LeaveOneSubjectOutMeanByHand) {
  const Output o = run("evaluate --db hand.db --cv subject --method mean --out-json loso.json --out-md loso.md");
  ASSERT_EQ(o.rc, 0) << o.err;
  EXPECT_EQ(o.err, "");
  EXPECT_THAT(o.out, HasSubstr("data: hand.db, 7 trials, 2 subjects, 2 task keys (from->to), linkage arm3 v1\n"));
  EXPECT_THAT(o.out, HasSubstr("cross-validation: leave-one-subject-out, 2 folds\n"));
  EXPECT_THAT(o.out, HasSubstr("error: mean distance over RSHOULDER, RELBOW, RWRIST and 101 samples\n"));
  EXPECT_THAT(o.out, HasSubstr("natural variation: 4 replicate pairs, median 25.00 cm\n"));
  EXPECT_THAT(o.out, HasSubstr("mean: 7 predicted, 0 failed, median 25.00 cm"));
  EXPECT_THAT(o.out, HasSubstr("median / natural variation 1.00\n"));
  EXPECT_THAT(o.out, HasSubstr("report written to loso.json\n"));
  const json r = report("loso.json");
  EXPECT_EQ(r["command"], "mopred evaluate --db hand.db --cv subject --method mean --task-key from-to --out-json "
                          "loso.json --out-md loso.md");
  EXPECT_EQ(r["cv"]["scheme"], "leave-one-subject-out");
  EXPECT_EQ(r["task_key"], "from->to");
  ASSERT_EQ(r["methods"].size(), 1U);
  expect_near_all(errors_by_hand_order(r["methods"][0]),
                  {0.25, 0.15, 0.05, 0.4, 0.4 / 3 - 0.05, 0.45 - 0.4 / 3, 0.4});
  EXPECT_EQ(r["methods"][0]["predictions"][0]["subject"], "A");
  EXPECT_EQ(r["methods"][0]["predictions"][0]["task"], "R->1");
  const std::string md = io::read_text_file(dir_->file("loso.md"));
  EXPECT_THAT(md, HasSubstr("median **25.00 cm**"));
  EXPECT_THAT(md, HasSubstr("| mean | 7 | 0 | 25.00 |"));
  EXPECT_THAT(md, HasSubstr("RSHOULDER, RELBOW, RWRIST"));
}

TEST_F(EvaluateCli, LeaveOneMotionOutRunsEveryMethodByDefault) {
  const Output o = run("evaluate --db hand.db --cv motion --out-json loo.json --out-md loo.md");
  ASSERT_EQ(o.rc, 0) << o.err;
  const json r = report("loo.json");
  ASSERT_EQ(r["methods"].size(), 5U);
  EXPECT_EQ(r["methods"][0]["name"], "mean");
  EXPECT_EQ(r["methods"][1]["name"], "mean-shifted");
  EXPECT_EQ(r["methods"][2]["name"], "nearest");
  EXPECT_EQ(r["methods"][3]["name"], "knn");
  EXPECT_EQ(r["methods"][4]["name"], "warp");
  // The hand trials have 2 to 6 frames, too few for m = 8: no descriptors, so knn and warp fail on
  // every trial, and say so (stdout, stderr, both reports), never a silent drop.
  EXPECT_THAT(o.out, HasSubstr("not encoded with m = 8: 7 trials (never a neighbour)"));
  EXPECT_THAT(o.out, HasSubstr("knn: 0 predicted, 7 failed\n"));
  EXPECT_THAT(o.err, HasSubstr("mopred evaluate: warning: knn failed on 7 trials"));
  EXPECT_EQ(r["methods"][3]["failures"].size(), 7U);
  EXPECT_EQ(r["data"]["not_encoded"].size(), 7U);
  EXPECT_THAT(io::read_text_file(dir_->file("loo.md")), HasSubstr("warp failed on 7 trials"));
  const std::vector<double> mean = {0.225, 0.1, 0.15, 0.4, 0.1625, 0.3375, 0.4};
  expect_near_all(errors_by_hand_order(r["methods"][0]), mean);
  std::vector<double> shifted;
  for (const double e : mean) shifted.push_back(2 * e / 3);
  expect_near_all(errors_by_hand_order(r["methods"][1]), shifted);
  expect_near_all(errors_by_hand_order(r["methods"][2]), {0.05, 0.05, 0.15, 0.4, 0.05, 0.15, 0.4});
  EXPECT_THAT(o.out, HasSubstr("mean: 7 predicted, 0 failed, median 22.50 cm"));
  EXPECT_THAT(o.out, HasSubstr("nearest: 7 predicted, 0 failed, median 15.00 cm"));
}

TEST_F(EvaluateCli, KFoldMarkersTaskKeyAndSamples) {
  Output o = run("evaluate --db hand.db --cv kfold --folds 2 --seed 0 --method mean --task-key task --out-json k.json");
  ASSERT_EQ(o.rc, 0) << o.err;
  json r = report("k.json");
  EXPECT_EQ(r["cv"]["seed"], 0);
  EXPECT_EQ(r["cv"]["folds"], 2);
  EXPECT_EQ(r["task_key"], "task");
  expect_near_all(errors_by_hand_order(r["methods"][0]), {0.15, 0.125, 0.075, 0.4, 0.175, 0.3, 0.4});
  o = run("evaluate --db hand.db --cv motion --method mean-shifted --markers RWRIST --samples 11 --out-json w.json");
  ASSERT_EQ(o.rc, 0) << o.err;
  r = report("w.json");
  EXPECT_EQ(r["metric"]["markers"], std::vector<std::string>{"RWRIST"});
  EXPECT_EQ(r["metric"]["grid_samples"], 11);
  expect_near_all(errors_by_hand_order(r["methods"][0]), std::vector<double>(7, 0.0));
  EXPECT_THAT(r["command"].get<std::string>(), HasSubstr("--markers RWRIST --samples 11"));
}

TEST_F(EvaluateCli, ExactCopiesAreLeftOutAndReported) {
  const Output o = run("evaluate --db dup.db --cv subject --method mean --out-json dup.json --out-md dup.md");
  ASSERT_EQ(o.rc, 0) << o.err;
  EXPECT_THAT(o.out, HasSubstr("data: dup.db, 7 trials, 2 subjects"));
  EXPECT_THAT(o.out, HasSubstr("left out: 1 trials whose marker data are an exact copy of another trial's (e.g. trial " +
                               std::to_string(dup_ids_[7]) + " = trial " + std::to_string(dup_ids_[1]) + ")\n"));
  EXPECT_THAT(o.out, HasSubstr("natural variation: 4 replicate pairs, median 25.00 cm\n"));  // as without the copy
  const json r = report("dup.json");
  ASSERT_EQ(r["data"]["left_out_duplicates"].size(), 1U);
  EXPECT_EQ(r["data"]["left_out_duplicates"][0]["trial"], dup_ids_[7]);
  EXPECT_EQ(r["data"]["left_out_duplicates"][0]["duplicate_of"], dup_ids_[1]);
  EXPECT_EQ(r["methods"][0]["predictions"].size(), 7U);
  EXPECT_THAT(io::read_text_file(dir_->file("dup.md")), HasSubstr("- left out: 1 trials whose marker data are an exact copy"));
}

TEST_F(EvaluateCli, BadInputIsOneLineNamingIt) {
  const std::pair<const char*, const char*> cases[] = {
      {"--db hand.db --cv bogus", "error: --cv: expected motion, subject or kfold, got 'bogus'"},
      {"--db hand.db --cv motion --method mean,bogus",
       "unknown prediction method 'bogus' (known: mean, mean-shifted, nearest, knn, warp, regression)"},
      {"--db reach.db", "--cv (motion, subject or kfold) or --test DB2 is required"},
      {"--db reach-s01.db --test reach-s2.db --cv subject", "--test and --cv: an external test predicts the test database"},
      {"--db reach-s01.db --test nosuch-test.db", "nosuch-test.db"},
      {"--db reach.db --cv motion --sweep q=1,2", "--sweep: unknown axis 'q' (known: k, average, similarity, m, method, coding, candidates; for regression robust, by-region, formula)"},
      {"--db reach.db --cv motion --method knn --coding vector", "expected polar+world, vector+world, polar+transport or vector+transport, got 'vector'"},
      {"--db reach.db --cv motion --method knn --sweep coding=polar+world,cartesian+world", "got 'cartesian+world'"},
      {"--db reach.db --cv motion --method knn --candidates near", "--candidates: expected all or task, got 'near'"},
      {"--db reach.db --cv motion --method knn --sweep candidates=all,some", "--sweep candidates: expected all or task, got 'some'"},
      {"--db reach.db --cv subject --method knn --candidates task --save-choice c.json",
       "uses a descriptor coding or a task restriction that mopred predict --choice does not apply"},
      {"--db reach.db --cv motion --sweep k=a..3", "--sweep k: expected an integer, got 'a'"},
      {"--db reach.db --cv motion --sweep k=5..2", "--sweep k: empty range 5..2"},
      {"--db reach.db --cv motion --sweep average=1..2", "--sweep average: a range a..b is for k and m only"},
      {"--db reach.db --cv motion --sweep average=median,mode", "average: expected median or mean, got 'mode'"},
      {"--db reach.db --cv motion --sweep k=1 --sweep k=2", "--sweep k is given twice"},
      {"--db reach.db --cv motion --method knn --sweep method=warp", "give the methods once"},
      {"--db reach.db --cv motion --method mean --save-choice c.json", "--save-choice: no knn or warp configuration is evaluated"},
      {"--db reach.db --cv motion --method knn --k 0", "k must be >= 1, got 0"},
      {"--db reach.db --cv motion --method knn --lengths guessed", "expected measured or stature, got 'guessed'"},
      {"--db reach.db --cv motion --method knn --similarity target+height", "height"},
      {"--db hand.db --cv motion --method knn --lengths stature --stature-model nosuch.json", "nosuch.json"},
      {"--db hand.db --cv motion --markers RWRIST,HEAD", "linkage 'arm3' has no marker 'HEAD'"},
      {"--db hand.db --cv motion --task-key subject", "--task-key: expected from-to or task, got 'subject'"},
      {"--db hand.db --cv kfold --folds 9", "k-fold: 9 folds for 7 trials; expected 2 <= folds <= trials"},
      {"--db hand.db --cv motion --samples 1", "expected at least 2 grid samples, got 1"},
      {"--db empty.db --cv motion", "empty.db: the database has no trials"},
      {"--db nosuch.db --cv motion", "nosuch.db"},
      {"--db reach.db --cv motion --method regression", "regression: no formula; give one"},
      {"--db reach.db --cv motion --formula 'target_x + * sex'", "unexpected '*' at character 12"},
      {"--db reach.db --cv motion --formula tagret_x",
       "unknown covariate 'tagret_x'; the trials offer: stature, sex, subject, target_x"},
      {"--db reach.db --cv motion --formula 'target_x + age'", "unknown covariate 'age'"},
      {"--db reach.db --cv motion --method knn --formula target_x",
       "--formula, --robust and --by-region are for the regression method"},
      {"--db reach.db --cv motion --formula target_x --robust hubr", "robust: expected huber or bisquare"},
      {"--db reach.db --cv motion --formula target_x --sweep by-region=maybe",
       "--sweep by-region: expected no or yes, got 'maybe'"},
      {"--db reach.db --cv motion --method knn --sweep robust=huber", "--sweep robust is for the regression method"},
  };
  for (const auto& [args, message] : cases) {
    const Output o = run(std::string("evaluate ") + args);
    EXPECT_EQ(o.rc, 1) << args;
    EXPECT_EQ(o.out.find("nan"), std::string::npos) << args;
    EXPECT_THAT(o.err, HasSubstr("mopred evaluate: error: ")) << args;
    EXPECT_THAT(o.err, HasSubstr(message)) << args;
    EXPECT_THAT(o.err, Not(HasSubstr("terminate"))) << args;
  }
}

TEST_F(EvaluateCli, KnnAndWarpLeaveOneSubjectOut) {
  const Output o = run("evaluate --db reach.db --cv subject --method knn,warp --k 3 --average mean --out-json r.json");
  ASSERT_EQ(o.rc, 0) << o.err;
  EXPECT_EQ(o.err, "");
  EXPECT_THAT(o.out, HasSubstr("segment lengths given to knn / warp: measured (per trial, median over frames)\n"));
  EXPECT_THAT(o.out, HasSubstr("knn: 27 predicted, 0 failed, median "));
  EXPECT_THAT(o.out, HasSubstr("warp: 27 predicted, 0 failed, median "));
  const json r = report("r.json");
  EXPECT_EQ(r["command"], "mopred evaluate --db reach.db --cv subject --method knn,warp --k 3 --average mean "
                          "--similarity " + SimilarityScheme{}.name() + " --m 8 --lengths measured --task-key from-to "
                          "--out-json r.json");
  EXPECT_EQ(r["methods"][0]["params"]["k"], 3);
  EXPECT_EQ(r["methods"][0]["params"]["average"], "mean");
  EXPECT_EQ(r["methods"][1]["params"]["k"], 1);  // warp: one motion
  EXPECT_EQ(r["methods"][0]["predictions"].size(), 27U);
  EXPECT_EQ(r["best"]["method"].is_string(), true);
  for (const auto& m : r["methods"])
    for (const auto& p : m["predictions"]) {
      EXPECT_GT(p["error_m"].get<double>(), 0.0);
      EXPECT_LT(p["error_m"].get<double>(), 0.2);  // a reach predicted from other subjects' reaches
    }
}

TEST_F(EvaluateCli, RegressionIsRefittedPerFoldAsInTheCore) {
  // One coordinate: by region (one region per task) a fold's region holds two distinct targets.
  const std::string formula = "target_x";
  const Output o = run("evaluate --db reach.db --cv subject --method mean-shifted,regression --formula '" + formula +
                       "' --sweep robust=none,huber --sweep by-region=no,yes --out-json reg.json --out-md reg.md");
  ASSERT_EQ(o.rc, 0) << o.err;
  EXPECT_EQ(o.err, "");
  EXPECT_THAT(o.out, HasSubstr("segment lengths given to knn / warp / regression: measured"));
  EXPECT_THAT(o.out, HasSubstr("regression robust=huber by-region=yes: 27 predicted, 0 failed, median "));
  const json r = report("reg.json");
  EXPECT_EQ(r["command"], "mopred evaluate --db reach.db --cv subject --method mean-shifted,regression --k 5 --average "
                          "median --similarity " + SimilarityScheme{}.name() + " --m 8 --lengths measured --formula " +
                          formula + " --robust none --sweep robust=none,huber --sweep by-region=no,yes --task-key "
                          "from-to --out-json reg.json --out-md reg.md");
  ASSERT_EQ(r["methods"].size(), 5U);  // mean-shifted once, regression 2 x 2
  EXPECT_TRUE(r["best"].is_null());    // a regression configuration is never the choice
  EXPECT_THAT(io::read_text_file(dir_->file("reg.md")),
              HasSubstr("- regression robust=huber by-region=yes settings: formula '" + formula +
                        "', fit huber, by region, m 8, segment lengths measured"));
  // The same trials in the core, each configuration evaluated in process: the same errors.
  std::vector<EvalTrial> trials = evaltest::reach_trials();
  for (auto& t : trials) t.labels = {{"to", t.task}};
  const EvalSet set(evaltest::arm3(), std::move(trials));
  std::vector<std::string> subjects;
  for (int i = 0; i < set.size(); ++i) subjects.push_back(set.trial(i).subject);
  const auto cv = CrossValidation::leave_one_subject_out(subjects);
  const NaturalVariation nv = natural_variation(set);
  MethodContext context(set);
  for (std::size_t c = 1; c < 5; ++c) {
    const json& m = r["methods"][c];
    EXPECT_EQ(m["method"], "regression");
    EXPECT_EQ(m["params"]["formula"], formula);
    MethodParams p;
    p.formula = formula;
    p.fit = regression::parse_fit_method(m["params"]["fit"].get<std::string>());
    p.by_region = m["params"]["by_region"].get<bool>();
    EXPECT_EQ(m["name"], std::string("regression robust=") + (c <= 2 ? "none" : "huber") +
                             " by-region=" + (c % 2 == 1 ? "no" : "yes"));
    const EvalResult core = evaluate(set, cv, find_method("regression").make(context, p), nv);
    std::vector<std::pair<std::int64_t, double>> cli;
    for (const auto& e : m["predictions"]) cli.emplace_back(e["trial"].get<std::int64_t>(), e["error_m"].get<double>());
    std::sort(cli.begin(), cli.end());  // database ids follow the order of reach_trials()
    ASSERT_EQ(cli.size(), core.errors.size()) << m["name"];
    for (std::size_t i = 0; i < cli.size(); ++i) EXPECT_NEAR(cli[i].second, core.errors[i].error_m, 1e-12) << m["name"];
  }
}

TEST_F(EvaluateCli, CodingAndCandidatesAreSweptAndReported) {
  const Output o = run("evaluate --db reach.db --cv subject --method knn --k 50 --average mean "
                       "--sweep coding=polar+world,vector+transport --sweep candidates=all,task --out-json c.json");
  ASSERT_EQ(o.rc, 0) << o.err;
  EXPECT_THAT(o.out, HasSubstr("knn coding=vector+transport candidates=task: 27 predicted, 0 failed, median "));
  const json r = report("c.json");
  ASSERT_EQ(r["methods"].size(), 4U);
  EXPECT_EQ(r["methods"][0]["params"]["coding"], "polar+world");
  EXPECT_EQ(r["methods"][0]["params"]["candidates"], "all");
  EXPECT_EQ(r["methods"][3]["name"], "knn coding=vector+transport candidates=task");
  EXPECT_EQ(r["methods"][3]["params"]["coding"], "vector+transport");
  EXPECT_EQ(r["methods"][3]["params"]["candidates"], "task");
  // Another coding or candidate set is another prediction (the reach set's subjects differ).
  EXPECT_NE(r["methods"][0]["summary"]["mean_m"], r["methods"][2]["summary"]["mean_m"]);
  EXPECT_NE(r["methods"][0]["summary"]["mean_m"], r["methods"][1]["summary"]["mean_m"]);
  // Options outside a sweep are spelled out in the command.
  const Output one = run("evaluate --db reach.db --cv subject --method knn --coding vector+world --candidates task "
                         "--out-json one.json");
  ASSERT_EQ(one.rc, 0) << one.err;
  EXPECT_THAT(report("one.json")["command"].get<std::string>(), HasSubstr(" --coding vector+world --candidates task"));
}

TEST_F(EvaluateCli, LengthsFromStatureUseTheShippedModel) {
  const Output o = run("evaluate --db reach.db --cv subject --method knn --lengths stature --out-json s.json");
  ASSERT_EQ(o.rc, 0) << o.err;
  EXPECT_THAT(o.out, HasSubstr("segment lengths given to knn / warp: from stature: stature model "));
  EXPECT_THAT(o.out, HasSubstr("arm3-ansur2.json"));
  EXPECT_THAT(o.out, HasSubstr("knn: 27 predicted, 0 failed")) << o.err;
  const json r = report("s.json");
  EXPECT_EQ(r["methods"][0]["params"]["segment_lengths"], "stature");
  EXPECT_THAT(r["segment_lengths"].get<std::string>(), HasSubstr("from stature"));
  // hand.db's subjects have statures too, but reach.db without them would fail at once:
  const Output bad = run("evaluate --db dup.db --cv motion --method knn --lengths stature --stature-model nosuch.json");
  EXPECT_EQ(bad.rc, 1);
}

TEST_F(EvaluateCli, SweepNamesTheBestAndPredictUsesTheSavedChoice) {
  const Output o = run("evaluate --db reach.db --cv subject --method mean,knn,warp --sweep k=1..3 --sweep average=median,mean "
                       "--out-json sweep.json --out-md sweep.md --save-choice choice.json");
  ASSERT_EQ(o.rc, 0) << o.err;
  const json r = report("sweep.json");
  // mean once, knn 3 x 2, warp once (k and average do not apply to it).
  ASSERT_EQ(r["methods"].size(), 8U);
  EXPECT_EQ(r["methods"][0]["name"], "mean");
  EXPECT_EQ(r["methods"][1]["name"], "knn k=1 average=median");
  EXPECT_EQ(r["methods"][6]["name"], "knn k=3 average=mean");
  EXPECT_EQ(r["methods"][7]["name"], "warp");
  // The best is the lowest median among knn / warp, recomputed here from the report.
  std::string best;
  double best_median = 1e9, best_mean = 1e9;
  for (std::size_t i = 1; i < 8; ++i) {
    const json& s = r["methods"][i]["summary"];
    const double med = s["median_m"].get<double>(), mean = s["mean_m"].get<double>();
    if (med < best_median || (med == best_median && mean < best_mean)) {
      best = r["methods"][i]["name"];
      best_median = med;
      best_mean = mean;
    }
  }
  EXPECT_EQ(r["best"]["name"], best);
  EXPECT_THAT(o.out, HasSubstr("best by cross-validated median error: " + best + " (median "));
  EXPECT_THAT(o.out, HasSubstr("choice written to choice.json (" + best + ")\n"));
  const json c = report("choice.json");
  EXPECT_EQ(c["format"], "mopred-method-choice");
  EXPECT_EQ(c["k"], r["best"]["params"]["k"]);
  EXPECT_EQ(c["average"], r["best"]["params"]["average"]);
  EXPECT_EQ(c["evaluation"]["cv"], "leave-one-subject-out");
  EXPECT_EQ(c["evaluation"]["median_error_m"].get<double>(), best_median);
  EXPECT_THAT(io::read_text_file(dir_->file("sweep.md")), HasSubstr("**" + best + "**"));

  // mopred predict --choice: the saved settings, unless given on the command line.
  ASSERT_EQ(run("encode --db reach.db").rc, 0);
  const std::string predict = "predict --db reach.db --stature 1.95 --target 0.3,-0.2,1.2 --out p.json --choice choice.json";
  Output p = run(predict);
  ASSERT_EQ(p.rc, 0) << p.err;
  const std::string k = std::to_string(c["k"].get<int>());
  EXPECT_THAT(p.out, HasSubstr("method choice choice.json (leave-one-subject-out median error "));
  EXPECT_THAT(p.out, HasSubstr("knn k=" + k + " average " + c["average"].get<std::string>()));
  json doc = report("p.json");
  EXPECT_EQ(doc["provenance"]["k"], c["k"]);
  EXPECT_EQ(doc["provenance"]["average"], "weighted-" + c["average"].get<std::string>());
  EXPECT_EQ(doc["provenance"]["similarity"], c["similarity"]);
  p = run(predict + " --k 7");
  ASSERT_EQ(p.rc, 0) << p.err;
  EXPECT_EQ(report("p.json")["provenance"]["k"], 7);
  io::write_text_file(dir_->file("bad-choice.json"), "{\"format\": \"mopred-method-choice\", \"format_version\": 1, "
                                                     "\"method\": \"regression\"}");
  p = run("predict --db reach.db --stature 1.95 --target 0.3,-0.2,1.2 --out p.json --choice bad-choice.json");
  EXPECT_EQ(p.rc, 1);
  EXPECT_THAT(p.err, HasSubstr("bad-choice.json: /method: expected knn or warp (the methods an evaluation sweep "
                               "chooses), got 'regression'"));
}

TEST_F(EvaluateCli, ExternalTestIsTheLeaveOneSubjectOutFoldOfThatSubject) {
  Output o = run("evaluate --db reach-s01.db --test reach-s2.db --method mean-shifted,knn,warp --out-json ext.json "
                 "--out-md ext.md");
  ASSERT_EQ(o.rc, 0) << o.err;
  EXPECT_THAT(o.out, HasSubstr("external test: 9 trials of reach-s2.db predicted from the 18 of reach-s01.db (test trial "
                               "ids in the reports: the test database's id + 100)\n"));
  EXPECT_THAT(o.out, HasSubstr("cross-validation: external-test, 1 folds\n"));
  const json ext = report("ext.json");
  EXPECT_EQ(ext["test"]["database"], "reach-s2.db");
  EXPECT_EQ(ext["test"]["trial_id_offset"], 100);
  EXPECT_EQ(ext["natural_variation"]["pairs"].size(), 9U);  // S2's 3 tasks x 3 pairs only
  EXPECT_THAT(io::read_text_file(dir_->file("ext.md")), HasSubstr("- external test: every trial of `reach-s2.db`"));
  o = run("evaluate --db reach.db --cv subject --method mean-shifted,knn,warp --out-json loso3.json");
  ASSERT_EQ(o.rc, 0) << o.err;
  const json loso = report("loso3.json");
  // Predicting S2 from S0 and S1 is the LOSO fold of S2: the same errors, task by task.
  for (std::size_t m = 0; m < 3; ++m) {
    std::multimap<std::string, double> a, b;
    for (const auto& p : loso["methods"][m]["predictions"])
      if (p["subject"] == "S2") a.emplace(p["task"].get<std::string>(), p["error_m"].get<double>());
    for (const auto& p : ext["methods"][m]["predictions"]) {
      EXPECT_EQ(p["subject"], "S2");
      EXPECT_GT(p["trial"].get<std::int64_t>(), 100);
      b.emplace(p["task"].get<std::string>(), p["error_m"].get<double>());
    }
    ASSERT_EQ(a.size(), 9U);
    EXPECT_EQ(a, b) << ext["methods"][m]["name"];
  }
}

}  // namespace
}  // namespace mopred
