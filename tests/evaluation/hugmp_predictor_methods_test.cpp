// Real data: knn and warp on ../shared/data/hugmp-reach (1,500 distinct trials, 5 subjects),
// leave-one-subject-out and leave-one-motion-out. On every one of the predictions the neighbours
// are spied on: never the held-out trial, never (LOSO) a trial of its subject. knn must beat the
// best baseline leave-one-subject-out (docs/accuracy.md). Skips when the shared data is absent.
#include <cmath>
#include <filesystem>
#include <memory>

#include <gtest/gtest.h>

#include "hugmp_set.hpp"
#include "mopred/evaluation/baselines.hpp"
#include "mopred/evaluation/evaluate.hpp"
#include "mopred/evaluation/predictor_methods.hpp"
#include "shared_data.hpp"

namespace mopred {
namespace {

class HugmpPredictorMethods : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    const std::filesystem::path root = std::filesystem::path(MOPRED_SHARED_DATA) / "hugmp-reach";
    if (!std::filesystem::is_directory(root)) return;
    set_ = new EvalSet(evaltest::arm3(), evaltest::without_exact_copies(evaltest::hugmp_trials(evaltest::hugmp_rows(root))));
    descriptors_ = new EvalDescriptors(*set_, 8);
  }
  static void TearDownTestSuite() {
    delete descriptors_;
    delete set_;
  }
  void SetUp() override { MOPRED_REQUIRE_DIR(std::filesystem::path(MOPRED_SHARED_DATA) / "hugmp-reach"); }

  // Runs `method` under `cv`, checking the neighbours of every prediction.
  static EvalResult spied_run(const CrossValidation& cv, Method method, const NaturalVariation& nv) {
    const EvalDescriptors& d = *descriptors_;
    auto ws = std::make_shared<HeldOutWorkspace>(d);
    int bad = 0;
    const Predict spy = [&](const EvalQuery& q, std::span<const int> training) {
      const Prediction p = predict_held_out(d, q, training, method, MethodParams{}, nullptr, *ws);
      for (const auto& nb : p.phases.front().neighbours) {
        const int t = d.trial_of(nb.index);
        if (t == q.index) ++bad;
        if (cv.scheme() == CvScheme::leave_one_subject_out && set_->trial(t).subject == q.subject) ++bad;
      }
      return p.motion;
    };
    EvalResult r = evaluate(*set_, cv, spy, nv);
    EXPECT_EQ(bad, 0) << "neighbours outside the training trials";
    return r;
  }

  static inline EvalSet* set_ = nullptr;
  static inline EvalDescriptors* descriptors_ = nullptr;
};

TEST_F(HugmpPredictorMethods, LeaveOneSubjectOutKnnBeatsTheBestBaselineAndNeverSeesTheSubject) {
  ASSERT_EQ(set_->size(), 1500);
  EXPECT_TRUE(descriptors_->unencoded().empty());
  std::vector<std::string> subjects;
  for (int i = 0; i < set_->size(); ++i) subjects.push_back(set_->trial(i).subject);
  const auto cv = CrossValidation::leave_one_subject_out(subjects);
  const NaturalVariation nv = natural_variation(*set_);
  const EvalResult knn = spied_run(cv, Method::Knn, nv);
  const EvalResult warp = spied_run(cv, Method::Warp, nv);
  const EvalResult shifted = evaluate(*set_, cv, make_mean_shifted_baseline(*set_), nv);
  for (const EvalResult* r : {&knn, &warp}) {
    EXPECT_TRUE(r->failures.empty());
    ASSERT_EQ(r->errors.size(), 1500U);
    for (const auto& e : r->errors) ASSERT_TRUE(std::isfinite(e.error_m) && e.error_m > 0.0) << e.trial_id;
  }
  ASSERT_TRUE(knn.summary && shifted.summary);
  EXPECT_LT(knn.summary->median, shifted.summary->median);
  std::cout << "hugmp-reach LOSO median: knn " << 100 * knn.summary->median << " cm, warp "
            << 100 * warp.summary->median << " cm, mean-shifted " << 100 * shifted.summary->median << " cm\n";
}

// The representation study of docs/accuracy.md: the plain mean of the other subjects' motions of
// the same task, in the radial-vector / transport coding, is closer than the paper's coding of
// the same mean, and than knn's defaults (both by about 0.1 cm; only the direction is asserted).
TEST_F(HugmpPredictorMethods, LeaveOneSubjectOutSameTaskMeanIsBetterInTheVectorTransportCoding) {
  std::vector<std::string> subjects;
  for (int i = 0; i < set_->size(); ++i) subjects.push_back(set_->trial(i).subject);
  const auto cv = CrossValidation::leave_one_subject_out(subjects);
  const NaturalVariation nv = natural_variation(*set_);
  MethodParams mean;
  mean.k = 1000;  // more than any task has: every training motion of the task, equal weights
  mean.average = Average::WeightedMean;
  mean.scheme = SimilarityScheme::parse("target+start/equal");
  mean.same_task = true;
  DescriptorOptions vector_transport;
  parse_coding("vector+transport", vector_transport);
  const EvalDescriptors vt(*set_, 8, vector_transport);
  const EvalResult paper = evaluate(*set_, cv, make_predictor_method(*descriptors_, Method::Knn, mean), nv);
  MethodParams coded = mean;
  coded.coding = vector_transport;
  const EvalResult better = evaluate(*set_, cv, make_predictor_method(vt, Method::Knn, coded), nv);
  const EvalResult knn = evaluate(*set_, cv, make_predictor_method(*descriptors_, Method::Knn, MethodParams{}), nv);
  ASSERT_TRUE(paper.summary && better.summary && knn.summary);
  EXPECT_TRUE(better.failures.empty());
  EXPECT_LT(better.summary->median, paper.summary->median);
  EXPECT_LT(better.summary->median, knn.summary->median);
  std::cout << "hugmp-reach LOSO median, same-task mean: polar+world " << 100 * paper.summary->median
            << " cm, vector+transport " << 100 * better.summary->median << " cm (knn defaults "
            << 100 * knn.summary->median << " cm; natural variation " << 100 * *nv.median_m() << " cm)\n";
}

TEST_F(HugmpPredictorMethods, LeaveOneMotionOutNeverOffersTheHeldOutTrial) {
  const auto cv = CrossValidation::leave_one_motion_out(set_->size());
  const EvalResult knn = spied_run(cv, Method::Knn, natural_variation(*set_));
  EXPECT_TRUE(knn.failures.empty());
  EXPECT_EQ(knn.errors.size(), 1500U);
}

}  // namespace
}  // namespace mopred
