// Tests of include/mopred/evaluation/regression_method.hpp: the regression method refitted per
// fold reproduces an exact linear relation of the training trials for the held-out trial, agrees
// with an independent least-squares fit (Eigen's QR on hand-built X and Y), never fits on the
// held-out subject (spied on every prediction), fits once per fold, and names bad settings.
#include "mopred/evaluation/regression_method.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/QR>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "mopred/evaluation/evaluate.hpp"
#include "mopred/evaluation/method_registry.hpp"
#include "reach_set.hpp"

namespace mopred {
namespace {

using ::testing::HasSubstr;

const Linkage& arm3() {
  static const Linkage lk = io::load_linkage(MOPRED_SOURCE_DIR "/linkages/arm3.json").linkage;
  return lk;
}

Vec3 offset_of(int j) { return {0.1 * std::sin(1.3 * j), 0.08 * std::cos(0.7 * j + 0.2), 0.05 * j - 0.2}; }

// One reach translated rigidly by offset_of(j), j = 0..8, subjects S0..S2 (three each). Every
// descriptor curve is the same for all of them and the start, target and shoulder anchor move with
// the offset, so the descriptor is an exact linear function of the target: a model of
// target_x + target_y + target_z must predict a held-out trial's own descriptor.
EvalSet translated_set() {
  const Motion base = evaltest::reach_motion(0, 1, 0);
  std::vector<EvalTrial> trials;
  for (int j = 0; j < 9; ++j) {
    Eigen::Matrix3Xd data = base.data();
    data.colwise() += offset_of(j);
    EvalTrial t{j + 1, "S" + std::to_string(j / 3), "T", std::nullopt, Motion(base.markers(), base.rate_hz(), data),
                std::nullopt, {{"to", "T"}, {"rep", std::to_string(j % 3)}}};
    trials.push_back(std::move(t));
  }
  return EvalSet(arm3(), std::move(trials));
}

// The decode of descriptor `d` for held-out trial q, as every method decodes.
Motion decode_for(const EvalDescriptors& ds, const EvalQuery& q, const Descriptor& d) {
  const SubjectSpec subject = held_out_subject(ds.set().linkage(), q, LengthSource::measured, nullptr);
  const PhaseSpec phase{std::nullopt, q.target, std::nullopt};
  DescriptorWorkspace ws(ds.predictor().plan());
  const PhaseDescriptorSource source = [&](std::size_t, const PhaseSpec&, const std::optional<Vec3>&) {
    PhasePrediction pp;
    pp.descriptor = d;
    return pp;
  };
  PredictOptions options;
  options.method = Method::Regression;
  return ds.predictor().predict(subject, q.start, std::span<const PhaseSpec>(&phase, 1), options, source, ws).motion;
}

double max_abs_difference(const Motion& a, const Motion& b) {
  EXPECT_EQ(a.frame_count(), b.frame_count());
  if (a.frame_count() != b.frame_count()) return 1e9;
  return (a.data() - b.data()).cwiseAbs().maxCoeff();
}

std::vector<std::string> subjects_of(const EvalSet& set) {
  std::vector<std::string> s;
  for (int i = 0; i < set.size(); ++i) s.push_back(set.trial(i).subject);
  return s;
}

MethodParams regression_params(std::string formula) {
  MethodParams p;
  p.formula = std::move(formula);
  return p;
}

TEST(RegressionMethod, ReproducesAnExactLinearRelationForTheHeldOutTrial) {
  const EvalSet set = translated_set();
  const EvalDescriptors d(set, 8);
  ASSERT_TRUE(d.unencoded().empty());
  for (const CrossValidation& cv : {CrossValidation::leave_one_motion_out(set.size()),
                                    CrossValidation::leave_one_subject_out(subjects_of(set))}) {
    HeldOutRegression r(d, regression_params("target_x + target_y + target_z"));
    for (int f = 0; f < cv.fold_count(); ++f) {
      const Fold fold = cv.fold(f);
      for (const int q : fold.queries) {
        const Prediction p = r.predict(set.query(q), fold.training);
        // The held-out trial's own descriptor, decoded alike: the answer the model must give.
        const Motion expected = decode_for(d, set.query(q), d.predictor().descriptor(d.exemplar_of(q)));
        EXPECT_LT(max_abs_difference(p.motion, expected), 1e-9) << cv_scheme_name(cv.scheme()) << " trial " << q;
        // And so the prediction is the observed motion up to the descriptor's smoothing (m = 8).
        EXPECT_LT((p.motion.at(0, 0) - set.trial(q).motion.at(0, 0)).norm(), 1e-9);  // the shoulder anchor
      }
    }
    EXPECT_EQ(r.fits(), cv.fold_count());  // one fit per fold, not per query
  }
}

TEST(RegressionMethod, AgreesWithAnIndependentLeastSquaresFit) {
  const EvalSet set = evaltest::reach_set();
  const EvalDescriptors d(set, 8);
  const int q = 13;  // subject S1; its fold trains on S0 and S2
  std::vector<int> training;
  for (int i = 0; i < set.size(); ++i)
    if (set.trial(i).subject != "S1") training.push_back(i);
  HeldOutRegression r(d, regression_params("target_x + target_y + target_z + start_z"));
  const Prediction p = r.predict(set.query(q), training);

  // Independently: X = [1, target, start_z] and Y = [coefficients | scalars] of the training
  // descriptors, B by Eigen's column-pivoting QR, the prediction x0' B.
  const int m = 8, curves = d.predictor().plan().curve_count();
  const auto n = static_cast<Eigen::Index>(training.size());
  const Descriptor& first = d.predictor().descriptor(0);
  const auto s = static_cast<Eigen::Index>(7 + 3 * first.anchors.size());
  Eigen::MatrixXd x(n, 5), y(n, curves * m + s);
  const auto row_of = [](const Vec3& target, const Vec3& start) {
    Eigen::RowVectorXd v(5);
    v << 1.0, target.x(), target.y(), target.z(), start.z();
    return v;
  };
  Eigen::VectorXd lengths = Eigen::VectorXd::Zero(2);
  for (Eigen::Index i = 0; i < n; ++i) {
    const Descriptor& di = d.predictor().descriptor(d.exemplar_of(training[static_cast<std::size_t>(i)]));
    x.row(i) = row_of(di.target, di.start);
    for (int c = 0; c < curves; ++c) y.row(i).segment(c * m, m) = di.coefficients.col(c).transpose();
    y(i, curves * m) = std::log(di.duration_s);
    for (int a = 0; a < 3; ++a) {
      y(i, curves * m + 1 + a) = di.start(a);
      y(i, curves * m + 4 + a) = di.target(a);
    }
    for (std::size_t k = 0; k < di.anchors.size(); ++k)
      for (int a = 0; a < 3; ++a) y(i, curves * m + 7 + 3 * static_cast<Eigen::Index>(k) + a) = di.anchors[k](a);
    lengths += Eigen::Map<const Eigen::VectorXd>(di.link_lengths_m.data(), 2);
  }
  const Eigen::MatrixXd b = x.colPivHouseholderQr().solve(y);
  const EvalQuery& query = set.query(q);
  const Eigen::RowVectorXd y0 = row_of(query.target, query.start) * b;
  Descriptor expected;
  expected.linkage_id = "arm3";
  expected.linkage_version = 1;
  expected.coefficients.resize(m, curves);
  for (int c = 0; c < curves; ++c) expected.coefficients.col(c) = y0.segment(c * m, m).transpose();
  expected.duration_s = std::exp(y0(curves * m));
  expected.rate_hz = 100.0;
  expected.frame_count = static_cast<int>(std::lround(expected.duration_s * 100.0)) + 1;
  expected.start = y0.segment(curves * m + 1, 3).transpose();
  expected.target = query.target;
  for (Eigen::Index k = curves * m + 7; k + 2 < y0.size(); k += 3) expected.anchors.emplace_back(y0(k), y0(k + 1), y0(k + 2));
  lengths /= static_cast<double>(n);
  expected.link_lengths_m = {lengths(0), lengths(1)};

  ASSERT_NE(r.model(), nullptr);
  const Descriptor got = r.model()->predict(query_covariates(*r.model(), query), query.target).descriptor;
  EXPECT_LT((got.coefficients - expected.coefficients).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_NEAR(got.duration_s, expected.duration_s, 1e-12);
  EXPECT_EQ(got.frame_count, expected.frame_count);
  EXPECT_LT((got.start - expected.start).norm(), 1e-12);
  ASSERT_EQ(got.anchors.size(), expected.anchors.size());
  EXPECT_LT((got.anchors[0] - expected.anchors[0]).norm(), 1e-12);
  EXPECT_LT(max_abs_difference(p.motion, decode_for(d, query, expected)), 1e-9);
  // Decoded for the held-out subject: its start, target and shoulder.
  const Motion& mo = p.motion;
  EXPECT_LT((mo.at(0, 2) - query.start).norm(), 1e-12);
  EXPECT_LT((mo.at(mo.frame_count() - 1, 2) - query.target).norm(), 1e-12);
  EXPECT_LT((mo.at(0, 0) - evaltest::reach_shoulder(1)).norm(), 1e-9);
}

TEST(RegressionMethod, LeaveOneSubjectOutNeverFitsTheHeldOutSubject) {
  const EvalSet set = evaltest::reach_set();
  const NaturalVariation nv = natural_variation(set);
  for (const bool by_region : {false, true}) {
    // By region (one region per task), a region's targets take only two values (the replicates end
    // alike): one target coordinate is what its fold can fit.
    MethodParams params = regression_params(by_region ? "target_x" : "target_x + target_y + target_z");
    params.by_region = by_region;
    std::vector<EvalTrial> trials = evaltest::reach_trials();
    for (auto& t : trials) t.labels = {{"to", t.task}};
    const EvalSet labelled(set.linkage(), std::move(trials));
    const EvalDescriptors dl(labelled, 8);
    auto r = std::make_shared<HeldOutRegression>(dl, params);
    int checked = 0;
    const Predict spy = [&](const EvalQuery& q, std::span<const int> training) {
      const Prediction p = r->predict(q, training);
      EXPECT_EQ(r->fitted(), std::vector<int>(training.begin(), training.end()));
      for (const int t : r->fitted()) {
        EXPECT_NE(labelled.trial(t).subject, q.subject) << "trial " << q.trial_id << " fitted on trial " << t;
        EXPECT_NE(t, q.index);
      }
      ++checked;
      return p.motion;
    };
    const auto cv = CrossValidation::leave_one_subject_out(subjects_of(labelled));
    const EvalResult spied = evaluate(labelled, cv, spy, nv);
    EXPECT_EQ(checked, labelled.size());
    EXPECT_TRUE(spied.failures.empty()) << spied.failures.front().message;
    EXPECT_EQ(r->fits(), 3);  // one per subject
    if (by_region) {
      ASSERT_NE(r->model(), nullptr);
      EXPECT_EQ(r->model()->data().regions.size(), 3U);
    }
    // The registered method is the same computation.
    MethodContext context(labelled);
    const EvalResult reg = evaluate(labelled, cv, find_method("regression").make(context, params), nv);
    ASSERT_EQ(reg.errors.size(), spied.errors.size());
    for (std::size_t i = 0; i < reg.errors.size(); ++i) EXPECT_EQ(reg.errors[i].error_m, spied.errors[i].error_m);
  }
}

TEST(RegressionMethod, CovariatesOfTheTrials) {
  std::vector<EvalTrial> trials = evaltest::reach_trials(2, 2, 2);
  for (std::size_t i = 0; i < trials.size(); ++i)
    trials[i].labels = {{"rep", std::to_string(i % 2)}, {"hand", i % 2 == 0 ? "left" : "right"}};
  const EvalSet set(arm3(), std::move(trials));
  const std::vector<int> rows = {0, 3, 5};
  const regression::CovariateTable t =
      trial_covariates(set, rows, {"stature", "sex", "subject", "target_y", "start_z", "rep", "hand"});
  EXPECT_DOUBLE_EQ(t.numeric("stature")(1), evaltest::reach_stature(0));
  EXPECT_DOUBLE_EQ(t.numeric("stature")(2), evaltest::reach_stature(1));
  EXPECT_EQ(t.factor("sex"), (std::vector<std::string>{"f", "f", "m"}));
  EXPECT_EQ(t.factor("subject"), (std::vector<std::string>{"S0", "S0", "S1"}));
  EXPECT_DOUBLE_EQ(t.numeric("target_y")(1), set.target(3).y());
  EXPECT_DOUBLE_EQ(t.numeric("start_z")(2), set.start(5).z());
  EXPECT_EQ(t.type("rep"), regression::CovariateTable::Type::Numeric);
  EXPECT_EQ(t.numeric("rep")(1), 1.0);
  EXPECT_EQ(t.factor("hand"), (std::vector<std::string>{"left", "right", "right"}));
  EXPECT_EQ(formula_covariates("I(stature^2) + target_x * sex + log(stature)"),
            (std::vector<std::string>{"stature", "target_x", "sex"}));
}

TEST(RegressionMethod, BadSettingsAndMissingCovariatesAreNamed) {
  std::vector<EvalTrial> trials = evaltest::reach_trials(2, 2, 2);
  for (auto& t : trials) t.labels = {{"age", "30"}};
  trials[5].labels.clear();
  trials[6].stature_m.reset();
  const EvalSet set(arm3(), std::move(trials));
  const EvalDescriptors d(set, 8);
  const auto throws = [&](const std::string& formula, const std::string& message, bool by_region = false) {
    MethodParams p = regression_params(formula);
    p.by_region = by_region;
    EXPECT_THAT([&] { (void)make_regression_method(d, p); },
                ::testing::ThrowsMessage<ParameterError>(HasSubstr(message)))
        << formula;
  };
  throws("", "regression: no formula; give one");
  throws("target_x + * sex", "unexpected '*' at character 12");
  throws("tagret_x", "unknown covariate 'tagret_x'; the trials offer: stature, sex, subject, target_x, target_y, "
                     "target_z, start_x, start_y, start_z; labels and attributes: age");
  throws("target_x + age", "covariate 'age': trial 102 (subject S1) has no such label or subject attribute");
  throws("stature", "covariate 'stature': trial 111 (subject S1) has no stature");
  throws("target_x", "regression by region: trial 1 (subject S0) has no 'to' label", true);
  MethodParams p = regression_params("target_x");
  p.m = 6;
  EXPECT_THAT([&] { (void)make_regression_method(d, p); },
              ::testing::ThrowsMessage<ParameterError>(HasSubstr("m = 6, the descriptors have m = 8")));
  p.m = 8;
  p.lengths = LengthSource::stature;
  EXPECT_THAT([&] { (void)make_regression_method(d, p); },
              ::testing::ThrowsMessage<ParameterError>(HasSubstr("no stature model")));
}

TEST(RegressionMethod, AFailedFoldFitOrAnUnseenLevelIsACountedFailure) {
  const EvalSet set = evaltest::reach_set(3, 2, 2);  // 12 trials, 4 per subject
  const EvalDescriptors d(set, 8);
  const NaturalVariation nv = natural_variation(set);
  const auto loso = CrossValidation::leave_one_subject_out(subjects_of(set));
  // subject is a factor whose held-out level no fold has seen.
  EvalResult r = evaluate(set, loso, make_regression_method(d, regression_params("target_x + subject")), nv);
  EXPECT_TRUE(r.errors.empty());
  ASSERT_EQ(r.failures.size(), 12U);
  EXPECT_THAT(r.failures[0].message, HasSubstr("S0"));
  // More coefficients than the 8 training motions of a fold: every query of the fold fails with
  // the fit's message, and the fold is fitted once.
  auto h = std::make_shared<HeldOutRegression>(
      d, regression_params("target_x * target_y * target_z + start_x + start_y"));
  r = evaluate(set, loso, [h](const EvalQuery& q, std::span<const int> t) { return h->predict(q, t).motion; }, nv);
  ASSERT_EQ(r.failures.size(), 12U);
  EXPECT_THAT(r.failures[0].message, HasSubstr("regression fit on the 8 training motions of the fold: "));
  EXPECT_THAT(r.failures[0].message, HasSubstr("10 coefficients"));
  EXPECT_EQ(h->fits(), 3);
  EXPECT_EQ(h->model(), nullptr);
  // A training list holding the query itself is refused.
  HeldOutRegression g(d, regression_params("target_x"));
  EXPECT_THAT([&] { (void)g.predict(set.query(0), std::vector<int>{0, 1, 2, 3, 4}); },
              ::testing::ThrowsMessage<ParameterError>(HasSubstr("is in its own training set")));
}

}  // namespace
}  // namespace mopred
