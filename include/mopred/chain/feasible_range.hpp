#pragma once
/// @file feasible_range.hpp
/// Exact feasible ranges of the stretch parameters of one pivot (see docs/stretch-pivot.md).
///
/// A pivot (the medial marker M) splits a sub-chain with fixed endpoints P (proximal) and D
/// (distal), |P - D| = m_pd, into a proximal half of total length m_p and a distal half of total
/// length m_d. A half of two or more links can span any distance in [r, m], where r, its minimum
/// reach, is max(0, 2 * longest link - m); a half of one link spans exactly its length.
/// The pivot distances l_p = |M - P| and l_d = |M - D| must satisfy
///     r_p <= l_p <= m_p,   r_d <= l_d <= m_d,   l_p + l_d >= m_pd,   |l_p - l_d| <= m_pd.
/// With stretch parameters p_p = l_p / m_p, p_d = l_d / m_d, the sum s = p_p + p_d and the
/// difference d = p_d - p_p are mapped onto [0, 1] over their exact ranges:
///     q_s = (s - s_min) / (s_max - s_min),   q_d = (d - d_min(s)) / (d_max(s) - d_min(s)).
/// These ranges include the minimum reach that the paper's appendix ignores, and d_min takes the
/// max of its lower bounds where the appendix prints a min.
#include <algorithm>

namespace mopred {

/// Closed interval [lo, hi].
struct Interval {
  double lo = 0.0;
  double hi = 0.0;
  [[nodiscard]] double width() const noexcept { return hi - lo; }
};

/// Total length and minimum reach of a half-chain.
struct HalfChain {
  double total_m = 0.0;      ///< m: sum of link lengths
  double min_reach_m = 0.0;  ///< r: max(0, 2 * longest - total) for >= 2 links, total for 1 link
};

/// Minimum reach of a chain with the given total length and longest link.
[[nodiscard]] inline double min_reach(double total_m, double longest_m) noexcept {
  return std::max(0.0, 2.0 * longest_m - total_m);
}

/// Range of s = p_p + p_d over the feasible set. Requires the set to be non-empty (the sub-chain
/// reaches m_pd); otherwise the result is the nearest sensible interval (lo may exceed hi by
/// rounding; callers clamp).
[[nodiscard]] Interval sum_range(HalfChain p, HalfChain d, double m_pd) noexcept;

/// Range of d = p_d - p_p over the feasible set at a given sum s in sum_range().
[[nodiscard]] Interval difference_range(double s, HalfChain p, HalfChain d, double m_pd) noexcept;

/// Range of l_var, the length spanned by the multi-link half, when the other half is one link of
/// length l_fixed: [max(r_var, |m_pd - l_fixed|), min(m_var, l_fixed + m_pd)].
[[nodiscard]] Interval one_sided_range(double l_fixed, HalfChain var, double m_pd) noexcept;

/// Maps x in [lo, hi] to [0, 1]; 0.5 when the interval has (numerically) no width. Clamped.
[[nodiscard]] double to_unit(double x, Interval r) noexcept;
/// Maps q in [0, 1] (clamped) to [lo, hi].
[[nodiscard]] double from_unit(double q, Interval r) noexcept;

}  // namespace mopred
