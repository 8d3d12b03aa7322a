#include "mopred/predict/combine.hpp"

#include <algorithm>
#include <cmath>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#include <immintrin.h>
#endif
#include <limits>
#include <numeric>
#include <vector>

namespace mopred {
namespace {

void check_weights(std::span<const double> weights, std::size_t n) {
  if (n == 0) throw ParameterError("combine: no values");
  if (weights.size() != n)
    throw ParameterError("combine: " + std::to_string(weights.size()) + " weights for " + std::to_string(n) + " values");
  double sum = 0.0;
  for (double w : weights) {
    if (!(std::isfinite(w) && w >= 0.0)) throw ParameterError("combine: a weight is not finite and >= 0");
    sum += w;
  }
  if (!(sum > 0.0)) throw ParameterError("combine: the weights sum to 0");
}

// Weighted median with a reusable buffer (no checks): insertion sort of (value, weight) pairs,
// fast for the few neighbours a prediction combines.
double median_of(const double* v, std::span<const double> w, std::vector<std::pair<double, double>>& buf, double total) {
  const std::size_t n = w.size();
  buf.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    std::pair<double, double> x{v[i], w[i]};
    std::size_t j = i;
    for (; j > 0 && buf[j - 1].first > x.first; --j) buf[j] = buf[j - 1];
    buf[j] = x;
  }
  double cum = 0.0;
  const double half = 0.5 * total;
  for (std::size_t i = 0; i < n; ++i) {
    cum += buf[i].second;
    if (std::abs(cum - half) <= 1e-12 * total) {
      // Exactly half: the mean of this value and the next one with positive weight.
      for (std::size_t j = i + 1; j < n; ++j)
        if (buf[j].second > 0.0) return 0.5 * (buf[i].first + buf[j].first);
      return buf[i].first;
    }
    if (cum > half) return buf[i].first;
  }
  return buf[n - 1].first;
}

// The weighted median of each of `count` columns, value i of column t at v[i][t], n <= kFastN
// values with weights > 0: the same result as median_of per column, computed without sorting.
// The cumulative weight an element has in the stable value order is its weight plus the weights
// of the values below it and of the equal values before it; the median is the element with the
// smallest such sum that reaches half the total (within the tolerance of median_of), or, at
// exactly half, the mean of it and the next element in that order. O(n^2) per column in
// branch-free loops over blocks of columns that the compiler vectorises: several times faster
// than sorting each column's few values (docs/performance.md, prediction speed).
constexpr std::size_t kFastN = 16;
constexpr std::size_t kBlock = 64;
constexpr double kInf = std::numeric_limits<double>::infinity();

// One column from its values x and cumulative weights c (see above).
inline double pick(const double* x, const double* c, std::size_t n, double half, double tol) {
  double best_cum = kInf, best = 0.0, next_cum = kInf, next = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const bool take = (c[i] >= half - tol) & (c[i] < best_cum);
    best_cum = take ? c[i] : best_cum;
    best = take ? x[i] : best;
  }
  for (std::size_t i = 0; i < n; ++i) {
    const bool take = (c[i] > best_cum) & (c[i] < next_cum);
    next_cum = take ? c[i] : next_cum;
    next = take ? x[i] : next;
  }
  return ((std::abs(best_cum - half) <= tol) & (next_cum < kInf)) ? 0.5 * (best + next) : best;
}

// N values per column, N known at compile time. Scalar form (any machine), and the tail.
template <std::size_t N>
void median_columns_scalar(const double* const* v, const double* w, double half, double tol, std::size_t from,
                           std::size_t count, double* out) {
  for (std::size_t t = from; t < count; ++t) {
    double x[N], c[N];
    for (std::size_t i = 0; i < N; ++i) x[i] = v[i][t];
    for (std::size_t i = 0; i < N; ++i) {
      double a = w[i];
      for (std::size_t j = 0; j < N; ++j)
        if (j != i && (j < i ? x[j] <= x[i] : x[j] < x[i])) a += w[j];
      c[i] = a;
    }
    out[t] = pick(x, c, N, half, tol);
  }
}

#if defined(__SSE2__)
// Two columns at a time in SSE2 (every x86-64): compares give lane masks, selects are bitwise, so
// no branch depends on the data.
inline __m128d select(__m128d mask, __m128d a, __m128d b) {
  return _mm_or_pd(_mm_and_pd(mask, a), _mm_andnot_pd(mask, b));
}

template <std::size_t N>
void median_columns_n(const double* const* v, const double* w, double half, double tol, std::size_t count,
                      double* out) {
  const __m128d lower = _mm_set1_pd(half - tol), vhalf = _mm_set1_pd(half), vtol = _mm_set1_pd(tol);
  const __m128d inf = _mm_set1_pd(kInf), zero = _mm_setzero_pd(), sign = _mm_set1_pd(-0.0), mid = _mm_set1_pd(0.5);
  __m128d weight[N];
  for (std::size_t i = 0; i < N; ++i) weight[i] = _mm_set1_pd(w[i]);
  std::size_t t = 0;
  for (; t + 2 <= count; t += 2) {
    __m128d x[N], c[N];
    for (std::size_t i = 0; i < N; ++i) x[i] = _mm_loadu_pd(v[i] + t);
    for (std::size_t i = 0; i < N; ++i) {
      __m128d a = weight[i];
      for (std::size_t j = 0; j < N; ++j) {
        if (j == i) continue;
        const __m128d below = j < i ? _mm_cmple_pd(x[j], x[i]) : _mm_cmplt_pd(x[j], x[i]);
        a = _mm_add_pd(a, _mm_and_pd(below, weight[j]));
      }
      c[i] = a;
    }
    __m128d best_cum = inf, best = zero, next_cum = inf, next = zero;
    for (std::size_t i = 0; i < N; ++i) {
      const __m128d take = _mm_and_pd(_mm_cmpge_pd(c[i], lower), _mm_cmplt_pd(c[i], best_cum));
      best_cum = select(take, c[i], best_cum);
      best = select(take, x[i], best);
    }
    for (std::size_t i = 0; i < N; ++i) {
      const __m128d take = _mm_and_pd(_mm_cmpgt_pd(c[i], best_cum), _mm_cmplt_pd(c[i], next_cum));
      next_cum = select(take, c[i], next_cum);
      next = select(take, x[i], next);
    }
    const __m128d abs_dev = _mm_andnot_pd(sign, _mm_sub_pd(best_cum, vhalf));
    const __m128d at_half = _mm_and_pd(_mm_cmple_pd(abs_dev, vtol), _mm_cmplt_pd(next_cum, inf));
    _mm_storeu_pd(out + t, select(at_half, _mm_mul_pd(mid, _mm_add_pd(best, next)), best));
  }
  median_columns_scalar<N>(v, w, half, tol, t, count, out);
}
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#define MOPRED_MEDIAN_AVX2 1
// The same four columns at a time with AVX2, chosen at run time where the processor has it
// (the library itself is built for plain x86-64). Identical results: the same comparisons, sums
// in the same order, the same selection.
template <std::size_t N>
__attribute__((target("avx2"))) void median_columns_avx2(const double* const* v, const double* w, double half,
                                                         double tol, std::size_t count, double* out) {
  const __m256d lower = _mm256_set1_pd(half - tol), vhalf = _mm256_set1_pd(half), vtol = _mm256_set1_pd(tol);
  const __m256d inf = _mm256_set1_pd(kInf), zero = _mm256_setzero_pd(), sign = _mm256_set1_pd(-0.0);
  const __m256d mid = _mm256_set1_pd(0.5);
  __m256d weight[N];
  for (std::size_t i = 0; i < N; ++i) weight[i] = _mm256_set1_pd(w[i]);
  std::size_t t = 0;
  for (; t + 4 <= count; t += 4) {
    __m256d x[N], c[N];
    for (std::size_t i = 0; i < N; ++i) x[i] = _mm256_loadu_pd(v[i] + t);
    for (std::size_t i = 0; i < N; ++i) {
      __m256d a = weight[i];
      for (std::size_t j = 0; j < N; ++j) {
        if (j == i) continue;
        const __m256d below = j < i ? _mm256_cmp_pd(x[j], x[i], _CMP_LE_OQ) : _mm256_cmp_pd(x[j], x[i], _CMP_LT_OQ);
        a = _mm256_add_pd(a, _mm256_and_pd(below, weight[j]));
      }
      c[i] = a;
    }
    __m256d best_cum = inf, best = zero, next_cum = inf, next = zero;
    for (std::size_t i = 0; i < N; ++i) {
      const __m256d take =
          _mm256_and_pd(_mm256_cmp_pd(c[i], lower, _CMP_GE_OQ), _mm256_cmp_pd(c[i], best_cum, _CMP_LT_OQ));
      best_cum = _mm256_blendv_pd(best_cum, c[i], take);
      best = _mm256_blendv_pd(best, x[i], take);
    }
    for (std::size_t i = 0; i < N; ++i) {
      const __m256d take =
          _mm256_and_pd(_mm256_cmp_pd(c[i], best_cum, _CMP_GT_OQ), _mm256_cmp_pd(c[i], next_cum, _CMP_LT_OQ));
      next_cum = _mm256_blendv_pd(next_cum, c[i], take);
      next = _mm256_blendv_pd(next, x[i], take);
    }
    const __m256d abs_dev = _mm256_andnot_pd(sign, _mm256_sub_pd(best_cum, vhalf));
    const __m256d at_half =
        _mm256_and_pd(_mm256_cmp_pd(abs_dev, vtol, _CMP_LE_OQ), _mm256_cmp_pd(next_cum, inf, _CMP_LT_OQ));
    _mm256_storeu_pd(out + t, _mm256_blendv_pd(best, _mm256_mul_pd(mid, _mm256_add_pd(best, next)), at_half));
  }
  median_columns_scalar<N>(v, w, half, tol, t, count, out);
}

bool has_avx2() {
  static const bool yes = __builtin_cpu_supports("avx2");
  return yes;
}
#endif
#else
template <std::size_t N>
void median_columns_n(const double* const* v, const double* w, double half, double tol, std::size_t count,
                      double* out) {
  median_columns_scalar<N>(v, w, half, tol, 0, count, out);
}
#endif

// Any n <= kFastN, in blocks of columns.
void median_columns_any(const double* const* v, const double* w, std::size_t n, double half, double tol,
                        std::size_t count, double* out) {
  alignas(64) double cum[kFastN][kBlock];
  for (std::size_t t0 = 0; t0 < count; t0 += kBlock) {
    const std::size_t len = std::min(kBlock, count - t0);
    for (std::size_t i = 0; i < n; ++i) {
      const double* vi = v[i] + t0;
      double* ci = cum[i];
      for (std::size_t t = 0; t < len; ++t) ci[t] = w[i];
      for (std::size_t j = 0; j < n; ++j) {
        if (j == i) continue;
        const double* vj = v[j] + t0;
        const double wj = w[j];
        if (j < i)
          for (std::size_t t = 0; t < len; ++t) ci[t] += vj[t] <= vi[t] ? wj : 0.0;
        else
          for (std::size_t t = 0; t < len; ++t) ci[t] += vj[t] < vi[t] ? wj : 0.0;
      }
    }
    double x[kFastN], c[kFastN];
    for (std::size_t t = 0; t < len; ++t) {
      for (std::size_t i = 0; i < n; ++i) {
        x[i] = v[i][t0 + t];
        c[i] = cum[i][t];
      }
      out[t0 + t] = pick(x, c, n, half, tol);
    }
  }
}

void median_columns(const double* const* v, std::span<const double> w, double total, std::size_t count, double* out) {
  const double half = 0.5 * total, tol = 1e-12 * total;
#if defined(MOPRED_MEDIAN_AVX2)
  if (has_avx2()) switch (w.size()) {
      case 2: return median_columns_avx2<2>(v, w.data(), half, tol, count, out);
      case 3: return median_columns_avx2<3>(v, w.data(), half, tol, count, out);
      case 4: return median_columns_avx2<4>(v, w.data(), half, tol, count, out);
      case 5: return median_columns_avx2<5>(v, w.data(), half, tol, count, out);
      case 6: return median_columns_avx2<6>(v, w.data(), half, tol, count, out);
      case 7: return median_columns_avx2<7>(v, w.data(), half, tol, count, out);
      case 8: return median_columns_avx2<8>(v, w.data(), half, tol, count, out);
      default: break;
    }
#endif
  switch (w.size()) {
    case 2: return median_columns_n<2>(v, w.data(), half, tol, count, out);
    case 3: return median_columns_n<3>(v, w.data(), half, tol, count, out);
    case 4: return median_columns_n<4>(v, w.data(), half, tol, count, out);
    case 5: return median_columns_n<5>(v, w.data(), half, tol, count, out);
    case 6: return median_columns_n<6>(v, w.data(), half, tol, count, out);
    case 7: return median_columns_n<7>(v, w.data(), half, tol, count, out);
    case 8: return median_columns_n<8>(v, w.data(), half, tol, count, out);
    default: return median_columns_any(v, w.data(), w.size(), half, tol, count, out);
  }
}

}  // namespace

double weighted_median(std::span<const double> values, std::span<const double> weights) {
  check_weights(weights, values.size());
  for (double v : values)
    if (!std::isfinite(v)) throw ParameterError("weighted median: a value is not finite");
  std::vector<std::pair<double, double>> buf;
  return median_of(values.data(), weights, buf, std::accumulate(weights.begin(), weights.end(), 0.0));
}

Descriptor combine_descriptors(std::span<const Descriptor* const> ds, std::span<const double> weights, Average average) {
  check_weights(weights, ds.size());
  const Descriptor& first = *ds[0];
  for (std::size_t i = 1; i < ds.size(); ++i) {
    const Descriptor& d = *ds[i];
    const std::string which = "combine: descriptor " + std::to_string(i) + " ";
    if (d.linkage_id != first.linkage_id || d.linkage_version != first.linkage_version)
      throw ParameterError(which + "is of linkage " + d.linkage_id + " v" + std::to_string(d.linkage_version) +
                           ", the first of " + first.linkage_id + " v" + std::to_string(first.linkage_version));
    if (d.coefficients.rows() != first.coefficients.rows() || d.coefficients.cols() != first.coefficients.cols())
      throw ParameterError(which + "has " + std::to_string(d.coefficients.rows()) + " x " +
                           std::to_string(d.coefficients.cols()) + " coefficients, the first " +
                           std::to_string(first.coefficients.rows()) + " x " + std::to_string(first.coefficients.cols()));
    if (d.radial != first.radial || d.normals != first.normals)
      throw ParameterError(which + "has another curve coding than the first");
    if (d.link_lengths_m.size() != first.link_lengths_m.size() || d.anchors.size() != first.anchors.size())
      throw ParameterError(which + "has another number of links or anchors than the first");
  }
  const std::size_t n = ds.size();
  const double total = std::accumulate(weights.begin(), weights.end(), 0.0);
  std::vector<double> buf(n);
  std::vector<std::pair<double, double>> order;
  // Combines the value that `get(descriptor)` reads.
  auto combine = [&](auto get) {
    for (std::size_t i = 0; i < n; ++i) buf[i] = get(*ds[i]);
    if (average == Average::WeightedMedian) return median_of(buf.data(), weights, order, total);
    double s = 0.0;
    for (std::size_t i = 0; i < n; ++i) s += weights[i] * buf[i];
    return s / total;
  };
  Descriptor out;
  out.linkage_id = first.linkage_id;
  out.linkage_version = first.linkage_version;
  out.radial = first.radial;
  out.normals = first.normals;
  out.coefficients.resize(first.coefficients.rows(), first.coefficients.cols());
  const bool positive = std::all_of(weights.begin(), weights.end(), [](double w) { return w > 0.0; });
  if (average == Average::WeightedMedian && n <= kFastN && positive) {
    // The bulk of a descriptor, all coefficients at once (contiguous, column-major).
    const double* columns[kFastN];
    for (std::size_t i = 0; i < n; ++i) columns[i] = ds[i]->coefficients.data();
    median_columns(columns, weights, total, static_cast<std::size_t>(out.coefficients.size()), out.coefficients.data());
  } else {
    for (Eigen::Index c = 0; c < out.coefficients.cols(); ++c)
      for (Eigen::Index r = 0; r < out.coefficients.rows(); ++r)
        out.coefficients(r, c) = combine([&](const Descriptor& d) { return d.coefficients(r, c); });
  }
  for (std::size_t l = 0; l < first.link_lengths_m.size(); ++l)
    out.link_lengths_m.push_back(combine([&](const Descriptor& d) { return d.link_lengths_m[l]; }));
  out.anchors.resize(first.anchors.size());
  for (std::size_t a = 0; a < first.anchors.size(); ++a)
    for (int k = 0; k < 3; ++k) out.anchors[a](k) = combine([&](const Descriptor& d) { return d.anchors[a](k); });
  for (int k = 0; k < 3; ++k) {
    out.start(k) = combine([&](const Descriptor& d) { return d.start(k); });
    out.target(k) = combine([&](const Descriptor& d) { return d.target(k); });
  }
  out.duration_s = combine([](const Descriptor& d) { return d.duration_s; });
  out.rate_hz = 0.0;
  for (const Descriptor* d : ds) out.rate_hz = std::max(out.rate_hz, d->rate_hz);
  out.frame_count = std::max(2, static_cast<int>(std::lround(out.duration_s * out.rate_hz)) + 1);
  return out;
}

}  // namespace mopred
