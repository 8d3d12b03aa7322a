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
///
/// The functions are inline: they sit on the decode hot path. PivotConstants holds everything
/// that depends on the segment lengths only (reciprocals included), computed once per subject, so
/// a decode divides only by the per-frame distance m_pd.
#include <algorithm>
#include <cmath>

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

/// Length-only constants of one pivot with two multi-link halves.
struct PivotConstants {
  double mp = 1, md = 1, rp = 0, rd = 0;
  double inv_mp = 1, inv_md = 1;    ///< 1/m_p, 1/m_d
  double ap = 0, ad = 0;            ///< r_p/m_p, r_d/m_d
  double inv_sum = 0.5;             ///< 1/(m_p + m_d)
  double inv_diff = 0;              ///< 1/(m_d - m_p), 0 when m_p == m_d (to 1e-12)
  PivotConstants() = default;
  PivotConstants(HalfChain p, HalfChain d) noexcept
      : mp(p.total_m), md(d.total_m), rp(p.min_reach_m), rd(d.min_reach_m), inv_mp(1.0 / mp),
        inv_md(1.0 / md), ap(rp / mp), ad(rd / md), inv_sum(1.0 / (mp + md)),
        inv_diff(std::abs(md - mp) > 1e-12 * (mp + md) ? 1.0 / (md - mp) : 0.0) {}
};

/// Range of s = p_p + p_d over the feasible set. Requires the set to be non-empty (the sub-chain
/// reaches m_pd); otherwise lo may exceed hi (callers clamp through from_unit / to_unit).
[[nodiscard]] inline Interval sum_range(const PivotConstants& c, double m_pd) noexcept {
  const double D = m_pd;
  // s increases with both l_p and l_d. The upper corner (m_p, m_d) is feasible unless the band
  // |l_p - l_d| <= D cuts it off; then the maximum sits where the band meets the longer half's
  // full extension of the shorter one.
  Interval out;
  if (c.md - c.mp > D) out.hi = 1.0 + (c.mp + D) * c.inv_md;       // l_p = m_p, l_d = m_p + D
  else if (c.mp - c.md > D) out.hi = (c.md + D) * c.inv_mp + 1.0;  // l_d = m_d, l_p = m_d + D
  else out.hi = 2.0;
  // The lower corner (r_p, r_d) is the minimum unless it violates l_p + l_d >= D (then the
  // minimum lies on the line l_p + l_d = D, at the end the lengths favour) or the band.
  if (c.rp + c.rd < D) {
    // On l_p + l_d = D: s = D/m_d + l_p (1/m_p - 1/m_d), l_p in [max(r_p, D - m_d), min(m_p, D - r_d)].
    const double lp = c.mp > c.md ? std::min(c.mp, D - c.rd) : std::max(c.rp, D - c.md);
    out.lo = lp * c.inv_mp + (D - lp) * c.inv_md;
  } else if (c.rd - c.rp > D) {
    out.lo = (c.rd - D) * c.inv_mp + c.ad;  // l_d = r_d, l_p = r_d - D
  } else if (c.rp - c.rd > D) {
    out.lo = c.ap + (c.rp - D) * c.inv_md;  // l_p = r_p, l_d = r_p - D
  } else {
    out.lo = c.ap + c.ad;
  }
  return out;
}

/// Range of d = p_d - p_p over the feasible set at a given sum s in sum_range().
[[nodiscard]] inline Interval difference_range(double s, const PivotConstants& c,
                                               double m_pd) noexcept {
  const double D = m_pd;
  // With p_p = (s - d)/2 and p_d = (s + d)/2 every constraint is linear in d.
  double lo = std::max(s - 2.0, 2.0 * c.ad - s);                 // p_p <= 1, p_d >= r_d/m_d
  double hi = std::min(s - 2.0 * c.ap, 2.0 - s);                 // p_p >= r_p/m_p, p_d <= 1
  lo = std::max(lo, (s * (c.mp - c.md) - 2.0 * D) * c.inv_sum);  // l_p - l_d <= D
  hi = std::min(hi, (2.0 * D - s * (c.md - c.mp)) * c.inv_sum);  // l_d - l_p <= D
  // l_p + l_d >= D: d (m_d - m_p)/2 >= D - s (m_p + m_d)/2. When m_p == m_d it bounds s only.
  if (c.inv_diff != 0.0) {
    const double bound = (2.0 * D - s * (c.mp + c.md)) * c.inv_diff;
    if (c.inv_diff > 0) lo = std::max(lo, bound);
    else hi = std::min(hi, bound);
  }
  return {lo, hi};
}

/// Convenience forms taking the two halves (tests, tools); decode uses the PivotConstants forms.
[[nodiscard]] inline Interval sum_range(HalfChain p, HalfChain d, double m_pd) noexcept {
  return sum_range(PivotConstants(p, d), m_pd);
}
[[nodiscard]] inline Interval difference_range(double s, HalfChain p, HalfChain d,
                                               double m_pd) noexcept {
  return difference_range(s, PivotConstants(p, d), m_pd);
}

/// Range of l_var, the length spanned by the multi-link half, when the other half is one link of
/// length l_fixed: [max(r_var, |m_pd - l_fixed|), min(m_var, l_fixed + m_pd)].
[[nodiscard]] inline Interval one_sided_range(double l_fixed, HalfChain var, double m_pd) noexcept {
  return {std::max(var.min_reach_m, std::abs(m_pd - l_fixed)), std::min(var.total_m, l_fixed + m_pd)};
}

/// Maps x in [lo, hi] to [0, 1]; 0.5 when the interval has (numerically) no width. Clamped.
[[nodiscard]] inline double to_unit(double x, Interval r) noexcept {
  const double w = r.hi - r.lo;
  const double scale = std::max({std::abs(r.lo), std::abs(r.hi), 1e-300});
  if (!(w > 1e-13 * scale)) return 0.5;
  return std::clamp((x - r.lo) / w, 0.0, 1.0);
}

/// Maps q in [0, 1] (clamped) to [lo, hi].
[[nodiscard]] inline double from_unit(double q, Interval r) noexcept {
  q = std::clamp(q, 0.0, 1.0);
  if (!(r.hi > r.lo)) return 0.5 * (r.lo + r.hi);
  return r.lo + q * (r.hi - r.lo);
}

}  // namespace mopred
