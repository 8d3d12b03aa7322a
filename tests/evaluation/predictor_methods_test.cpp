// Tests of include/mopred/evaluation/predictor_methods.hpp: knn and warp under evaluation never
// choose a neighbour outside the fold's training trials (property), leave-one-subject-out never
// uses the held-out subject (spied on every prediction), the held-out subject's lengths (measured
// or from stature), start, target and shoulder anchor are the ones decoded, failures are counted.
#include "mopred/evaluation/predictor_methods.hpp"

#include <algorithm>
#include <set>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include "mopred/chain/body_plan.hpp"
#include "mopred/evaluation/evaluate.hpp"
#include "reach_set.hpp"

namespace mopred {
namespace {

using ::testing::HasSubstr;

const EvalSet& set27() {
  static const EvalSet set = evaltest::reach_set();
  return set;
}

const EvalDescriptors& descriptors27() {
  static const EvalDescriptors d(set27(), 8);
  return d;
}

std::vector<std::int64_t> neighbour_ids(const Prediction& p) {
  std::vector<std::int64_t> ids;
  for (const auto& nb : p.phases.front().neighbours) ids.push_back(nb.trial_id);
  return ids;
}

TEST(EvalDescriptors, EncodesEveryTrialAsAnExemplar) {
  const EvalDescriptors& d = descriptors27();
  EXPECT_EQ(d.predictor().size(), 27);
  EXPECT_TRUE(d.unencoded().empty());
  for (int i = 0; i < 27; ++i) {
    ASSERT_EQ(d.exemplar_of(i), i);
    EXPECT_EQ(d.trial_of(i), i);
    const Exemplar& e = d.predictor().exemplars()[static_cast<std::size_t>(i)];
    EXPECT_EQ(e.trial_id, set27().trial(i).id);
    EXPECT_EQ(e.subject, set27().trial(i).subject);
    EXPECT_EQ(e.task, set27().trial(i).task);
    EXPECT_EQ(e.stature_m, set27().trial(i).stature_m);
    EXPECT_EQ(e.sex, set27().trial(i).sex);
  }
}

TEST(EvalDescriptors, TrialsTooShortToEncodeAreListedAndNeverNeighbours) {
  std::vector<EvalTrial> trials = evaltest::reach_trials(2, 2, 2);
  // Trial 0 cut to 5 frames (< m = 8).
  const Motion& full = trials[0].motion;
  trials[0].motion = Motion(full.markers(), full.rate_hz(), full.data().leftCols(15));
  const EvalSet set(io::load_linkage(MOPRED_SOURCE_DIR "/linkages/arm3.json").linkage, std::move(trials));
  const EvalDescriptors d(set, 8);
  ASSERT_EQ(d.unencoded().size(), 1U);
  EXPECT_EQ(d.unencoded()[0].first, set.trial(0).id);
  EXPECT_EQ(d.exemplar_of(0), -1);
  EXPECT_EQ(d.predictor().size(), set.size() - 1);
  HeldOutWorkspace ws(d);
  std::vector<int> training;
  for (int i = 0; i < set.size(); ++i)
    if (i != 1) training.push_back(i);
  MethodParams p;
  p.k = set.size();
  const Prediction pred = predict_held_out(d, set.query(1), training, Method::Knn, p, nullptr, ws);
  const auto ids = neighbour_ids(pred);
  EXPECT_EQ(ids.size(), static_cast<std::size_t>(set.size() - 2));
  EXPECT_EQ(std::count(ids.begin(), ids.end(), set.trial(0).id), 0);
  // The short trial can still be predicted.
  EXPECT_NO_THROW((void)predict_held_out(d, set.query(0), std::vector<int>{2, 3}, Method::Knn, p, nullptr, ws));
}

RC_GTEST_PROP(PredictorMethods, NeighboursAreAlwaysAmongTheTrainingTrials, ()) {
  const EvalSet& set = set27();
  const EvalDescriptors& d = descriptors27();
  HeldOutWorkspace ws(d);
  const int q = *rc::gen::inRange(0, set.size());
  // A random subset of the other trials, never empty.
  const int always = (q + *rc::gen::inRange(1, set.size())) % set.size();
  const auto keep = *rc::gen::container<std::vector<bool>>(static_cast<std::size_t>(set.size()), rc::gen::arbitrary<bool>());
  std::vector<int> training;
  for (int i = 0; i < set.size(); ++i)
    if (i != q && (i == always || keep[static_cast<std::size_t>(i)])) training.push_back(i);
  MethodParams p;
  p.k = *rc::gen::inRange(1, 30);
  p.average = *rc::gen::element(Average::WeightedMedian, Average::WeightedMean);
  const Method method = *rc::gen::element(Method::Knn, Method::Warp);
  const Prediction pred = predict_held_out(d, set.query(q), training, method, p, nullptr, ws);
  const auto ids = neighbour_ids(pred);
  std::set<std::int64_t> allowed;
  for (const int t : training) allowed.insert(set.trial(t).id);
  RC_ASSERT(ids.size() == (method == Method::Warp ? 1U : std::min<std::size_t>(training.size(), p.k)));
  for (const auto id : ids) {
    RC_ASSERT(id != set.trial(q).id);
    RC_ASSERT(allowed.count(id) == 1U);
  }
  // The mask is clear again after every call.
  RC_ASSERT(std::all_of(ws.allowed.begin(), ws.allowed.end(), [](std::uint8_t v) { return v == 0; }));
}

TEST(PredictorMethods, LeaveOneSubjectOutNeverUsesTheHeldOutSubject) {
  const EvalSet& set = set27();
  const EvalDescriptors& d = descriptors27();
  std::vector<std::string> subjects;
  for (int i = 0; i < set.size(); ++i) subjects.push_back(set.trial(i).subject);
  const auto cv = CrossValidation::leave_one_subject_out(subjects);
  const NaturalVariation nv = natural_variation(set);
  for (const Method method : {Method::Knn, Method::Warp}) {
    MethodParams p;
    p.k = 50;  // asks for more than there are: every allowed trial is a neighbour
    auto ws = std::make_shared<HeldOutWorkspace>(d);
    int checked = 0;
    const Predict spy = [&](const EvalQuery& q, std::span<const int> training) {
      const Prediction pred = predict_held_out(d, q, training, method, p, nullptr, *ws);
      for (const auto& nb : pred.phases.front().neighbours) {
        EXPECT_NE(d.predictor().exemplars()[static_cast<std::size_t>(nb.index)].subject, q.subject)
            << "trial " << q.trial_id << " predicted from trial " << nb.trial_id;
        EXPECT_NE(nb.trial_id, q.trial_id);
      }
      if (method == Method::Knn) {
        EXPECT_EQ(pred.phases.front().neighbours.size(), training.size());
      }
      ++checked;
      return pred.motion;
    };
    const EvalResult spied = evaluate(set, cv, spy, nv);
    EXPECT_EQ(checked, set.size());
    EXPECT_TRUE(spied.failures.empty());
    // The registered Predict is the same function.
    const EvalResult r = evaluate(set, cv, make_predictor_method(d, method, p), nv);
    ASSERT_EQ(r.errors.size(), spied.errors.size());
    for (std::size_t i = 0; i < r.errors.size(); ++i) EXPECT_EQ(r.errors[i].error_m, spied.errors[i].error_m);
  }
}

TEST(PredictorMethods, DecodesForTheHeldOutSubjectsLengthsStartTargetAndShoulder) {
  const EvalSet& set = set27();
  const EvalDescriptors& d = descriptors27();
  HeldOutWorkspace ws(d);
  const int q = 13;  // subject S1: lengths and shoulder differ from S0's and S2's
  std::vector<int> training;
  for (int i = 0; i < set.size(); ++i)
    if (set.trial(i).subject != set.trial(q).subject) training.push_back(i);
  const EvalQuery& query = set.query(q);
  for (const Method method : {Method::Knn, Method::Warp}) {
    const Prediction pred = predict_held_out(d, query, training, method, MethodParams{}, nullptr, ws);
    const Motion& m = pred.motion;
    for (int f = 0; f < m.frame_count(); ++f) {
      const auto l = measure_link_lengths(set.linkage(), m.frame(f));
      EXPECT_NEAR(l[0], evaltest::reach_upper(1), 1e-9);
      EXPECT_NEAR(l[1], evaltest::reach_forearm(1), 1e-9);
    }
    EXPECT_LT((m.at(0, 2) - query.start).norm(), 1e-12);
    EXPECT_LT((m.at(m.frame_count() - 1, 2) - query.target).norm(), 1e-12);
    EXPECT_LT((m.at(0, 0) - evaltest::reach_shoulder(1)).norm(), 1e-9);  // the held-out trial's shoulder
  }
}

StatureModel reach_stature_model() {
  std::vector<StatureRow> rows;
  for (int s = 0; s < 3; ++s)
    rows.push_back({evaltest::reach_stature(s), std::nullopt, {evaltest::reach_upper(s), evaltest::reach_forearm(s)}});
  return StatureModel::fit("arm3", 1, {"RSHOULDER-RELBOW", "RELBOW-RWRIST"}, rows, "reach set");
}

TEST(PredictorMethods, LengthsFromStatureAreTheModels) {
  const EvalSet& set = set27();
  const EvalDescriptors& d = descriptors27();
  const StatureModel model = reach_stature_model();
  HeldOutWorkspace ws(d);
  MethodParams p;
  p.lengths = LengthSource::stature;
  const EvalQuery& query = set.query(20);
  const std::vector<int> training = {0, 1, 2, 3, 4, 5, 6, 7, 8};
  const Prediction pred = predict_held_out(d, query, training, Method::Knn, p, &model, ws);
  const auto expected = model.predict(*query.stature_m, Sex::female).links_m;
  const auto l = measure_link_lengths(set.linkage(), pred.motion.frame(pred.motion.frame_count() / 2));
  EXPECT_NEAR(l[0], expected[0], 1e-9);
  EXPECT_NEAR(l[1], expected[1], 1e-9);
  EXPECT_NEAR(l[0], evaltest::reach_upper(2), 1e-9);  // the fit is exact on these subjects
  // Without a model, or with a subject lacking a stature: an error at once, naming it.
  EXPECT_THAT([&] { (void)make_predictor_method(d, Method::Knn, p); },
              ::testing::ThrowsMessage<ParameterError>(HasSubstr("no stature model")));
  std::vector<EvalTrial> trials = evaltest::reach_trials(2, 1, 2);
  trials[3].stature_m.reset();
  const EvalSet no_stature(set.linkage(), std::move(trials));
  const EvalDescriptors d2(no_stature, 8);
  EXPECT_THAT([&] { (void)make_predictor_method(d2, Method::Knn, p, &model); },
              ::testing::ThrowsMessage<ParameterError>(HasSubstr("trial 102 (subject S1) has no stature")));
}

TEST(PredictorMethods, AnUnreachableTargetIsCountedAsAFailure) {
  std::vector<EvalTrial> trials = evaltest::reach_trials(2, 2, 2);
  // Trial 0's wrist moved 1 m away at the last frame: its target is out of any arm's reach.
  Eigen::Matrix3Xd data = trials[0].motion.data();
  const int last = trials[0].motion.frame_count() - 1;
  data.col(3 * last + 2) += Vec3(1.0, 0.0, 0.0);
  trials[0].motion = Motion(trials[0].motion.markers(), trials[0].motion.rate_hz(), std::move(data));
  const EvalSet set(io::load_linkage(MOPRED_SOURCE_DIR "/linkages/arm3.json").linkage, std::move(trials));
  const EvalDescriptors d(set, 8);
  const EvalResult r = evaluate(set, CrossValidation::leave_one_motion_out(set.size()),
                                make_predictor_method(d, Method::Knn, MethodParams{}), natural_variation(set));
  ASSERT_EQ(r.failures.size(), 1U);
  EXPECT_EQ(r.failures[0].trial_id, set.trial(0).id);
  EXPECT_THAT(r.failures[0].message, HasSubstr("reach"));
  EXPECT_EQ(r.errors.size(), static_cast<std::size_t>(set.size() - 1));
}

TEST(PredictorMethods, SameTaskCandidatesAreTheTrainingTrialsOfTheQuerysTask) {
  const EvalSet& set = set27();
  for (const std::string coding : {"polar+world", "vector+transport"}) {
    MethodParams p;
    parse_coding(coding, p.coding);
    const EvalDescriptors d(set, 8, p.coding);
    EXPECT_EQ(d.coding(), coding);
    EXPECT_EQ(d.predictor().plan().coding_name(), coding);
    HeldOutWorkspace ws(d);
    p.k = 50;
    p.same_task = true;
    std::vector<std::string> subjects;
    for (int i = 0; i < set.size(); ++i) subjects.push_back(set.trial(i).subject);
    const auto cv = CrossValidation::leave_one_subject_out(subjects);
    int checked = 0;
    const Predict spy = [&](const EvalQuery& q, std::span<const int> training) {
      const Prediction pred = predict_held_out(d, q, training, Method::Knn, p, nullptr, ws);
      std::size_t expected = 0;
      for (const int t : training) expected += set.trial(t).task == q.task;
      EXPECT_EQ(pred.phases.front().neighbours.size(), expected);
      for (const auto& nb : pred.phases.front().neighbours) {
        const Exemplar& e = d.predictor().exemplars()[static_cast<std::size_t>(nb.index)];
        EXPECT_EQ(e.task, q.task);
        EXPECT_NE(e.subject, q.subject);
      }
      ++checked;
      return pred.motion;
    };
    const EvalResult r = evaluate(set, cv, spy, natural_variation(set));
    EXPECT_EQ(checked, set.size());
    for (const auto& e : r.errors) EXPECT_TRUE(std::isfinite(e.error_m)) << e.trial_id;
  }
}

TEST(PredictorMethods, BadSettingsAreRefused) {
  const EvalDescriptors& d = descriptors27();
  MethodParams p;
  p.k = 0;
  EXPECT_THROW((void)make_predictor_method(d, Method::Knn, p), ParameterError);
  p.k = 5;
  p.m = 6;
  EXPECT_THAT([&] { (void)make_predictor_method(d, Method::Knn, p); },
              ::testing::ThrowsMessage<ParameterError>(HasSubstr("m = 6, the descriptors have m = 8")));
  EXPECT_THROW(EvalDescriptors(set27(), 3), ParameterError);
  p.m = 8;
  parse_coding("vector+transport", p.coding);
  EXPECT_THAT([&] { (void)make_predictor_method(d, Method::Knn, p); },
              ::testing::ThrowsMessage<ParameterError>(
                  HasSubstr("coding vector+transport, the descriptors are coded polar+world")));
  p.coding = DescriptorOptions{};
  p.m = 6;
  EXPECT_EQ(parse_average("mean"), Average::WeightedMean);
  EXPECT_THROW((void)parse_average("mode"), ParameterError);
  EXPECT_EQ(parse_length_source("stature"), LengthSource::stature);
  EXPECT_THAT([] { (void)parse_length_source("guessed"); },
              ::testing::ThrowsMessage<ParameterError>(HasSubstr("expected measured or stature, got 'guessed'")));
  HeldOutWorkspace ws(d);
  EXPECT_THAT([&] { (void)predict_held_out(d, set27().query(0), std::vector<int>{99}, Method::Knn, p, nullptr, ws); },
              ::testing::ThrowsMessage<ParameterError>(HasSubstr("training index 99 outside the set of 27")));
}

}  // namespace
}  // namespace mopred
