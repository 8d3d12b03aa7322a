#pragma once
// Random chains, postures and parameters for property tests (seeded, reproducible).
#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>
#include <vector>

#include "mopred/chain/chain_plan.hpp"

namespace mopred::testing {

struct Rng {
  std::mt19937_64 gen;
  explicit Rng(std::uint64_t seed) : gen(seed) {}
  double uniform(double a, double b) { return std::uniform_real_distribution<double>(a, b)(gen); }
  int integer(int a, int b) { return std::uniform_int_distribution<int>(a, b)(gen); }
  Vec3 unit() {
    std::normal_distribution<double> n;
    Vec3 v;
    do v = Vec3(n(gen), n(gen), n(gen));
    while (v.norm() < 1e-3);
    return v.normalized();
  }
};

/// Random link lengths in [0.05, 0.6] m; with probability 1/3 one link is made dominant so that the
/// chain (and some halves) have a positive minimum reach.
inline std::vector<double> random_lengths(Rng& r, int links) {
  std::vector<double> l(links);
  for (double& x : l) x = r.uniform(0.05, 0.6);
  if (r.integer(0, 2) == 0) l[r.integer(0, links - 1)] *= r.uniform(2.0, 6.0);
  return l;
}

/// Random precedence: a random subset of the interior markers in random order.
inline std::vector<int> random_precedence(Rng& r, int links) {
  std::vector<int> p(links - 1);
  std::iota(p.begin(), p.end(), 1);
  std::shuffle(p.begin(), p.end(), r.gen);
  p.resize(r.integer(0, links - 1));
  return p;
}

/// Random posture: a random walk with the given lengths from a random start.
inline Positions random_posture(Rng& r, const std::vector<double>& lengths) {
  Positions x(3, lengths.size() + 1);
  x.col(0) = Vec3(r.uniform(-1, 1), r.uniform(-1, 1), r.uniform(-1, 1));
  for (std::size_t i = 0; i < lengths.size(); ++i) x.col(i + 1) = x.col(i) + lengths[i] * r.unit();
  return x;
}

/// Random parameters: q in [0, 1] (sometimes exactly 0 or 1), normals any nonzero vector.
inline Eigen::VectorXd random_params(Rng& r, const ChainPlan& plan) {
  Eigen::VectorXd p(plan.param_count());
  for (int i = 0; i < plan.param_count(); ++i) {
    const ParamKind k = plan.param_kind(i);
    if (k == ParamKind::Qs || k == ParamKind::Qd || k == ParamKind::Q) {
      const int c = r.integer(0, 9);
      p[i] = c == 0 ? 0.0 : (c == 1 ? 1.0 : r.uniform(0.0, 1.0));
    } else {
      p[i] = r.uniform(-2.0, 2.0);
    }
  }
  return p;
}

/// Endpoints the chain can span: distal at a random distance in [min reach, total] (sometimes
/// exactly at either bound) in a random direction from a random proximal.
inline void random_endpoints(Rng& r, const ChainLengths& len, Positions& x) {
  const int L = static_cast<int>(len.links_m().size());
  const int c = r.integer(0, 9);
  const double lo = len.min_reach_m(), hi = len.total_m();
  const double d = c == 0 ? lo : (c == 1 ? hi : r.uniform(lo, hi));
  x.col(0) = Vec3(r.uniform(-1, 1), r.uniform(-1, 1), r.uniform(-1, 1));
  x.col(L) = x.col(0) + d * r.unit();
}

inline double max_length_error(const Positions& x, const std::vector<double>& lengths) {
  double worst = 0.0;
  for (std::size_t i = 0; i < lengths.size(); ++i)
    worst = std::max(worst, std::abs((x.col(i + 1) - x.col(i)).norm() - lengths[i]));
  return worst;
}

}  // namespace mopred::testing
