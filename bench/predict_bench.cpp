// Prediction speed (issue 5, item 10): one four-phase box-task prediction with k = 5 on databases
// of 1k, 3k, 10k and 100k motions (the paper's size is 3,000), split into neighbour selection,
// descriptor averaging and decoding, with the O(N log N) full ranking measured in the same run as
// the peer of the O(N) selection. Figures and command: docs/performance.md.
#include <benchmark/benchmark.h>

#include <array>
#include <map>
#include <random>

#include "mopred/predict/predictor.hpp"
#include "test_motions.hpp"

namespace {

using namespace mopred;

// N exemplars in four tasks: 24 distinct encoded motions, replicated with jittered coefficients,
// targets spread over a shelf grid, statures 1.50..1.95 m. Deterministic.
struct Database {
  std::vector<Exemplar> exemplars;
  std::vector<Descriptor> descriptors;
};

const Database& database(int n) {
  static std::map<int, Database> cache;
  auto it = cache.find(n);
  if (it != cache.end()) return it->second;
  const auto& file = testing::humosim23_file();
  const DescriptorPlan plan(file.linkage);
  std::vector<Descriptor> base;
  for (int i = 0; i < 24; ++i) {
    testing::MotionShape s;
    s.hand_shift = Vec3(0.05 + 0.01 * i, -0.15 + 0.012 * i, -0.1 + 0.015 * i);
    s.phase = 0.3 * i;
    s.frames = 60 + i;
    base.push_back(encode_descriptor(plan, testing::make_test_motion(file, s)));
  }
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Database db;
  for (int i = 0; i < n; ++i) {
    Descriptor d = base[static_cast<std::size_t>(i) % base.size()];
    for (Eigen::Index c = 0; c < d.coefficients.size(); ++c) d.coefficients.data()[c] += 0.01 * u(rng);
    Exemplar e;
    e.trial_id = i + 1;
    e.subject = "S" + std::to_string(i % 100);
    e.stature_m = 1.725 + 0.225 * u(rng);
    e.task = "phase" + std::to_string(1 + i % 4);
    e.start = d.start;
    e.target = d.target + 0.1 * Vec3(u(rng), u(rng), u(rng));
    d.target = e.target;
    db.exemplars.push_back(e);
    db.descriptors.push_back(std::move(d));
  }
  return cache.emplace(n, std::move(db)).first->second;
}

const Predictor& predictor(int n) {
  static std::map<int, std::unique_ptr<Predictor>> cache;
  auto& p = cache[n];
  if (!p) {
    const Database& db = database(n);
    p = std::make_unique<Predictor>(testing::humosim23_file().linkage, 8, db.exemplars, db.descriptors);
  }
  return *p;
}

// The per-task candidate lists (phase1..phase4), as the Predictor keeps them: no string compare
// per motion.
const std::array<std::vector<int>, 4>& task_index(const Predictor& p) {
  static std::map<const Predictor*, std::array<std::vector<int>, 4>> cache;
  auto [it, fresh] = cache.try_emplace(&p);
  if (fresh)
    for (int i = 0; i < p.size(); ++i)
      for (int ph = 0; ph < 4; ++ph)
        if (p.exemplars()[static_cast<std::size_t>(i)].task == "phase" + std::to_string(ph + 1)) it->second[ph].push_back(i);
  return it->second;
}

NeighbourQuery query(const Predictor& p) {
  NeighbourQuery q;
  q.target = p.exemplars()[0].target + Vec3(0.01, -0.02, 0.01);
  q.start = p.exemplars()[0].start;
  q.stature_m = 1.70;
  return q;
}

// Neighbour selection of the four phases (k = 5) by `select(predictor, query, scheme, phase)`.
template <class Select>
void select_four_phases(benchmark::State& state, Select select) {
  const Predictor& p = predictor(static_cast<int>(state.range(0)));
  NeighbourQuery q = query(p);
  const SimilarityScheme scheme;
  for (auto _ : state)
    for (int ph = 0; ph < 4; ++ph) benchmark::DoNotOptimize(select(p, q, scheme, ph));
}

const NeighbourTable& phase_table(const Predictor& p, int phase) {
  return *p.neighbour_table("phase" + std::to_string(phase + 1));
}

// The fast selection from the Predictor's per-task tables, as predict() does (rank bounds,
// exact ranks for the few that remain; expected O(N)).
void BM_SelectFourPhases(benchmark::State& state) {
  select_four_phases(state, [](const Predictor& p, const NeighbourQuery& q, const SimilarityScheme& s, int ph) {
    return select_neighbours(phase_table(p, ph), q, s, 5);
  });
}

// The same by the sorting reference over the exemplar records of each task, O(N log N): the peer.
void BM_SelectFourPhasesFullRanking(benchmark::State& state) {
  select_four_phases(state, [](const Predictor& p, const NeighbourQuery& q, const SimilarityScheme& s, int ph) {
    return select_neighbours_full(p.exemplars(), q, s, 5, {}, task_index(p)[static_cast<std::size_t>(ph)]);
  });
}

// Selection + weighted median of the five descriptors, four phases (the prediction itself, in
// descriptor form; what the paper timed).
void BM_PredictDescriptorsFourPhases(benchmark::State& state) {
  const Predictor& p = predictor(static_cast<int>(state.range(0)));
  NeighbourQuery q = query(p);
  const SimilarityScheme scheme;
  for (auto _ : state)
    for (int ph = 0; ph < 4; ++ph) {
      const auto nb = select_neighbours(phase_table(p, ph), q, scheme, 5);
      std::vector<const Descriptor*> ds;
      std::vector<double> w;
      for (const auto& n : nb) {
        ds.push_back(&p.descriptor(n.index));
        w.push_back(n.weight);
      }
      benchmark::DoNotOptimize(combine_descriptors(ds, w, Average::WeightedMedian));
    }
}

// The whole four-phase prediction decoded into a continuous motion at `rate` Hz
// (about 4 x 1 s of 23 markers).
void BM_PredictMotionFourPhases(benchmark::State& state) {
  const Predictor& p = predictor(static_cast<int>(state.range(0)));
  const double rate = static_cast<double>(state.range(1));
  const auto& d0 = p.descriptor(0);
  SubjectSpec subj{d0.link_lengths_m, 1.70, {}, {}, {}};
  const Vec3 home = p.exemplars()[0].start, shelf = p.exemplars()[0].target;
  const std::vector<PhaseSpec> phases = {{"phase1", shelf, std::nullopt}, {"phase2", std::nullopt, std::nullopt},
                                         {"phase3", shelf, std::nullopt}, {"phase4", home, std::nullopt}};
  PredictOptions opt;
  opt.rate_hz = rate;
  DescriptorWorkspace ws(p.plan());
  int frames = 0;
  for (auto _ : state) {
    const Prediction pr = p.predict(subj, home, phases, opt, ws);
    frames = pr.motion.frame_count();
    benchmark::DoNotOptimize(pr.motion.data().data());
  }
  state.counters["frames"] = frames;
}

BENCHMARK(BM_SelectFourPhases)->Arg(1000)->Arg(3000)->Arg(10000)->Arg(100000)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_SelectFourPhasesFullRanking)->Arg(1000)->Arg(3000)->Arg(10000)->Arg(100000)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_PredictDescriptorsFourPhases)->Arg(1000)->Arg(3000)->Arg(10000)->Arg(100000)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_PredictMotionFourPhases)->Args({3000, 10})->Args({3000, 30})->Args({3000, 60})->Args({100000, 30})
    ->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
