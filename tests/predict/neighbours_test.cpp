// Neighbour selection: the paper's rank rule on a hand-made set, deterministic ties, the fast
// path equal to the full ranking on random sets, scheme parsing, errors.
#include "mopred/predict/neighbours.hpp"

#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

namespace mopred {
namespace {

Exemplar ex(std::int64_t id, double stature, Vec3 target, std::string task = "", Vec3 start = Vec3::Zero()) {
  Exemplar e;
  e.trial_id = id;
  e.stature_m = stature;
  e.target = target;
  e.task = std::move(task);
  e.start = start;
  return e;
}

TEST(neighbours, PaperRuleOnAHandMadeSet) {
  // Query: stature 1.70, target (1, 0, 0), no start (the start criterion is skipped).
  const std::vector<Exemplar> set = {
      ex(10, 1.70, {1.00, 0, 0}),  // stature rank 1, target rank 1 -> 2
      ex(11, 1.80, {1.05, 0, 0}),  // stature |0.10| rank 4, target 0.05 rank 2 -> 6
      ex(12, 1.65, {1.30, 0, 0}),  // stature 0.05 rank 2, target 0.30 rank 4 -> 6
      ex(13, 1.90, {1.10, 0, 0}),  // stature 0.20 rank 5, target 0.10 rank 3 -> 8
      ex(14, 1.62, {2.00, 0, 0}),  // stature 0.08 rank 3, target 1.00 rank 5 -> 8
  };
  NeighbourQuery q;
  q.target = Vec3(1.0, 0, 0);
  q.stature_m = 1.70;
  const auto nb = select_neighbours(set, q, SimilarityScheme{}, 3);
  ASSERT_EQ(nb.size(), 3U);
  EXPECT_EQ(nb[0].trial_id, 10);
  EXPECT_DOUBLE_EQ(nb[0].score, 2.0);
  // 11 and 12 tie on score 6: the nearer target (11) first.
  EXPECT_EQ(nb[1].trial_id, 11);
  EXPECT_EQ(nb[2].trial_id, 12);
  EXPECT_DOUBLE_EQ(nb[1].score, 6.0);
  EXPECT_DOUBLE_EQ(nb[2].score, 6.0);
  // Triangular weights k, k-1, ..., 1.
  EXPECT_EQ(nb[0].weight, 3.0);
  EXPECT_EQ(nb[1].weight, 2.0);
  EXPECT_EQ(nb[2].weight, 1.0);
  EXPECT_EQ(nb[2].rank, 3);
  // Equal weights, and fewer candidates than k.
  SimilarityScheme eq;
  eq.weights = NeighbourWeights::Equal;
  const auto all = select_neighbours(set, q, eq, 10);
  ASSERT_EQ(all.size(), 5U);
  for (const auto& n : all) EXPECT_EQ(n.weight, 1.0);
  EXPECT_EQ(select_neighbours(set, q, SimilarityScheme{}, 10)[0].weight, 5.0);
}

TEST(neighbours, TiesAverageRanksAndFinalTiesGoByTargetThenTrialId) {
  // Equal statures share the average rank; equal targets leave the trial id to decide.
  const std::vector<Exemplar> set = {ex(7, 1.70, {1, 0, 0}), ex(3, 1.70, {1, 0, 0}), ex(5, 1.75, {1.2, 0, 0})};
  NeighbourQuery q;
  q.target = Vec3(1, 0, 0);
  q.stature_m = 1.70;
  const auto nb = select_neighbours(set, q, SimilarityScheme{}, 3);
  EXPECT_EQ(nb[0].trial_id, 3);
  EXPECT_EQ(nb[1].trial_id, 7);
  EXPECT_DOUBLE_EQ(nb[0].score, 1.5 + 1.5);
  EXPECT_EQ(nb[2].trial_id, 5);
}

TEST(neighbours, TaskMaskStartAndMissingValues) {
  std::vector<Exemplar> set = {ex(1, 1.7, {1, 0, 0}, "a"), ex(2, 1.7, {1, 0, 0}, "b", {0.5, 0, 0}),
                               ex(3, 1.7, {1, 0, 0}, "b", {0, 0, 0})};
  set[0].stature_m.reset();
  NeighbourQuery q;
  q.target = Vec3(1, 0, 0);
  q.task = "b";
  q.start = Vec3(0.5, 0, 0);
  auto nb = select_neighbours(set, q, SimilarityScheme{}, 5);
  ASSERT_EQ(nb.size(), 2U);
  EXPECT_EQ(nb[0].trial_id, 2) << "the start decides";
  const std::vector<std::uint8_t> mask = {1, 0, 1};
  nb = select_neighbours(set, q, SimilarityScheme{}, 5, mask);
  ASSERT_EQ(nb.size(), 1U);
  EXPECT_EQ(nb[0].trial_id, 3);
  // A candidate without a stature ranks last on stature.
  NeighbourQuery qs;
  qs.target = Vec3(1, 0, 0);
  qs.stature_m = 1.7;
  nb = select_neighbours(set, qs, SimilarityScheme::parse("stature"), 3);
  EXPECT_EQ(nb.back().trial_id, 1);
  q.task = "zzz";
  EXPECT_TRUE(select_neighbours(set, q, SimilarityScheme{}, 5).empty());
}

TEST(neighbours, SchemeParseAndName) {
  const auto s = SimilarityScheme::parse("target*2+stature+sex/equal");
  EXPECT_EQ(s.criteria.size(), 3U);
  EXPECT_EQ(s.criteria[0].weight, 2.0);
  EXPECT_EQ(s.weights, NeighbourWeights::Equal);
  EXPECT_EQ(s.name(), "target*2+stature+sex/equal");
  EXPECT_EQ(SimilarityScheme::parse(SimilarityScheme{}.name()).name(), SimilarityScheme{}.name());
  EXPECT_THROW((void)SimilarityScheme::parse("target+height"), ParameterError);
  EXPECT_THROW((void)SimilarityScheme::parse("target/cubic"), ParameterError);
  EXPECT_THROW((void)SimilarityScheme::parse("target*x"), ParameterError);
  EXPECT_THROW((void)SimilarityScheme::parse("target*0"), ParameterError);
  EXPECT_THROW((void)SimilarityScheme::parse("target+target"), ParameterError);
}

TEST(neighbours, BadQueriesAreRefused) {
  const std::vector<Exemplar> set = {ex(1, 1.7, {1, 0, 0})};
  NeighbourQuery q;
  EXPECT_THROW((void)select_neighbours(set, q, SimilarityScheme{}, 0), ParameterError);
  q.target = Vec3(std::nan(""), 0, 0);
  EXPECT_THROW((void)select_neighbours(set, q, SimilarityScheme{}, 1), ParameterError);
  q.target = Vec3::Zero();
  q.stature_m = -1.0;
  EXPECT_THROW((void)select_neighbours(set, q, SimilarityScheme{}, 1), ParameterError);
  q.stature_m.reset();
  const std::vector<std::uint8_t> mask = {1, 1};
  EXPECT_THROW((void)select_neighbours(set, q, SimilarityScheme{}, 1, mask), ParameterError);
}

// The O(N) path (and its bucket-sort ranking) selects exactly what the full ranking selects,
// ties, masks, missing values and far outliers included.
RC_GTEST_PROP(neighbours, FastPathEqualsFullRanking, ()) {
  const int n = *rc::gen::inRange(1, 1500);
  const int grid = *rc::gen::element(3, 20, 1000);  // coarse grids make many ties
  std::vector<Exemplar> set;
  for (int i = 0; i < n; ++i) {
    Exemplar e = ex(1000 - i, 1.5 + (*rc::gen::inRange(0, grid)) * 0.5 / grid,
                    Vec3(*rc::gen::inRange(0, grid), *rc::gen::inRange(0, grid), 0) / grid, i % 3 == 0 ? "a" : "b",
                    Vec3(*rc::gen::inRange(0, grid), 0, 0) / grid);
    if (*rc::gen::inRange(0, 10) == 0) e.stature_m.reset();
    // Rare far outliers crowd every other value into a few buckets of the fast ranking.
    if (*rc::gen::inRange(0, 200) == 0) e.target *= 1e6;
    e.age = *rc::gen::inRange(20, 60);
    set.push_back(e);
  }
  NeighbourQuery q;
  q.target = Vec3(*rc::gen::inRange(0, grid), *rc::gen::inRange(0, grid), 0) / grid;
  if (*rc::gen::arbitrary<bool>()) q.start = Vec3(0.5, 0, 0);
  q.stature_m = 1.72;
  q.age = 40;
  if (*rc::gen::inRange(0, 4) == 0) q.task = "b";
  SimilarityScheme s;
  s.criteria = {{Criterion::Target, *rc::gen::inRange(1, 4) * 1.0}, {Criterion::Start, 1.0},
                {Criterion::Stature, *rc::gen::inRange(1, 3) * 0.5}};
  if (*rc::gen::arbitrary<bool>()) s.criteria.push_back({Criterion::Age, 1.0});
  std::vector<std::uint8_t> mask;
  if (*rc::gen::arbitrary<bool>())
    for (int i = 0; i < n; ++i) mask.push_back(static_cast<std::uint8_t>(i % 7 != 0));
  const int k = *rc::gen::inRange(1, 20);
  const auto fast = select_neighbours(set, q, s, k, mask);
  const auto full = select_neighbours_full(set, q, s, k, mask);
  RC_ASSERT(fast.size() == full.size());
  for (std::size_t i = 0; i < fast.size(); ++i) {
    RC_ASSERT(fast[i].trial_id == full[i].trial_id);
    RC_ASSERT(fast[i].index == full[i].index);
    RC_ASSERT(fast[i].score == full[i].score);
    RC_ASSERT(fast[i].weight == full[i].weight);
    RC_ASSERT(fast[i].target_distance_m == full[i].target_distance_m);
  }
  // A table of some exemplars (as a Predictor keeps per task) selects what the reference selects
  // among those exemplars, with the same exemplar indices and the same mask.
  std::vector<int> rows;
  for (int i = 0; i < n; ++i)
    if (set[static_cast<std::size_t>(i)].task == "b") rows.push_back(i);
  const NeighbourTable part(set, rows);
  RC_ASSERT(part.size() == rows.size());
  RC_ASSERT(part.exemplar_count() == set.size());
  NeighbourQuery any_task = q;
  any_task.task.reset();
  const auto from_part = select_neighbours(part, any_task, s, k, mask);
  if (rows.empty()) {  // (an empty candidate list means every exemplar to the reference)
    RC_ASSERT(from_part.empty());
    return;
  }
  const auto from_rows = select_neighbours_full(set, any_task, s, k, mask, rows);
  RC_ASSERT(from_part.size() == from_rows.size());
  for (std::size_t i = 0; i < from_part.size(); ++i) {
    RC_ASSERT(from_part[i].index == from_rows[i].index);
    RC_ASSERT(from_part[i].trial_id == from_rows[i].trial_id);
    RC_ASSERT(from_part[i].score == from_rows[i].score);
  }
}

TEST(neighbours, ATableOfSomeExemplarsRefusesACandidateList) {
  const std::vector<Exemplar> set = {ex(1, 1.7, {1, 0, 0}), ex(2, 1.8, {0, 1, 0})};
  const std::vector<int> rows = {1};
  const NeighbourTable part(set, rows);
  NeighbourQuery q;
  q.target = Vec3(1, 0, 0);
  const auto nb = select_neighbours(part, q, SimilarityScheme{}, 5);
  ASSERT_EQ(nb.size(), 1u);
  EXPECT_EQ(nb[0].index, 1);
  EXPECT_EQ(nb[0].trial_id, 2);
  const std::vector<int> among = {0};
  EXPECT_THROW((void)select_neighbours(part, q, SimilarityScheme{}, 5, {}, among), ParameterError);
  const std::vector<int> bad = {5};
  EXPECT_THROW(NeighbourTable(set, bad), ParameterError);
}

}  // namespace
}  // namespace mopred
