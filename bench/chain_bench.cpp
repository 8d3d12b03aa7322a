/// @file chain_bench.cpp
/// Speed of the stretch-pivot chain coding (issue 2, item 11) against a numerical IK peer,
/// Orocos KDL's ChainIkSolverPos_LMA, on the same main chain and the same targets.
/// Figures, machine and command: docs/performance.md.
///
/// Every benchmark cycles through the fixture's kPostureCount problems (bench/fixture.hpp) so the
/// branch predictor and caches are not flattered by one repeated input. Accuracy is reported as
/// counters computed after the timed loop, on the same problems:
///   endpoint_err_med_m / endpoint_err_max_m  |reached grip - target| (metres)
///   seglen_err_max_m                         worst segment-length error (metres)
///   success_rate                             solve returned >= 0 and endpoint error < 1e-4 m
///   allocs_per_call                          heap allocations per timed call (must be 0 for
///                                            decode), counted by the interposers below
#include <benchmark/benchmark.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <new>
#include <random>
#include <string>
#include <vector>

#include "fixture.hpp"

#if defined(MOPRED_HAVE_KDL)
#include <kdl/chain.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainiksolverpos_lma.hpp>
#include <kdl/frames.hpp>
#include <kdl/jntarray.hpp>
#endif

// ---- allocation counting ----------------------------------------------------------------------
// Benchmark binary only. On glibc the C allocation functions are interposed (this executable's
// definitions win over libc's for every library), which counts operator new (libstdc++ calls
// malloc / aligned_alloc) and Eigen's heap temporaries (Eigen calls std::malloc) alike. Elsewhere
// the global operator new is replaced, which misses Eigen's malloc.
namespace {
std::atomic<std::uint64_t> g_allocations{0};
inline void count_allocation() noexcept { g_allocations.fetch_add(1, std::memory_order_relaxed); }
std::uint64_t allocations() noexcept { return g_allocations.load(std::memory_order_relaxed); }
}  // namespace

#if defined(__GLIBC__)
extern "C" {
void* __libc_malloc(std::size_t size);
void* __libc_calloc(std::size_t count, std::size_t size);
void* __libc_realloc(void* ptr, std::size_t size);
void* __libc_memalign(std::size_t alignment, std::size_t size);

void* malloc(std::size_t size) noexcept {
  count_allocation();
  return __libc_malloc(size);
}
void* calloc(std::size_t count, std::size_t size) noexcept {
  count_allocation();
  return __libc_calloc(count, size);
}
void* realloc(void* ptr, std::size_t size) noexcept {
  count_allocation();
  return __libc_realloc(ptr, size);
}
void* aligned_alloc(std::size_t alignment, std::size_t size) noexcept {
  count_allocation();
  return __libc_memalign(alignment, size);
}
void* memalign(std::size_t alignment, std::size_t size) noexcept {
  count_allocation();
  return __libc_memalign(alignment, size);
}
int posix_memalign(void** out, std::size_t alignment, std::size_t size) noexcept {
  count_allocation();
  if (alignment % sizeof(void*) != 0 || (alignment & (alignment - 1)) != 0) return 22;  // EINVAL
  void* p = __libc_memalign(alignment, size);
  if (!p) return 12;  // ENOMEM
  *out = p;
  return 0;
}
}  // extern "C"
#else
void* operator new(std::size_t size) {
  count_allocation();
  if (void* p = std::malloc(size ? size : 1)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t size) { return ::operator new(size); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
#endif

namespace {

using mopred::bench::ErrorStats;
using mopred::bench::error_stats;
using mopred::bench::fixture;
using mopred::bench::Fixture;
using mopred::bench::kPostureCount;

constexpr double kSuccessTolerance_m = 1e-4;
constexpr std::size_t kMask = kPostureCount - 1;
static_assert((kPostureCount & (kPostureCount - 1)) == 0, "kPostureCount must be a power of two");

void set_allocation_counter(benchmark::State& state, std::uint64_t before, std::uint64_t after) {
  state.counters["allocs_per_call"] =
      static_cast<double>(after - before) / static_cast<double>(state.iterations());
}

void set_accuracy_counters(benchmark::State& state, const std::vector<double>& endpoint_errors,
                           double max_segment_error, int successes) {
  const ErrorStats e = error_stats(endpoint_errors);
  state.counters["endpoint_err_med_m"] = e.median;
  state.counters["endpoint_err_max_m"] = e.max;
  state.counters["seglen_err_max_m"] = max_segment_error;
  state.counters["success_rate"] = static_cast<double>(successes) / kPostureCount;
}

// ---- mopred ---------------------------------------------------------------------------------

void BM_decode_main_chain(benchmark::State& state) {
  const Fixture& f = fixture();
  mopred::ChainWorkspace ws(f.main_plan);
  // Endpoints (columns 0 and 10) are the inputs: the left ball of foot and the target grip.
  std::vector<mopred::Positions> work = f.main_postures;
  std::size_t i = 0;
  const std::uint64_t before = allocations();
  for (auto _ : state) {
    mopred::decode_chain(f.main_plan, f.main_lengths, f.main_params[i], work[i], ws);
    benchmark::DoNotOptimize(work[i].data());
    benchmark::ClobberMemory();
    i = (i + 1) & kMask;
  }
  set_allocation_counter(state, before, allocations());

  std::vector<double> endpoint_errors;
  double seg = 0.0, reconstruction = 0.0;
  int successes = 0;
  for (std::size_t k = 0; k < kPostureCount; ++k) {
    mopred::Positions x = f.main_postures[k];
    x.middleCols(1, x.cols() - 2).setConstant(std::numeric_limits<double>::quiet_NaN());
    mopred::decode_chain(f.main_plan, f.main_lengths, f.main_params[k], x, ws);
    const auto acc = mopred::bench::chain_accuracy(x, f.main_columns, f.main_lengths_m, f.targets[k]);
    endpoint_errors.push_back(acc.endpoint_error_m);
    seg = std::max(seg, acc.max_segment_error_m);
    reconstruction = std::max(reconstruction, mopred::bench::max_marker_distance(x, f.main_postures[k]));
    successes += acc.endpoint_error_m < kSuccessTolerance_m ? 1 : 0;
  }
  set_accuracy_counters(state, endpoint_errors, seg, successes);
  state.counters["posture_err_max_m"] = reconstruction;  // vs the encoded posture
}
BENCHMARK(BM_decode_main_chain);

void BM_decode_body(benchmark::State& state) {
  const Fixture& f = fixture();
  mopred::BodyWorkspace ws(f.body_plan);
  std::vector<mopred::Positions> work = f.body_postures;  // input markers read, others written
  std::size_t i = 0;
  const std::uint64_t before = allocations();
  for (auto _ : state) {
    mopred::decode_body(f.body_plan, f.body_lengths, f.body_params[i], work[i], ws);
    benchmark::DoNotOptimize(work[i].data());
    benchmark::ClobberMemory();
    i = (i + 1) & kMask;
  }
  set_allocation_counter(state, before, allocations());

  const mopred::Linkage& lk = f.file.linkage;
  std::vector<double> endpoint_errors;
  double seg = 0.0, reconstruction = 0.0;
  int successes = 0;
  for (std::size_t k = 0; k < kPostureCount; ++k) {
    mopred::Positions x = f.body_postures[k];
    mopred::Positions nan = mopred::Positions::Constant(3, x.cols(),
                                                        std::numeric_limits<double>::quiet_NaN());
    for (int m : lk.input_markers()) nan.col(m) = x.col(m);
    mopred::decode_body(f.body_plan, f.body_lengths, f.body_params[k], nan, ws);
    const std::vector<double> len = mopred::measure_link_lengths(lk, nan);
    double worst = 0.0;
    for (std::size_t l = 0; l < len.size(); ++l)
      worst = std::max(worst, std::abs(len[l] - f.body_lengths_m[l]));
    const auto acc = mopred::bench::chain_accuracy(
        nan, f.main_chain.markers, f.main_lengths_m, f.targets[k]);
    endpoint_errors.push_back(acc.endpoint_error_m);
    seg = std::max(seg, worst);
    reconstruction = std::max(reconstruction, mopred::bench::max_marker_distance(nan, x));
    successes += acc.endpoint_error_m < kSuccessTolerance_m ? 1 : 0;
  }
  set_accuracy_counters(state, endpoint_errors, seg, successes);
  state.counters["posture_err_max_m"] = reconstruction;
}
BENCHMARK(BM_decode_body);

void BM_encode_main_chain(benchmark::State& state) {
  const Fixture& f = fixture();
  mopred::ChainWorkspace ws(f.main_plan);
  Eigen::VectorXd params(f.main_plan.param_count());
  std::size_t i = 0;
  const std::uint64_t before = allocations();
  for (auto _ : state) {
    mopred::encode_chain(f.main_plan, f.main_postures[i], params, ws);
    benchmark::DoNotOptimize(params.data());
    benchmark::ClobberMemory();
    i = (i + 1) & kMask;
  }
  set_allocation_counter(state, before, allocations());
}
BENCHMARK(BM_encode_main_chain);

// ---- peer: Orocos KDL, Levenberg-Marquardt position IK --------------------------------------
#if defined(MOPRED_HAVE_KDL)

/// The main chain as a KDL chain: per link a ball joint (RotZ, RotY, RotX with zero-length
/// segments between) followed by the link, whose vector is the reference posture's. At q = 0 the
/// chain is in the reference posture, base at the left ball of foot, so the reference posture's
/// joint angles are all zero.
struct KdlPeer {
  KDL::Chain chain;
  std::vector<KDL::JntArray> starts;  ///< reference angles (0) perturbed by +-kStartNoiseRad
  std::vector<KDL::Frame> goals;      ///< the fixture's targets, relative to the base
  KDL::Vector base;

  static constexpr double kStartNoiseRad = 0.05;

  explicit KdlPeer(const Fixture& f) {
    const auto& m = f.main_chain.markers;
    const mopred::Vec3 b = f.reference.col(m.front());
    base = KDL::Vector(b.x(), b.y(), b.z());
    for (std::size_t i = 0; i + 1 < m.size(); ++i) {
      const mopred::Vec3 v = f.reference.col(m[i + 1]) - f.reference.col(m[i]);
      chain.addSegment(KDL::Segment(KDL::Joint(KDL::Joint::RotZ), KDL::Frame::Identity()));
      chain.addSegment(KDL::Segment(KDL::Joint(KDL::Joint::RotY), KDL::Frame::Identity()));
      chain.addSegment(KDL::Segment(KDL::Joint(KDL::Joint::RotX), KDL::Frame(KDL::Vector(v.x(), v.y(), v.z()))));
    }
    std::mt19937_64 rng(mopred::bench::kSeed + 1);
    std::uniform_real_distribution<double> noise(-kStartNoiseRad, kStartNoiseRad);
    for (std::size_t k = 0; k < kPostureCount; ++k) {
      KDL::JntArray q(chain.getNrOfJoints());
      for (unsigned j = 0; j < q.rows(); ++j) q(j) = noise(rng);
      starts.push_back(q);
      const mopred::Vec3& t = f.targets[k];
      goals.emplace_back(KDL::Vector(t.x(), t.y(), t.z()) - base);
    }
  }
};

/// Position-only weights: orientation is ignored.
Eigen::Matrix<double, 6, 1> position_weights() {
  Eigen::Matrix<double, 6, 1> l;
  l << 1.0, 1.0, 1.0, 0.0, 0.0, 0.0;
  return l;
}

void BM_kdl_lma_main_chain(benchmark::State& state) {
  const Fixture& f = fixture();
  const KdlPeer peer(f);
  // KDL's default settings: eps 1e-5, maxiter 500, eps_joints 1e-15.
  KDL::ChainIkSolverPos_LMA solver(peer.chain, position_weights());
  KDL::JntArray q(peer.chain.getNrOfJoints());
  std::size_t i = 0;
  const std::uint64_t before = allocations();
  for (auto _ : state) {
    int rc = solver.CartToJnt(peer.starts[i], peer.goals[i], q);
    benchmark::DoNotOptimize(rc);
    benchmark::DoNotOptimize(q.data.data());
    benchmark::ClobberMemory();
    i = (i + 1) & kMask;
  }
  set_allocation_counter(state, before, allocations());

  KDL::ChainFkSolverPos_recursive fk(peer.chain);
  std::vector<double> endpoint_errors;
  int successes = 0, converged = 0;
  double iterations = 0.0;
  for (std::size_t k = 0; k < kPostureCount; ++k) {
    const int rc = solver.CartToJnt(peer.starts[k], peer.goals[k], q);
    iterations += solver.lastNrOfIter;
    KDL::Frame tip;
    fk.JntToCart(q, tip);
    const double err = (tip.p - peer.goals[k].p).Norm();
    endpoint_errors.push_back(err);
    converged += rc == KDL::SolverI::E_NOERROR ? 1 : 0;
    successes += rc >= 0 && err < kSuccessTolerance_m ? 1 : 0;
  }
  // Segment lengths are rigid in KDL's chain: exact by construction (0), the error is all at the end.
  set_accuracy_counters(state, endpoint_errors, 0.0, successes);
  state.counters["converged_rate"] = static_cast<double>(converged) / kPostureCount;
  state.counters["iterations_mean"] = iterations / kPostureCount;
}
BENCHMARK(BM_kdl_lma_main_chain);

#endif  // MOPRED_HAVE_KDL

/// The counters above are only meaningful if the interposers see allocations at all.
bool allocation_counting_works() {
  const std::uint64_t before = allocations();
  auto* p = new int(1);
  benchmark::DoNotOptimize(p);
  delete p;
  Eigen::VectorXd v = Eigen::VectorXd::Ones(100);
  benchmark::DoNotOptimize(v.data());
  const std::uint64_t delta = allocations() - before;
#if defined(__GLIBC__)
  return delta >= 2;  // operator new and Eigen's malloc
#else
  return delta >= 1;  // operator new only
#endif
}

}  // namespace

int main(int argc, char** argv) {
  if (!allocation_counting_works()) {
    std::fprintf(stderr, "chain_bench: allocation counting does not work on this platform\n");
    return 1;
  }
  const Fixture& f = fixture();
  benchmark::AddCustomContext("linkage", mopred::bench::kLinkagePath);
  benchmark::AddCustomContext("problems", std::to_string(kPostureCount) +
      " perturbed postures, links rotated by <= " +
      std::to_string(mopred::bench::kMaxLinkRotationRad) + " rad; grip offset median " +
      std::to_string(f.target_offset_m.median) + " m, max " +
      std::to_string(f.target_offset_m.max) + " m");
#if defined(MOPRED_HAVE_KDL)
  benchmark::AddCustomContext("kdl_lma", "L=(1,1,1,0,0,0) eps=1e-5 maxiter=500 eps_joints=1e-15 (defaults)");
#endif
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
