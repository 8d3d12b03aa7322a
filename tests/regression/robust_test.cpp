// Tests of robust M-estimation (mopred/regression/robust.hpp): agreement with MASS::rlm (Huber,
// bisquare, non-default tuning and iteration limits) on data with gross outliers, properties
// (huge k is least squares; scale and regression equivariance), bad input.
#include "mopred/regression/robust.hpp"

#include <random>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include "generated_data.hpp"
#include "mopred/regression/ols.hpp"
#include "r_harness.hpp"

namespace mopred::regression {
namespace {

using ::testing::HasSubstr;

constexpr const char* kFormula = "x1 + x2 + f";

// Fits every column in C++ and with rlm(Y[, k] ~ kFormula, data, <r_args>), compares.
void compare_with_rlm(const RobustOptions& options, const std::string& r_args, const std::string& label) {
  const testing::GeneratedData g = testing::generate(80, 3, 23, 0.08);
  const DesignMatrix d = design_matrix(kFormula, g.table);
  const RobustFit fit = fit_robust(d, g.y, options);
  testing::RSession r;
  r.write_csv("d.csv", g.columns);
  r.write_matrix("y.csv", g.y, "y");
  const testing::RResult res = r.run(R"(
suppressPackageStartupMessages(library(MASS))
d <- read.csv(scratch("d.csv")); Y <- as.matrix(read.csv(scratch("y.csv")))
for (k in seq_len(ncol(Y))) {
  d$yk <- Y[, k]
  fit <- rlm(yk ~ )" + std::string(kFormula) + ", data = d, " + r_args + R"()
  out(paste0("coef", k), coef(fit)); out(paste0("w", k), fit$w); out(paste0("s", k), fit$s)
  out(paste0("iter", k), length(fit$conv)); out(paste0("converged", k), as.numeric(fit$converged))
  out(paste0("conv", k), fit$conv)
}
)");
  double coef = 0, w = 0, s = 0, conv = 0;
  for (Eigen::Index k = 0; k < g.y.cols(); ++k) {
    const std::string n = std::to_string(k + 1);
    const auto kk = static_cast<std::size_t>(k);
    coef = std::max(coef, testing::column_relative_error(fit.coefficients.col(k), res.matrix("coef" + n)));
    w = std::max(w, (fit.weights.col(k) - res.matrix("w" + n)).cwiseAbs().maxCoeff());
    s = std::max(s, std::fabs(fit.scale(k) - res.scalar("s" + n)) / res.scalar("s" + n));
    EXPECT_EQ(fit.iterations[kk], static_cast<int>(res.scalar("iter" + n))) << "column " << n;
    EXPECT_EQ(fit.converged[kk], res.scalar("converged" + n) == 1.0) << "column " << n;
    const Eigen::Map<const Eigen::VectorXd> ours(fit.convergence[kk].data(),
                                                 static_cast<Eigen::Index>(fit.convergence[kk].size()));
    conv = std::max(conv, testing::elementwise_relative_error(ours, res.matrix("conv" + n)));
  }
  testing::expect_agreement(coef, 1e-6, label + ": coefficients (normwise per response)");
  testing::expect_agreement(w, 1e-6, label + ": weights (absolute)");
  testing::expect_agreement(s, 1e-6, label + ": scale (relative)");
  testing::expect_agreement(conv, 1e-6, label + ": convergence criteria $conv (relative)");
}

TEST(regression_robust, AgreesWithRlmHuber) {
  compare_with_rlm({}, "psi = psi.huber", "rlm huber k = 1.345");
}

TEST(regression_robust, AgreesWithRlmBisquare) {
  RobustOptions o;
  o.psi = RobustPsi::Bisquare;
  compare_with_rlm(o, "psi = psi.bisquare", "rlm bisquare c = 4.685");
}

TEST(regression_robust, AgreesWithRlmOnNonConvergenceAndOtherTuning) {
  RobustOptions o;
  o.tuning = 2.0;
  o.max_iterations = 2;
  o.tolerance = 1e-9;
  compare_with_rlm(o, "psi = psi.huber, k = 2, maxit = 2, acc = 1e-9", "rlm huber k = 2, maxit = 2");
  const testing::GeneratedData g = testing::generate(80, 3, 23, 0.08);
  const RobustFit fit = fit_robust(design_matrix(kFormula, g.table), g.y, o);
  EXPECT_FALSE(fit.all_converged());  // two iterations do not reach 1e-9
}

// A random problem with outliers and its design, from a seed.
struct Problem {
  Eigen::MatrixXd x, y;
};
Problem random_problem(unsigned seed) {
  const testing::GeneratedData g = testing::generate(30 + static_cast<int>(seed % 50), 2, seed, 0.1);
  return {design_matrix(kFormula, g.table).x, g.y};
}

RC_GTEST_PROP(regression_robust, HugeTuningIsLeastSquares, (unsigned seed)) {
  const Problem p = random_problem(seed);
  RobustOptions o;
  o.tuning = 1e9;
  const RobustFit r = fit_robust(p.x, p.y, o);
  const OlsFit ls = fit_ols(p.x, p.y);
  RC_ASSERT(testing::column_relative_error(r.coefficients, ls.coefficients) <= 1e-12);
  RC_ASSERT(r.weights.minCoeff() == 1.0);
  RC_ASSERT(r.all_converged());
}

RC_GTEST_PROP(regression_robust, ScaleAndRegressionEquivariant, (unsigned seed, bool bisquare)) {
  const Problem p = random_problem(seed);
  RobustOptions o;
  o.psi = bisquare ? RobustPsi::Bisquare : RobustPsi::Huber;
  std::mt19937 rng(seed);
  std::normal_distribution<double> z(0.0, 1.0);
  Eigen::MatrixXd g(p.x.cols(), p.y.cols());
  for (Eigen::Index i = 0; i < g.size(); ++i) g(i) = z(rng);
  const double c = 0.01 + std::fabs(10.0 * z(rng));
  // Bisquare weights can reject so many motions of a random problem that the rest no longer
  // determine the coefficients: fit_robust refuses that (as rlm returns NA; BadInput checks the
  // message). Such a problem says nothing about equivariance, so it is discarded, not failed.
  RobustFit f0;
  try {
    f0 = fit_robust(p.x, p.y, o);
  } catch (const ParameterError& e) {
    RC_PRE(std::string(e.what()).find("do not determine") == std::string::npos);
    throw;
  }
  const RobustFit f1 = fit_robust(p.x, c * p.y + p.x * g, o);
  RC_ASSERT(testing::column_relative_error(f1.coefficients, c * f0.coefficients + g) <= 1e-8);
  RC_ASSERT((f1.weights - f0.weights).cwiseAbs().maxCoeff() <= 1e-8);
  RC_ASSERT(testing::elementwise_relative_error(f1.scale, c * f0.scale) <= 1e-8);
}

std::string robust_error(const Eigen::MatrixXd& x, const Eigen::MatrixXd& y, const RobustOptions& o) {
  try {
    (void)fit_robust(x, y, o);
  } catch (const ParameterError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(regression_robust, BadInput) {
  const Problem p = random_problem(3);
  RobustOptions o;
  o.tuning = -1.0;
  EXPECT_THAT(robust_error(p.x, p.y, o), HasSubstr("the tuning constant must be finite and > 0, got -1"));
  o = {};
  o.max_iterations = 0;
  EXPECT_THAT(robust_error(p.x, p.y, o), HasSubstr("max_iterations must be >= 1, got 0"));
  o = {};
  o.tolerance = NAN;
  EXPECT_THAT(robust_error(p.x, p.y, o), HasSubstr("the tolerance must be finite and > 0"));
  Eigen::MatrixXd singular(p.x.rows(), p.x.cols() + 1);
  singular << p.x, p.x.col(1) - p.x.col(2);
  EXPECT_THAT(robust_error(singular, p.y, {}), HasSubstr("robust fit: the design is rank deficient"));
  EXPECT_THAT(robust_error(p.x.topRows(4), p.y.topRows(4), {}), HasSubstr("only 4 motions"));

  // A column that only two motions use, both gross outliers in opposite directions: the bisquare
  // gives both weight 0 and the weighted rows no longer determine its coefficient.
  const int n = 20;
  Eigen::MatrixXd x = Eigen::MatrixXd::Zero(n, 2);
  x.col(0).setOnes();
  x(0, 1) = x(1, 1) = 1.0;
  Eigen::VectorXd y(n);
  for (int i = 0; i < n; ++i) y(i) = 0.01 * std::sin(3.0 * i);
  y(0) = 100.0;
  y(1) = -100.0;
  RobustOptions b;
  b.psi = RobustPsi::Bisquare;
  EXPECT_THAT(robust_error(x, y, b), HasSubstr("response column 1: only 18 motions keep a nonzero weight"));
  // Huber weights never vanish: the same data fits.
  EXPECT_NO_THROW((void)fit_robust(x, y, {}));
}

}  // namespace
}  // namespace mopred::regression
