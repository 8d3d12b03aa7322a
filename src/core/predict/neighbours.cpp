#include "mopred/predict/neighbours.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace mopred {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

const char* criterion_name(Criterion c) {
  switch (c) {
    case Criterion::Target: return "target";
    case Criterion::Start: return "start";
    case Criterion::Stature: return "stature";
    case Criterion::Age: return "age";
    case Criterion::Sex: return "sex";
  }
  return "?";
}

std::string number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

// Distances of the candidates under each active criterion (missing values: +inf).
struct Problem {
  std::vector<int> candidates;               // exemplar indices
  const std::int64_t* ids = nullptr;         // per candidates[] entry's index (final tie-break)
  const int* exemplar = nullptr;             // exemplar index of a candidates[] entry (null: itself)
  std::vector<std::int64_t> own_ids;         // where ids point when no table holds them
  std::vector<std::vector<double>> dist;     // per active criterion, per candidate
  std::vector<double> weight;                // per active criterion
  std::vector<double> target_distance;       // per candidate (tie-break; squared, see below)
  const double* td = nullptr;                // the target distances: target_distance or a dist
  std::vector<std::pair<double, double>> range;  // per active criterion: smallest, largest finite value
  std::size_t criteria = 0;                  // active criteria (dist may hold spare vectors)
};

// |a - b|^2 with one fixed order of operations, used by both paths so their values (and ties) are
// the same bit for bit. Points are ranked by squared distance: the order of the distances,
// without the rounding of a square root (which can tie two different squares).
inline double squared3(double ax, double ay, double az, const Vec3& b) {
  const double dx = ax - b.x(), dy = ay - b.y(), dz = az - b.z();
  return dx * dx + dy * dy + dz * dz;
}
inline double squared3(const Vec3& a, const Vec3& b) { return squared3(a.x(), a.y(), a.z(), b); }

void check_query(std::size_t size, const NeighbourQuery& q, const SimilarityScheme& scheme, int k,
                 std::span<const std::uint8_t> allowed) {
  scheme.validate();
  if (k < 1) throw ParameterError("neighbours: k must be >= 1, got " + std::to_string(k));
  if (!allowed.empty() && allowed.size() != size)
    throw ParameterError("neighbours: the candidate mask has " + std::to_string(allowed.size()) + " entries for " +
                         std::to_string(size) + " exemplars");
  if (q.target && !q.target->allFinite()) throw ParameterError("neighbours: the target is not finite");
  if (q.start && !q.start->allFinite()) throw ParameterError("neighbours: the start is not finite");
  if (q.stature_m && !(std::isfinite(*q.stature_m) && *q.stature_m > 0.0))
    throw ParameterError("neighbours: the stature must be finite and > 0, got " + number(*q.stature_m));
  if (q.age && !std::isfinite(*q.age)) throw ParameterError("neighbours: the age is not finite");
}

[[noreturn, gnu::noinline, gnu::cold]] void bad_index(int i) {
  throw ParameterError("neighbours: candidate index " + std::to_string(i) + " out of range");
}
inline void check_index(int i, std::size_t size) {
  if (i < 0 || i >= static_cast<int>(size)) bad_index(i);
}

// The reference's problem, read from the exemplar records.
Problem make_problem(std::span<const Exemplar> ex, const NeighbourQuery& q, const SimilarityScheme& scheme, int k,
                     std::span<const std::uint8_t> allowed, std::span<const int> among) {
  check_query(ex.size(), q, scheme, k, allowed);
  Problem p;
  auto consider = [&](int i) {
    if (!allowed.empty() && allowed[i] == 0) return;
    if (q.task && ex[i].task != *q.task) return;
    p.candidates.push_back(i);
  };
  if (among.empty()) {
    for (int i = 0; i < static_cast<int>(ex.size()); ++i) consider(i);
  } else {
    for (int i : among) {
      check_index(i, ex.size());
      consider(i);
    }
  }
  const std::size_t n = p.candidates.size();
  p.target_distance.resize(n);
  for (std::size_t j = 0; j < n; ++j) {
    const Exemplar& e = ex[p.candidates[j]];
    p.target_distance[j] = q.target ? squared3(e.target, *q.target) : 0.0;
  }
  for (const Exemplar& e : ex) p.own_ids.push_back(e.trial_id);
  p.ids = p.own_ids.data();
  p.td = p.target_distance.data();
  for (const WeightedCriterion& wc : scheme.criteria) {
    std::vector<double> d(n);
    switch (wc.criterion) {
      case Criterion::Target:
        if (!q.target) continue;
        d = p.target_distance;
        break;
      case Criterion::Start:
        if (!q.start) continue;
        for (std::size_t j = 0; j < n; ++j) d[j] = squared3(ex[p.candidates[j]].start, *q.start);
        break;
      case Criterion::Stature:
        if (!q.stature_m) continue;
        for (std::size_t j = 0; j < n; ++j) {
          const auto& s = ex[p.candidates[j]].stature_m;
          d[j] = s ? std::abs(*s - *q.stature_m) : kInf;
        }
        break;
      case Criterion::Age:
        if (!q.age) continue;
        for (std::size_t j = 0; j < n; ++j) {
          const auto& a = ex[p.candidates[j]].age;
          d[j] = a ? std::abs(*a - *q.age) : kInf;
        }
        break;
      case Criterion::Sex:
        if (!q.sex) continue;
        for (std::size_t j = 0; j < n; ++j) {
          const auto& s = ex[p.candidates[j]].sex;
          d[j] = s ? (*s == *q.sex ? 0.0 : 1.0) : kInf;
        }
        break;
    }
    p.dist.push_back(std::move(d));
    p.weight.push_back(wc.weight);
  }
  p.criteria = p.dist.size();
  return p;
}

// Average ranks (1-based, ties averaged) of the values at positions `idx` (all values <= the
// largest of them must be among them for the ranks to be those of the whole set).
void average_ranks(const std::vector<double>& d, std::vector<int>& idx, std::vector<double>& rank_out) {
  thread_local std::vector<std::pair<double, int>> pairs;
  pairs.clear();
  for (int i : idx) pairs.emplace_back(d[i], i);
  std::sort(pairs.begin(), pairs.end());
  std::size_t i = 0;
  while (i < pairs.size()) {
    std::size_t j = i + 1;
    while (j < pairs.size() && pairs[j].first == pairs[i].first) ++j;
    const double r = 0.5 * static_cast<double>(i + 1 + j);  // average of ranks i+1 .. j
    for (std::size_t t = i; t < j; ++t) rank_out[pairs[t].second] = r;
    i = j;
  }
}

// The smallest and largest finite value (+inf, -inf when none). Not inlined: across the calls in
// bucket_ranks the compiler kept the running minimum in memory, a store-to-load chain per value.
[[gnu::noinline]] std::pair<double, double> finite_range(const double* d, std::size_t n) {
  double lo = kInf, hi = -kInf;
  for (std::size_t j = 0; j < n; ++j) {
    const double v = d[j];
    lo = v < lo ? v : lo;
    hi = v > hi && v < kInf ? v : hi;
  }
  return {lo, hi};
}

// Buckets over [lo, hi] of the finite values (nb of them) and one more for +inf. The bucket index
// is monotone in the value, so a lower bucket holds only smaller values.
struct Buckets {
  double lo = 0.0, scale = 0.0;
  std::size_t nb = 1;
  Buckets(const double* d, std::size_t n, std::size_t buckets) : Buckets(finite_range(d, n), buckets) {}
  Buckets(std::pair<double, double> finite, std::size_t buckets) : nb(std::max<std::size_t>(buckets, 1)) {
    const auto [l, h] = finite;
    lo = l;
    scale = h > l ? static_cast<double>(nb) / (h - l) : 0.0;
    if (!std::isfinite(scale)) scale = 0.0;
  }
  [[nodiscard]] std::size_t of(double v) const {
    return v == kInf ? nb : std::min(nb - 1, static_cast<std::size_t>((v - lo) * scale));
  }
};

// The ranks of all n values by a bucket sort: n buckets, each sorted exactly, so the order, and
// with it every rank, is exactly the sorted order's: expected O(n) for any spread of values,
// O(n log n) at worst (everything in a few buckets).
void bucket_ranks(const std::vector<double>& d, std::vector<double>& rank_out) {
  thread_local std::vector<int> start, order, bucket;
  const std::size_t n = d.size();
  const Buckets bk(d.data(), n, n);
  start.assign(bk.nb + 2, 0);
  bucket.resize(n);
  for (std::size_t j = 0; j < n; ++j) {
    const std::size_t b = bk.of(d[j]);
    bucket[j] = static_cast<int>(b);
    ++start[b + 1];
  }
  for (std::size_t b = 1; b < start.size(); ++b) start[b] += start[b - 1];
  order.resize(n);
  {
    thread_local std::vector<int> fill;
    fill.assign(start.begin(), start.end() - 1);
    for (std::size_t j = 0; j < n; ++j) order[static_cast<std::size_t>(fill[bucket[j]]++)] = static_cast<int>(j);
  }
  const auto less = [&d](int a, int b) { return d[a] < d[b]; };
  for (std::size_t b = 0; b + 1 < start.size(); ++b) {
    const auto first = order.begin() + start[b], last = order.begin() + start[b + 1];
    const auto size = last - first;
    if (size < 2) continue;
    if (size <= 16) {
      for (auto it = first + 1; it != last; ++it)
        for (auto jt = it; jt != first && less(*jt, *(jt - 1)); --jt) std::iter_swap(jt, jt - 1);
    } else {
      std::sort(first, last, less);
    }
  }
  std::size_t i = 0;
  while (i < n) {
    std::size_t j = i + 1;
    while (j < n && d[order[j]] == d[order[i]]) ++j;
    const double r = 0.5 * static_cast<double>(i + 1 + j);  // average of ranks i+1 .. j
    for (std::size_t t = i; t < j; ++t) rank_out[order[t]] = r;
    i = j;
  }
}

// The kk best of `pool` (candidate positions with their scores) as neighbours.
std::vector<Neighbour> finish(const Problem& p, std::vector<int>& pool, const std::vector<double>& score,
                              const SimilarityScheme& scheme, int k) {
  auto better = [&](int a, int b) {
    if (score[a] != score[b]) return score[a] < score[b];
    if (p.td[a] != p.td[b]) return p.td[a] < p.td[b];
    return p.ids[p.candidates[a]] < p.ids[p.candidates[b]];
  };
  const std::size_t kk = std::min<std::size_t>(static_cast<std::size_t>(k), pool.size());
  std::partial_sort(pool.begin(), pool.begin() + static_cast<std::ptrdiff_t>(kk), pool.end(), better);
  std::vector<Neighbour> out;
  out.reserve(kk);
  for (std::size_t r = 0; r < kk; ++r) {
    const int j = pool[r];
    Neighbour nb;
    nb.index = p.exemplar ? p.exemplar[p.candidates[j]] : p.candidates[j];
    nb.trial_id = p.ids[p.candidates[j]];
    nb.rank = static_cast<int>(r) + 1;
    nb.score = score[j];
    nb.weight = scheme.weights == NeighbourWeights::Triangular ? static_cast<double>(kk - r) : 1.0;
    nb.target_distance_m = std::sqrt(p.td[j]);
    out.push_back(nb);
  }
  return out;
}

// Every candidate ranked under every criterion: by sorting (`sorted`, the reference) or by bucket
// sort (the same ranks exactly).
std::vector<Neighbour> full(const Problem& p, const SimilarityScheme& scheme, int k, bool sorted) {
  const std::size_t n = p.candidates.size();
  thread_local std::vector<double> score, rank;
  thread_local std::vector<int> idx, pool;
  score.assign(n, 0.0);
  rank.resize(n);
  for (std::size_t c = 0; c < p.criteria; ++c) {
    if (sorted) {
      idx.resize(n);
      std::iota(idx.begin(), idx.end(), 0);
      average_ranks(p.dist[c], idx, rank);
    } else {
      bucket_ranks(p.dist[c], rank);
    }
    for (std::size_t j = 0; j < n; ++j) score[j] += p.weight[c] * rank[j];
  }
  pool.resize(n);
  std::iota(pool.begin(), pool.end(), 0);
  return finish(p, pool, score, scheme, k);
}

// The fast selection (see the header): rank bounds from bucket counts, exact ranks only for the
// candidates the bounds cannot rule out; the full bucket-sort ranking when they rule out too few.
std::vector<Neighbour> bounded(const Problem& p, const SimilarityScheme& scheme, int k) {
  const std::size_t n = p.candidates.size(), nc = p.criteria;
  if (n == 0) return {};
  const std::size_t kk = std::min<std::size_t>(static_cast<std::size_t>(k), n);
  // Two candidates per bucket on average: the bounds are then within a few ranks of the truth,
  // which near the k-th best score (where candidates are sparse) lets very few through.
  const std::size_t nb = std::max<std::size_t>(1, n / 2);
  thread_local std::vector<std::vector<int>> bucket, below, count, mixed;  // mixed: holds different values
  thread_local std::vector<std::vector<double>> lo_rank, hi_rank;         // per bucket: rank bounds x weight
  thread_local std::vector<double> first, lb;
  if (bucket.size() < nc) {
    bucket.resize(nc);
    below.resize(nc);
    count.resize(nc);
    mixed.resize(nc);
    lo_rank.resize(nc);
    hi_rank.resize(nc);
  }
  lb.resize(n);
  first.resize(nb + 1);
  const int last = static_cast<int>(nb) - 1;
  const double last_d = static_cast<double>(last);
  for (std::size_t c = 0; c < nc; ++c) {
    // Raw pointers: the stores below must not make the compiler reload the vectors' members.
    const double* d = p.dist[c].data();
    const Buckets bk = p.range.size() == nc ? Buckets(p.range[c], nb) : Buckets(d, n, nb);
    bucket[c].resize(n);
    count[c].assign(nb + 1, 0);
    mixed[c].assign(nb + 1, 0);
    below[c].resize(nb + 1);
    int* b = bucket[c].data();
    int* cnt = count[c].data();
    int* mix = mixed[c].data();
    int* bel = below[c].data();
    double* fst = first.data();
    const double lo = bk.lo, scale = bk.scale;
    // Bucket indices (a loop the compiler vectorises), then the counts and, per bucket, whether
    // it holds more than one value.
    for (std::size_t j = 0; j < n; ++j) {
      const double v = d[j];
      const double f = (v - lo) * scale;  // >= 0 for finite v; inf or NaN for v = inf
      const double g = v == kInf ? last_d + 1.0 : (f < last_d ? f : last_d);
      b[j] = static_cast<int>(g);
    }
    for (std::size_t j = 0; j < n; ++j) {
      const double v = d[j];
      const int x = b[j];
      fst[x] = cnt[x] == 0 ? v : fst[x];
      mix[x] |= v != fst[x] ? 1 : 0;
      ++cnt[x];
    }
    // A candidate in bucket x has rank (ties averaged) in [below + 1, below + count]; exactly
    // below + (count + 1) / 2 when the bucket holds one value only (ties cost nothing).
    const double w = p.weight[c];
    lo_rank[c].resize(nb + 1);
    hi_rank[c].resize(nb + 1);
    double* lor = lo_rank[c].data();
    double* hir = hi_rank[c].data();
    int sum = 0;
    for (std::size_t x = 0; x <= nb; ++x) {
      bel[x] = sum;
      const double exact = w * (0.5 * static_cast<double>(sum + 1 + sum + cnt[x]));
      lor[x] = mix[x] ? w * static_cast<double>(sum + 1) : exact;
      hir[x] = mix[x] ? w * static_cast<double>(sum + cnt[x]) : exact;
      sum += cnt[x];
    }
  }
  // Every candidate's score bounds, and tau: the kk-th smallest upper bound. kk candidates score
  // at most tau, so a candidate whose lower bound exceeds it cannot be among the kk best.
  thread_local std::vector<double> top;
  top.assign(kk, kInf);
  const int* bk[5] = {};  // at most five criteria: validate() refuses a repeated one
  const double *lr[5] = {}, *hr[5] = {};
  for (std::size_t c = 0; c < nc; ++c) {
    bk[c] = bucket[c].data();
    lr[c] = lo_rank[c].data();
    hr[c] = hi_rank[c].data();
  }
  double* l = lb.data();
  for (std::size_t j = 0; j < n; ++j) {
    double lo_sum = 0.0, v = 0.0;
    for (std::size_t c = 0; c < nc; ++c) {
      const int x = bk[c][j];
      lo_sum += lr[c][x];
      v += hr[c][x];
    }
    l[j] = lo_sum;
    if (v >= top[kk - 1]) continue;
    std::size_t t = kk - 1;
    for (; t > 0 && top[t - 1] > v; --t) top[t] = top[t - 1];
    top[t] = v;
  }
  const double tau = top[kk - 1];
  const double limit = tau + 1e-9 * std::max(1.0, tau);  // rounding of the sums: never cut a tie
  thread_local std::vector<int> surv;
  surv.clear();
  for (std::size_t j = 0; j < n; ++j)
    if (lb[j] <= limit) surv.push_back(static_cast<int>(j));
  const std::size_t ns = surv.size();
  // Exact ranks of the survivors by counting the members of their buckets, when that is cheap.
  thread_local std::vector<int> head, next, less, equal;
  std::size_t work = 0;
  if (ns <= 4 * kk + 64) {
    for (std::size_t c = 0; c < nc && work <= 4 * n; ++c)
      for (int j : surv) {
        const auto x = static_cast<std::size_t>(bucket[c][static_cast<std::size_t>(j)]);
        if (mixed[c][x]) work += static_cast<std::size_t>(count[c][x]);
      }
  }
  if (ns > 4 * kk + 64 || work > 4 * n) return full(p, scheme, k, /*sorted=*/false);
  thread_local std::vector<double> score;
  score.assign(n, 0.0);
  next.resize(ns);
  less.resize(ns);
  equal.resize(ns);
  for (std::size_t c = 0; c < nc; ++c) {
    const double* d = p.dist[c].data();
    const std::vector<int>& b = bucket[c];
    const std::vector<int>& cnt = count[c];
    const std::vector<int>& bel = below[c];
    const std::vector<int>& mix = mixed[c];
    if (head.size() < nb + 1) head.resize(nb + 1, -1);
    bool any_shared = false;
    for (std::size_t s = 0; s < ns; ++s) {
      const auto x = static_cast<std::size_t>(b[surv[s]]);
      less[s] = 0;
      equal[s] = 0;
      next[s] = -1;
      if (mix[x]) {
        next[s] = head[x];
        head[x] = static_cast<int>(s);
        any_shared = true;
      } else {
        equal[s] = cnt[x];  // the bucket holds this value only
      }
    }
    if (any_shared) {
      for (std::size_t j = 0; j < n; ++j) {
        for (int s = head[static_cast<std::size_t>(b[j])]; s >= 0; s = next[s]) {
          const double v = d[surv[s]];
          less[s] += d[j] < v ? 1 : 0;
          equal[s] += d[j] == v ? 1 : 0;
        }
      }
      for (std::size_t s = 0; s < ns; ++s) head[static_cast<std::size_t>(b[surv[s]])] = -1;
    }
    const double w = p.weight[c];
    for (std::size_t s = 0; s < ns; ++s) {
      const int j = surv[s];
      const int lower = bel[static_cast<std::size_t>(b[j])] + less[s];
      // Ranks lower + 1 .. lower + equal, averaged (the same expression as the full ranking's).
      const double r = 0.5 * static_cast<double>(lower + 1 + lower + equal[s]);
      score[static_cast<std::size_t>(j)] += w * r;
    }
  }
  return finish(p, surv, score, scheme, k);
}

}  // namespace

void SimilarityScheme::validate() const {
  if (criteria.empty()) throw ParameterError("similarity scheme: no criteria");
  for (std::size_t i = 0; i < criteria.size(); ++i) {
    if (!(std::isfinite(criteria[i].weight) && criteria[i].weight > 0.0))
      throw ParameterError(std::string("similarity scheme: the weight of '") + criterion_name(criteria[i].criterion) +
                           "' must be finite and > 0, got " + number(criteria[i].weight));
    for (std::size_t j = 0; j < i; ++j)
      if (criteria[j].criterion == criteria[i].criterion)
        throw ParameterError(std::string("similarity scheme: criterion '") + criterion_name(criteria[i].criterion) +
                             "' listed twice");
  }
}

std::string SimilarityScheme::name() const {
  std::string s;
  for (const auto& c : criteria) {
    if (!s.empty()) s += "+";
    s += criterion_name(c.criterion);
    if (c.weight != 1.0) s += "*" + number(c.weight);
  }
  return s + (weights == NeighbourWeights::Triangular ? "/triangular" : "/equal");
}

SimilarityScheme SimilarityScheme::parse(const std::string& text) {
  SimilarityScheme s;
  s.criteria.clear();
  std::string body = text, weights = "triangular";
  if (auto slash = text.find('/'); slash != std::string::npos) {
    body = text.substr(0, slash);
    weights = text.substr(slash + 1);
  }
  if (weights == "triangular") s.weights = NeighbourWeights::Triangular;
  else if (weights == "equal") s.weights = NeighbourWeights::Equal;
  else throw ParameterError("similarity scheme '" + text + "': unknown weights '" + weights + "' (triangular or equal)");
  std::size_t pos = 0;
  while (pos <= body.size()) {
    const std::size_t plus = std::min(body.find('+', pos), body.size());
    std::string tok = body.substr(pos, plus - pos);
    double w = 1.0;
    if (auto star = tok.find('*'); star != std::string::npos) {
      const std::string ws = tok.substr(star + 1);
      char* end = nullptr;
      w = std::strtod(ws.c_str(), &end);
      if (ws.empty() || end != ws.c_str() + ws.size())
        throw ParameterError("similarity scheme '" + text + "': bad weight '" + ws + "'");
      tok = tok.substr(0, star);
    }
    bool found = false;
    for (Criterion c : {Criterion::Target, Criterion::Start, Criterion::Stature, Criterion::Age, Criterion::Sex})
      if (tok == criterion_name(c)) {
        s.criteria.push_back({c, w});
        found = true;
      }
    if (!found)
      throw ParameterError("similarity scheme '" + text + "': unknown criterion '" + tok +
                           "' (target, start, stature, age, sex)");
    pos = plus + 1;
  }
  s.validate();
  return s;
}

NeighbourTable::NeighbourTable(std::span<const Exemplar> exemplars) { fill(exemplars, {}, false); }

NeighbourTable::NeighbourTable(std::span<const Exemplar> exemplars, std::span<const int> rows) {
  for (int i : rows) check_index(i, exemplars.size());
  fill(exemplars, rows, true);
}

void NeighbourTable::fill(std::span<const Exemplar> exemplars, std::span<const int> rows, bool subset) {
  exemplar_count_ = exemplars.size();
  subset_ = subset;
  index_.assign(rows.begin(), rows.end());
  const std::size_t n = subset ? rows.size() : exemplars.size();
  for (auto* v : {&tx_, &ty_, &tz_, &sx_, &sy_, &sz_, &stature_, &age_}) v->reserve(n);
  trial_id_.reserve(n);
  sex_.reserve(n);
  task_.reserve(n);
  auto code = [](std::vector<std::string>& names, const std::string& name) {
    const auto it = std::find(names.begin(), names.end(), name);
    if (it != names.end()) return static_cast<int>(it - names.begin());
    names.push_back(name);
    return static_cast<int>(names.size()) - 1;
  };
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  for (std::size_t r = 0; r < n; ++r) {
    const Exemplar& e = exemplars[subset ? static_cast<std::size_t>(rows[r]) : r];
    trial_id_.push_back(e.trial_id);
    tx_.push_back(e.target.x());
    ty_.push_back(e.target.y());
    tz_.push_back(e.target.z());
    sx_.push_back(e.start.x());
    sy_.push_back(e.start.y());
    sz_.push_back(e.start.z());
    stature_.push_back(e.stature_m.value_or(kNaN));
    age_.push_back(e.age.value_or(kNaN));
    sex_.push_back(e.sex ? code(sex_names_, *e.sex) : -1);
    task_.push_back(code(task_names_, e.task));
  }
}

// The fast path's problem, read from the table's arrays into per-thread scratch (no allocation
// once the scratch has grown).
struct NeighbourTableAccess {
  static const Problem& problem(const NeighbourTable& t, const NeighbourQuery& q, const SimilarityScheme& scheme,
                                int k, std::span<const std::uint8_t> allowed, std::span<const int> among) {
    check_query(t.exemplar_count_, q, scheme, k, allowed);
    if (t.subset_ && !among.empty())
      throw ParameterError("neighbours: a candidate list cannot be given with a table of some exemplars");
    thread_local Problem p;
    p.candidates.clear();
    p.exemplar = t.subset_ ? t.index_.data() : nullptr;
    int task = -2;  // -2: any task; -1: a task no exemplar has
    if (q.task) {
      const auto it = std::find(t.task_names_.begin(), t.task_names_.end(), *q.task);
      task = it == t.task_names_.end() ? -1 : static_cast<int>(it - t.task_names_.begin());
    }
    auto consider = [&](int i) {  // i: a row
      const int e = p.exemplar ? p.exemplar[i] : i;
      if (!allowed.empty() && allowed[static_cast<std::size_t>(e)] == 0) return;
      if (task != -2 && t.task_[static_cast<std::size_t>(i)] != task) return;
      p.candidates.push_back(i);
    };
    if (among.empty()) {
      if (allowed.empty() && task == -2) {
        p.candidates.resize(t.size());
        std::iota(p.candidates.begin(), p.candidates.end(), 0);
      } else {
        for (int i = 0; i < static_cast<int>(t.size()); ++i) consider(i);
      }
    } else if (allowed.empty() && task == -2) {
      for (int i : among) check_index(i, t.size());
      p.candidates.assign(among.begin(), among.end());
    } else {
      for (int i : among) {
        check_index(i, t.size());
        consider(i);
      }
    }
    const std::size_t n = p.candidates.size();
    const int* cand = p.candidates.data();
    const bool all_rows = n == t.size();  // then candidate j is row j: contiguous reads
    p.ids = t.trial_id_.data();
    // Each criterion's values with their finite range (the buckets' span), in one pass.
    auto point_distances = [&](const std::vector<double>& x, const std::vector<double>& y,
                               const std::vector<double>& z, const Vec3& to, std::vector<double>& d) {
      d.resize(n);
      double* out = d.data();
      double lo = kInf, hi = -kInf;
      const double* px = x.data();
      const double* py = y.data();
      const double* pz = z.data();
      auto one = [&](std::size_t j, std::size_t i) {
        const double v = squared3(px[i], py[i], pz[i], to);
        out[j] = v;
        lo = v < lo ? v : lo;
        hi = v > hi && v < kInf ? v : hi;
      };
      if (all_rows)
        for (std::size_t j = 0; j < n; ++j) one(j, j);
      else
        for (std::size_t j = 0; j < n; ++j) one(j, static_cast<std::size_t>(cand[j]));
      return std::pair{lo, hi};
    };
    auto scalar_distances = [&](const std::vector<double>& v, double to, std::vector<double>& d) {
      d.resize(n);
      double* out = d.data();
      double lo = kInf, hi = -kInf;
      for (std::size_t j = 0; j < n; ++j) {
        const double x = v[static_cast<std::size_t>(cand[j])];
        const double e = std::isnan(x) ? kInf : std::abs(x - to);
        out[j] = e;
        lo = e < lo ? e : lo;
        hi = e > hi && e < kInf ? e : hi;
      }
      return std::pair{lo, hi};
    };
    int target_criterion = -1;
    int sex = -2;
    if (q.sex) {
      const auto it = std::find(t.sex_names_.begin(), t.sex_names_.end(), *q.sex);
      sex = it == t.sex_names_.end() ? -2 : static_cast<int>(it - t.sex_names_.begin());
    }
    p.weight.clear();
    p.range.clear();
    std::size_t c = 0;
    for (const WeightedCriterion& wc : scheme.criteria) {
      if (p.dist.size() <= c) p.dist.emplace_back();
      std::vector<double>& d = p.dist[c];
      switch (wc.criterion) {
        case Criterion::Target:
          if (!q.target) continue;
          p.range.push_back(point_distances(t.tx_, t.ty_, t.tz_, *q.target, d));
          target_criterion = static_cast<int>(c);
          break;
        case Criterion::Start:
          if (!q.start) continue;
          p.range.push_back(point_distances(t.sx_, t.sy_, t.sz_, *q.start, d));
          break;
        case Criterion::Stature:
          if (!q.stature_m) continue;
          p.range.push_back(scalar_distances(t.stature_, *q.stature_m, d));
          break;
        case Criterion::Age:
          if (!q.age) continue;
          p.range.push_back(scalar_distances(t.age_, *q.age, d));
          break;
        case Criterion::Sex:
          if (!q.sex) continue;
          d.resize(n);
          for (std::size_t j = 0; j < n; ++j) {
            const int x = t.sex_[static_cast<std::size_t>(cand[j])];
            d[j] = x < 0 ? kInf : (x == sex ? 0.0 : 1.0);
          }
          p.range.push_back(finite_range(d.data(), n));
          break;
      }
      p.weight.push_back(wc.weight);
      ++c;
    }
    p.criteria = c;
    // The target distances of the tie-break: the target criterion's, else computed (or 0).
    if (target_criterion >= 0) {
      p.td = p.dist[static_cast<std::size_t>(target_criterion)].data();
    } else {
      if (q.target) point_distances(t.tx_, t.ty_, t.tz_, *q.target, p.target_distance);
      else p.target_distance.assign(n, 0.0);
      p.td = p.target_distance.data();
    }
    return p;
  }
};

std::vector<Neighbour> select_neighbours_full(std::span<const Exemplar> exemplars, const NeighbourQuery& query,
                                              const SimilarityScheme& scheme, int k,
                                              std::span<const std::uint8_t> allowed, std::span<const int> among) {
  const Problem p = make_problem(exemplars, query, scheme, k, allowed, among);
  return full(p, scheme, k, /*sorted=*/true);
}

std::vector<Neighbour> select_neighbours(const NeighbourTable& table, const NeighbourQuery& query,
                                         const SimilarityScheme& scheme, int k, std::span<const std::uint8_t> allowed,
                                         std::span<const int> among) {
  // An earlier threshold scheme (exact ranks of the top L per criterion, doubling L until no
  // outsider could win) needed L near N/2 with three criteria; the full bucket-sort ranking of
  // every candidate, the previous fast path, is now the fallback (docs/performance.md).
  return bounded(NeighbourTableAccess::problem(table, query, scheme, k, allowed, among), scheme, k);
}

std::vector<Neighbour> select_neighbours(std::span<const Exemplar> exemplars, const NeighbourQuery& query,
                                         const SimilarityScheme& scheme, int k, std::span<const std::uint8_t> allowed,
                                         std::span<const int> among) {
  return select_neighbours(NeighbourTable(exemplars), query, scheme, k, allowed, among);
}

}  // namespace mopred
