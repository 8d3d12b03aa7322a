#include "mopred/chain/feasible_range.hpp"

#include <cmath>

namespace mopred {

Interval sum_range(HalfChain p, HalfChain d, double m_pd) noexcept {
  const double mp = p.total_m, md = d.total_m, rp = p.min_reach_m, rd = d.min_reach_m;
  const double D = m_pd;
  // s increases with both l_p and l_d. The upper corner (m_p, m_d) is feasible unless the band
  // |l_p - l_d| <= D cuts it off; then the maximum sits where the band meets the longer half's
  // full extension of the shorter one.
  Interval out;
  if (md - mp > D) out.hi = 1.0 + (mp + D) / md;        // l_p = m_p, l_d = m_p + D
  else if (mp - md > D) out.hi = (md + D) / mp + 1.0;   // l_d = m_d, l_p = m_d + D
  else out.hi = 2.0;
  // The lower corner (r_p, r_d) is the minimum unless it violates l_p + l_d >= D (then the
  // minimum lies on the line l_p + l_d = D, at the end the lengths favour) or the band.
  if (rp + rd < D) {
    // On l_p + l_d = D: s = D/m_d + l_p (1/m_p - 1/m_d), l_p in [max(r_p, D - m_d), min(m_p, D - r_d)].
    const double lo_lp = std::max(rp, D - md), hi_lp = std::min(mp, D - rd);
    const double lp = mp > md ? hi_lp : lo_lp;
    out.lo = lp / mp + (D - lp) / md;
  } else if (rd - rp > D) {
    out.lo = (rd - D) / mp + rd / md;  // l_d = r_d, l_p = r_d - D
  } else if (rp - rd > D) {
    out.lo = rp / mp + (rp - D) / md;  // l_p = r_p, l_d = r_p - D
  } else {
    out.lo = rp / mp + rd / md;
  }
  return out;
}

Interval difference_range(double s, HalfChain p, HalfChain d, double m_pd) noexcept {
  const double mp = p.total_m, md = d.total_m;
  const double ap = p.min_reach_m / mp, ad = d.min_reach_m / md;
  const double D = m_pd;
  // With p_p = (s - d)/2 and p_d = (s + d)/2 every constraint is linear in d.
  double lo = std::max(s - 2.0, 2.0 * ad - s);            // p_p <= 1, p_d >= r_d/m_d
  double hi = std::min(s - 2.0 * ap, 2.0 - s);            // p_p >= r_p/m_p, p_d <= 1
  lo = std::max(lo, (s * (mp - md) - 2.0 * D) / (mp + md));  // l_p - l_d <= D
  hi = std::min(hi, (2.0 * D - s * (md - mp)) / (mp + md));  // l_d - l_p <= D
  // l_p + l_d >= D: d (m_d - m_p)/2 >= D - s (m_p + m_d)/2. When m_p == m_d it bounds s only.
  const double diff = md - mp;
  if (std::abs(diff) > 1e-12 * (mp + md)) {
    const double bound = (2.0 * D - s * (mp + md)) / diff;
    if (diff > 0) lo = std::max(lo, bound);
    else hi = std::min(hi, bound);
  }
  return {lo, hi};
}

Interval one_sided_range(double l_fixed, HalfChain var, double m_pd) noexcept {
  return {std::max(var.min_reach_m, std::abs(m_pd - l_fixed)), std::min(var.total_m, l_fixed + m_pd)};
}

double to_unit(double x, Interval r) noexcept {
  const double w = r.hi - r.lo;
  const double scale = std::max({std::abs(r.lo), std::abs(r.hi), 1e-300});
  if (!(w > 1e-13 * scale)) return 0.5;
  return std::clamp((x - r.lo) / w, 0.0, 1.0);
}

double from_unit(double q, Interval r) noexcept {
  q = std::clamp(q, 0.0, 1.0);
  if (!(r.hi > r.lo)) return 0.5 * (r.lo + r.hi);
  return r.lo + q * (r.hi - r.lo);
}

}  // namespace mopred
