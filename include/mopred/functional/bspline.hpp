#pragma once
/// @file bspline.hpp
/// Cubic B-spline basis over normalised time and its least-squares fit (Faraway 2003, TIME
/// SCALING AND B-SPLINE REPRESENTATION; decisions in docs/functional.md).
///
/// A motion curve y(time), observed at frames equally spaced in time from `start` to
/// `start + duration`, is rescaled to t = (time - start) / duration in [0, 1] (the duration is
/// kept by the caller) and represented as y(t) = sum_j c_j psi_j(t), j = 0..m-1, with m cubic
/// B-splines on a clamped knot vector with equally spaced interior knots. The coefficients are
/// the least-squares fit over the observed frames.
///
/// Usage:
///   BSplineBasis basis(8);                 // m = 8 coefficients
///   BSplineFit fit(basis, frames);         // factorises once for this frame count
///   Eigen::MatrixXd c = fit.fit(samples);  // frames x k curves -> m x k coefficients
///   double y = basis.value(c.col(0), 0.3); // evaluate curve 0 at t = 0.3
///
/// Everything here is pure computation (no file, clock or network access). Thread safety: a
/// BSplineBasis and a BSplineFit are immutable after construction and may be shared between
/// threads; BSplineFitCache is internally locked.
#include <array>
#include <cstddef>
#include <map>
#include <memory>
#include <mutex>

#include <Eigen/Core>

#include "mopred/error.hpp"

namespace mopred {

/// Rescales a time to the normalised interval: (time_s - start_s) / duration_s.
/// The result is NOT clamped (times outside the motion map outside [0, 1]).
/// Throws ParameterError if duration_s is not finite and > 0, or a time is not finite.
[[nodiscard]] double normalised_time(double time_s, double start_s, double duration_s);

/// The normalised sample times t_i = i / (frames - 1), i = 0..frames-1 (t_0 = 0 and
/// t_{frames-1} = 1 exactly). Throws ParameterError if frames < 2.
[[nodiscard]] Eigen::VectorXd sample_times(int frames);

/// Cubic (degree 3) B-spline basis with m functions on [0, 1]: clamped knot vector
/// (0, 0, 0, 0, u_1, ..., u_{m-4}, 1, 1, 1, 1), u_j = j / (m - 3), i.e. m - 3 equal intervals.
/// Properties: every psi_j >= 0, sum_j psi_j(t) = 1, psi_0(0) = 1 and psi_{m-1}(1) = 1 (so a
/// curve takes the value of its first coefficient at t = 0 and of its last at t = 1), and every
/// cubic polynomial on [0, 1] lies in the span. Immutable.
class BSplineBasis {
 public:
  static constexpr int kDegree = 3;
  /// Smallest number of functions (one interval: the cubic Bernstein basis).
  static constexpr int kMinSize = 4;

  /// @param m  number of basis functions / coefficients per curve, m >= 4 (default 8, the
  ///           paper's choice). Throws ParameterError if m < 4 or m > 10000.
  explicit BSplineBasis(int m = 8);

  /// Number of basis functions m.
  [[nodiscard]] int size() const noexcept { return m_; }
  /// Number of knot intervals, m - 3.
  [[nodiscard]] int intervals() const noexcept { return m_ - kDegree; }
  /// The full clamped knot vector, m + 4 values in [0, 1].
  [[nodiscard]] const Eigen::VectorXd& knots() const noexcept { return knots_; }

  /// The (at most) four basis functions that can be nonzero at t: on return values[k] is
  /// psi_{first + k}(t), k = 0..3, where `first` is the returned index (0 <= first <= m - 4).
  /// t is clamped to [0, 1]; t = 1 belongs to the last interval (psi_{m-1}(1) = 1).
  /// No allocation. Throws ParameterError if t is NaN.
  int evaluate_local(double t, std::array<double, 4>& values) const;
  /// Like evaluate_local, for the first derivatives d psi_j / dt (per unit normalised time).
  /// At an interior knot the right derivative is returned (the left one at t = 1); a cubic
  /// B-spline is C2 there, so both agree.
  int evaluate_derivative_local(double t, std::array<double, 4>& values) const;

  /// All m basis values at t (clamped to [0, 1]) into `out`, which must have size m.
  /// No allocation. Throws ParameterError if out.size() != m or t is NaN.
  void evaluate(double t, Eigen::Ref<Eigen::VectorXd> out) const;
  /// All m first derivatives d psi_j / dt at t into `out` (size m). Same rules as evaluate.
  void evaluate_derivative(double t, Eigen::Ref<Eigen::VectorXd> out) const;

  /// Value of the curve with `coefficients` (size m) at t (clamped to [0, 1]). No allocation.
  /// Throws ParameterError on a wrong size or a NaN t.
  [[nodiscard]] double value(const Eigen::Ref<const Eigen::VectorXd>& coefficients, double t) const;
  /// First derivative dy/dt of that curve (per unit normalised time; divide by the duration in
  /// seconds for a rate per second). No allocation.
  [[nodiscard]] double derivative(const Eigen::Ref<const Eigen::VectorXd>& coefficients,
                                  double t) const;

  /// Design matrix at the equally spaced times t_i = i / (frames - 1): frames x m, entry (i, j)
  /// = psi_j(t_i). Throws ParameterError if frames < 2.
  [[nodiscard]] Eigen::MatrixXd design(int frames) const;
  /// Design matrix at arbitrary times (each clamped to [0, 1]): times.size() x m.
  /// Throws ParameterError if a time is NaN.
  [[nodiscard]] Eigen::MatrixXd design(const Eigen::Ref<const Eigen::VectorXd>& times) const;

  /// Samples k curves at `frames` equally spaced times: coefficients m x k -> frames x k
  /// (= design(frames) * coefficients). Throws ParameterError on a wrong row count, frames < 2
  /// or non-finite coefficients.
  [[nodiscard]] Eigen::MatrixXd sample(const Eigen::Ref<const Eigen::MatrixXd>& coefficients,
                                       int frames) const;

 private:
  int span(double t) const noexcept;  // knot interval index i, knots_[i] <= t < knots_[i+1]
  int m_;
  Eigen::VectorXd knots_;
};

/// Least-squares fit of sampled curves in a BSplineBasis, factorised once for a fixed set of
/// sample times so that fitting many curves of the same length is one matrix product each.
///
/// Numerics: the design matrix B (frames x m) is factorised by a column-pivoting Householder QR
/// (no normal equations, so the conditioning is that of B, not its square); the rank is checked
/// (relative threshold 1e-10) and the pseudo-inverse (B^T B)^-1 B^T is cached. A second
/// factorisation of the interior columns 1..m-2 serves the fit with fixed end coefficients.
/// Immutable after construction.
class BSplineFit {
 public:
  /// Fit at the equally spaced times t_i = i / (frames - 1).
  /// Throws ParameterError if frames < m, e.g. "3 frames; a fit with 8 coefficients needs at
  /// least 8".
  BSplineFit(const BSplineBasis& basis, int frames);
  /// Fit at arbitrary normalised times (each in [0, 1], any order; at least m of them).
  /// Throws ParameterError if there are fewer than m times, a time is outside [0, 1] or NaN, or
  /// the times do not determine every coefficient (rank-deficient design: too few distinct
  /// times inside the support of some basis function; the message names the rank).
  BSplineFit(const BSplineBasis& basis, const Eigen::Ref<const Eigen::VectorXd>& times);

  [[nodiscard]] const BSplineBasis& basis() const noexcept { return basis_; }
  /// Number of sample times (rows of the samples a fit accepts).
  [[nodiscard]] int frames() const noexcept { return static_cast<int>(design_.rows()); }
  /// The design matrix, frames x m.
  [[nodiscard]] const Eigen::MatrixXd& design() const noexcept { return design_; }

  /// Least-squares coefficients of k curves: samples frames x k -> m x k.
  /// Throws ParameterError if samples.rows() != frames() or a sample is NaN/inf.
  [[nodiscard]] Eigen::MatrixXd fit(const Eigen::Ref<const Eigen::MatrixXd>& samples) const;
  /// Same, writing into `coefficients` (m x k, preallocated by the caller; no allocation).
  void fit(const Eigen::Ref<const Eigen::MatrixXd>& samples,
           Eigen::Ref<Eigen::MatrixXd> coefficients) const;

  /// Least-squares fit with the end coefficients fixed: for curve j, coefficient 0 is
  /// start_values(j) and coefficient m-1 is end_values(j), so the fitted curve takes exactly
  /// these values at t = 0 and t = 1 (the clamped basis interpolates its end coefficients); the
  /// m - 2 interior coefficients minimise the squared error to the samples given those ends.
  /// samples frames x k, start_values and end_values of size k -> m x k.
  /// Throws ParameterError on wrong sizes or non-finite values.
  [[nodiscard]] Eigen::MatrixXd fit_with_ends(const Eigen::Ref<const Eigen::MatrixXd>& samples,
                                              const Eigen::Ref<const Eigen::VectorXd>& start_values,
                                              const Eigen::Ref<const Eigen::VectorXd>& end_values) const;

 private:
  void factorise();
  BSplineBasis basis_;
  Eigen::MatrixXd design_;          // frames x m
  Eigen::MatrixXd pinv_;            // m x frames
  Eigen::MatrixXd pinv_interior_;   // (m-2) x frames, pseudo-inverse of columns 1..m-2
};

/// A thread-safe cache of BSplineFit objects of one basis, keyed by frame count (equally
/// spaced times), for encoding many motions of varying length. References returned by get()
/// stay valid for the lifetime of the cache.
class BSplineFitCache {
 public:
  explicit BSplineFitCache(const BSplineBasis& basis) : basis_(basis) {}
  [[nodiscard]] const BSplineBasis& basis() const noexcept { return basis_; }
  /// The fit for `frames` equally spaced samples, built on first use.
  /// Throws ParameterError as BSplineFit(basis, frames).
  const BSplineFit& get(int frames);
  /// Number of cached frame counts.
  [[nodiscard]] std::size_t size() const;

 private:
  BSplineBasis basis_;
  mutable std::mutex mutex_;
  std::map<int, std::unique_ptr<BSplineFit>> fits_;
};

}  // namespace mopred
