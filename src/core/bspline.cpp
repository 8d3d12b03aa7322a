// Cubic B-spline basis and least-squares fit. See include/mopred/functional/bspline.hpp and
// docs/functional.md.
#include "mopred/functional/bspline.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include <Eigen/QR>

namespace mopred {
namespace {

constexpr int kP = BSplineBasis::kDegree;

void require_finite_t(double t) {
  if (std::isnan(t)) throw ParameterError("B-spline evaluation at t = NaN");
}

template <typename Derived>
void require_finite(const Eigen::MatrixBase<Derived>& m, const char* what) {
  if (m.allFinite()) return;
  for (Eigen::Index j = 0; j < m.cols(); ++j)
    for (Eigen::Index i = 0; i < m.rows(); ++i)
      if (!std::isfinite(m(i, j)))
        throw ParameterError(std::string(what) + " holds a non-finite value at (" +
                             std::to_string(i) + ", " + std::to_string(j) + ")");
}

}  // namespace

double normalised_time(double time_s, double start_s, double duration_s) {
  if (!std::isfinite(duration_s) || !(duration_s > 0.0))
    throw ParameterError("motion duration must be finite and > 0 s, got " +
                         std::to_string(duration_s));
  if (!std::isfinite(time_s) || !std::isfinite(start_s))
    throw ParameterError("time and start time must be finite");
  return (time_s - start_s) / duration_s;
}

Eigen::VectorXd sample_times(int frames) {
  if (frames < 2)
    throw ParameterError(std::to_string(frames) + " frames; normalised sample times need at least 2");
  Eigen::VectorXd t(frames);
  const double last = static_cast<double>(frames - 1);
  for (int i = 0; i < frames; ++i) t(i) = static_cast<double>(i) / last;
  t(frames - 1) = 1.0;
  return t;
}

// ---- BSplineBasis ------------------------------------------------------------------------------

BSplineBasis::BSplineBasis(int m) : m_(m) {
  if (m < kMinSize || m > 10000)
    throw ParameterError("a cubic B-spline basis needs 4..10000 coefficients, got " +
                         std::to_string(m));
  knots_.resize(m + kP + 1);
  const int n = intervals();
  for (int i = 0; i <= kP; ++i) {
    knots_(i) = 0.0;
    knots_(m + i) = 1.0;
  }
  for (int j = 1; j < n; ++j) knots_(kP + j) = static_cast<double>(j) / static_cast<double>(n);
}

int BSplineBasis::span(double t) const noexcept {
  // t already clamped to [0, 1]. Interval index i in [3, m-1] with knots_[i] <= t < knots_[i+1]
  // (t = 1 goes to the last interval, m - 1).
  const int lo = kP;
  const int hi = m_ - 1;
  int i = lo + static_cast<int>(std::floor(t * static_cast<double>(intervals())));
  i = std::clamp(i, lo, hi);
  while (i > lo && t < knots_(i)) --i;
  while (i < hi && t >= knots_(i + 1)) ++i;
  return i;
}

namespace {

// Nonzero basis functions at t in knot interval i, and their first derivatives (The NURBS Book,
// algorithms A2.2 / A2.3, degree 3). ndu's upper triangle holds basis values of degree 0..3,
// its lower triangle the knot differences; no difference is zero because interval i has
// positive length.
void local_basis(const Eigen::VectorXd& u, int i, double t, std::array<double, 4>* values,
                 std::array<double, 4>* derivs) {
  double ndu[kP + 1][kP + 1];
  double left[kP + 1];
  double right[kP + 1];
  ndu[0][0] = 1.0;
  for (int j = 1; j <= kP; ++j) {
    left[j] = t - u(i + 1 - j);
    right[j] = u(i + j) - t;
    double saved = 0.0;
    for (int r = 0; r < j; ++r) {
      ndu[j][r] = right[r + 1] + left[j - r];
      const double temp = ndu[r][j - 1] / ndu[j][r];
      ndu[r][j] = saved + right[r + 1] * temp;
      saved = left[j - r] * temp;
    }
    ndu[j][j] = saved;
  }
  if (values != nullptr)
    for (int r = 0; r <= kP; ++r) (*values)[static_cast<std::size_t>(r)] = ndu[r][kP];
  if (derivs != nullptr) {
    for (int r = 0; r <= kP; ++r) {
      const double a = r >= 1 ? ndu[r - 1][kP - 1] / ndu[kP][r - 1] : 0.0;
      const double b = r <= kP - 1 ? ndu[r][kP - 1] / ndu[kP][r] : 0.0;
      (*derivs)[static_cast<std::size_t>(r)] = static_cast<double>(kP) * (a - b);
    }
  }
}

}  // namespace

int BSplineBasis::evaluate_local(double t, std::array<double, 4>& values) const {
  require_finite_t(t);
  // The ends are set exactly: psi_0(0) = 1 and psi_{m-1}(1) = 1, all others 0.
  if (t <= 0.0) {
    values = {1.0, 0.0, 0.0, 0.0};
    return 0;
  }
  if (t >= 1.0) {
    values = {0.0, 0.0, 0.0, 1.0};
    return m_ - 4;
  }
  const int i = span(t);
  local_basis(knots_, i, t, &values, nullptr);
  return i - kP;
}

int BSplineBasis::evaluate_derivative_local(double t, std::array<double, 4>& values) const {
  require_finite_t(t);
  t = std::clamp(t, 0.0, 1.0);
  const int i = span(t);
  local_basis(knots_, i, t, nullptr, &values);
  return i - kP;
}

void BSplineBasis::evaluate(double t, Eigen::Ref<Eigen::VectorXd> out) const {
  if (out.size() != m_)
    throw ParameterError("B-spline evaluation into a vector of size " + std::to_string(out.size()) +
                         "; the basis has " + std::to_string(m_) + " functions");
  std::array<double, 4> v{};
  const int first = evaluate_local(t, v);
  out.setZero();
  for (int k = 0; k < 4; ++k) out(first + k) = v[static_cast<std::size_t>(k)];
}

void BSplineBasis::evaluate_derivative(double t, Eigen::Ref<Eigen::VectorXd> out) const {
  if (out.size() != m_)
    throw ParameterError("B-spline derivative into a vector of size " +
                         std::to_string(out.size()) + "; the basis has " + std::to_string(m_) +
                         " functions");
  std::array<double, 4> v{};
  const int first = evaluate_derivative_local(t, v);
  out.setZero();
  for (int k = 0; k < 4; ++k) out(first + k) = v[static_cast<std::size_t>(k)];
}

double BSplineBasis::value(const Eigen::Ref<const Eigen::VectorXd>& coefficients, double t) const {
  if (coefficients.size() != m_)
    throw ParameterError("a curve of " + std::to_string(coefficients.size()) +
                         " coefficients in a basis of " + std::to_string(m_));
  std::array<double, 4> v{};
  const int first = evaluate_local(t, v);
  double y = 0.0;
  for (int k = 0; k < 4; ++k) y += v[static_cast<std::size_t>(k)] * coefficients(first + k);
  return y;
}

double BSplineBasis::derivative(const Eigen::Ref<const Eigen::VectorXd>& coefficients,
                                double t) const {
  if (coefficients.size() != m_)
    throw ParameterError("a curve of " + std::to_string(coefficients.size()) +
                         " coefficients in a basis of " + std::to_string(m_));
  std::array<double, 4> v{};
  const int first = evaluate_derivative_local(t, v);
  double y = 0.0;
  for (int k = 0; k < 4; ++k) y += v[static_cast<std::size_t>(k)] * coefficients(first + k);
  return y;
}

Eigen::MatrixXd BSplineBasis::design(int frames) const { return design(sample_times(frames)); }

Eigen::MatrixXd BSplineBasis::design(const Eigen::Ref<const Eigen::VectorXd>& times) const {
  Eigen::MatrixXd b = Eigen::MatrixXd::Zero(times.size(), m_);
  std::array<double, 4> v{};
  for (Eigen::Index i = 0; i < times.size(); ++i) {
    const int first = evaluate_local(times(i), v);
    for (int k = 0; k < 4; ++k) b(i, first + k) = v[static_cast<std::size_t>(k)];
  }
  return b;
}

Eigen::MatrixXd BSplineBasis::sample(const Eigen::Ref<const Eigen::MatrixXd>& coefficients,
                                     int frames) const {
  if (coefficients.rows() != m_)
    throw ParameterError("coefficients with " + std::to_string(coefficients.rows()) +
                         " rows in a basis of " + std::to_string(m_));
  require_finite(coefficients, "B-spline coefficients");
  return design(frames) * coefficients;
}

// ---- BSplineFit ----------------------------------------------------------------------------------

BSplineFit::BSplineFit(const BSplineBasis& basis, int frames) : basis_(basis) {
  const int m = basis.size();
  if (frames < m)
    throw ParameterError(std::to_string(frames) + " frames; a fit with " + std::to_string(m) +
                         " coefficients needs at least " + std::to_string(m));
  design_ = basis_.design(frames);
  factorise();
}

BSplineFit::BSplineFit(const BSplineBasis& basis, const Eigen::Ref<const Eigen::VectorXd>& times)
    : basis_(basis) {
  const int m = basis.size();
  if (times.size() < m)
    throw ParameterError(std::to_string(times.size()) + " frames; a fit with " +
                         std::to_string(m) + " coefficients needs at least " + std::to_string(m));
  for (Eigen::Index i = 0; i < times.size(); ++i)
    if (!(times(i) >= 0.0 && times(i) <= 1.0))
      throw ParameterError("sample time " + std::to_string(i) + " is " +
                           std::to_string(times(i)) + ", outside [0, 1]");
  design_ = basis_.design(times);
  factorise();
}

namespace {

// Pseudo-inverse of a full-column-rank matrix a (rows x n): (a^T a)^-1 a^T = P R^-1 Q1^T from a
// column-pivoting QR a P = Q R. Throws ParameterError when the rank is below n.
Eigen::MatrixXd pseudo_inverse(const Eigen::MatrixXd& a, const char* what) {
  Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(a.rows(), a.cols());
  qr.setThreshold(1e-10);
  qr.compute(a);
  const Eigen::Index n = a.cols();
  if (qr.rank() < n)
    throw ParameterError(std::string(what) + ": the sample times determine only " +
                         std::to_string(qr.rank()) + " of " + std::to_string(n) +
                         " coefficients (too few distinct times under some basis function)");
  const Eigen::MatrixXd q1 = qr.householderQ() * Eigen::MatrixXd::Identity(a.rows(), n);
  const Eigen::MatrixXd x =
      qr.matrixR().topLeftCorner(n, n).triangularView<Eigen::Upper>().solve(q1.transpose());
  Eigen::MatrixXd result = qr.colsPermutation() * x;
  if (!result.allFinite())  // cannot happen after the rank check; guards the "no NaN" promise
    throw ParameterError(std::string(what) + ": the least-squares factorisation is not finite");
  return result;
}

}  // namespace

void BSplineFit::factorise() {
  const int m = basis_.size();
  pinv_ = pseudo_inverse(design_, "B-spline fit");
  pinv_interior_ = pseudo_inverse(design_.middleCols(1, m - 2), "B-spline fit with fixed ends");
}

Eigen::MatrixXd BSplineFit::fit(const Eigen::Ref<const Eigen::MatrixXd>& samples) const {
  Eigen::MatrixXd c(basis_.size(), samples.cols());
  fit(samples, c);
  return c;
}

void BSplineFit::fit(const Eigen::Ref<const Eigen::MatrixXd>& samples,
                     Eigen::Ref<Eigen::MatrixXd> coefficients) const {
  if (samples.rows() != frames())
    throw ParameterError("samples have " + std::to_string(samples.rows()) +
                         " frames; this fit was built for " + std::to_string(frames()));
  if (coefficients.rows() != basis_.size() || coefficients.cols() != samples.cols())
    throw ParameterError("coefficient matrix is " + std::to_string(coefficients.rows()) + " x " +
                         std::to_string(coefficients.cols()) + "; expected " +
                         std::to_string(basis_.size()) + " x " + std::to_string(samples.cols()));
  require_finite(samples, "samples");
  coefficients.noalias() = pinv_ * samples;
}

Eigen::MatrixXd BSplineFit::fit_with_ends(const Eigen::Ref<const Eigen::MatrixXd>& samples,
                                          const Eigen::Ref<const Eigen::VectorXd>& start_values,
                                          const Eigen::Ref<const Eigen::VectorXd>& end_values) const {
  const int m = basis_.size();
  if (samples.rows() != frames())
    throw ParameterError("samples have " + std::to_string(samples.rows()) +
                         " frames; this fit was built for " + std::to_string(frames()));
  if (start_values.size() != samples.cols() || end_values.size() != samples.cols())
    throw ParameterError("fit with fixed ends: " + std::to_string(samples.cols()) +
                         " curves but " + std::to_string(start_values.size()) +
                         " start and " + std::to_string(end_values.size()) + " end values");
  require_finite(samples, "samples");
  require_finite(start_values, "start values");
  require_finite(end_values, "end values");
  const Eigen::MatrixXd rhs = samples - design_.col(0) * start_values.transpose() -
                              design_.col(m - 1) * end_values.transpose();
  Eigen::MatrixXd c(m, samples.cols());
  c.row(0) = start_values.transpose();
  c.middleRows(1, m - 2).noalias() = pinv_interior_ * rhs;
  c.row(m - 1) = end_values.transpose();
  return c;
}

// ---- BSplineFitCache -------------------------------------------------------------------------------

const BSplineFit& BSplineFitCache::get(int frames) {
  const std::lock_guard<std::mutex> lock(mutex_);
  auto it = fits_.find(frames);
  if (it == fits_.end()) it = fits_.emplace(frames, std::make_unique<BSplineFit>(basis_, frames)).first;
  return *it->second;
}

std::size_t BSplineFitCache::size() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  return fits_.size();
}

}  // namespace mopred
