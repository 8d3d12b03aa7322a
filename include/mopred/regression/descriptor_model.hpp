#pragma once
/// @file descriptor_model.hpp
/// The functional regression of whole motion descriptors (Faraway 2003, FUNCTIONAL REGRESSION
/// ANALYSIS; docs/regression.md, "Descriptor models"): every curve of a descriptor
/// (descriptor/descriptor.hpp) is modelled as y_i(t) = x_i' beta(t) + e_i(t), so the m B-spline
/// coefficients of all curves of motion i form one row of Y (n x curve_count m) and
/// Y = X B + E is fitted column by column (least squares, or M-estimation as MASS::rlm). The
/// scalars a decode needs besides the curves are regressed on the same design: log duration,
/// start and target of the end marker, the first-frame anchor of every input marker. Rate and
/// link lengths (replaced by the new subject's anyway) are the region's median and mean.
///
/// By region (the paper): the motions are grouped by the experimental target nearest to their own
/// target (target_regions.hpp), one model per region; a prediction uses the region of the
/// experimental target nearest to the new target. The experimental targets are given by a label
/// per motion (the trial's `to`, e.g. "shelf07" or "3"): a region's target is the mean target of
/// the motions with its label.
///
/// The tests (per curve and term, Wilks and Pillai of the least-squares fit of the curve's m
/// coefficients on the pooled data, manova.hpp; coefficients equal for every motion, such as the
/// end marker's fixed ends, are left out) come with the fit; bands of beta_j(t) come from a
/// region's coefficients and cov(vec B_curve) = Sigma_curve (x) (X'X)^-1 (exactly R's vcov for
/// least squares; for a robust fit the same formula applied to the robust residuals, an
/// approximation).
///
/// Raw data (DescriptorModelData, what a model file holds) -> DescriptorModel (checked, immutable,
/// the design codings rebuilt; thread safe). Pure computation.
#include <cstddef>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "mopred/descriptor/descriptor.hpp"
#include "mopred/error.hpp"
#include "mopred/regression/coefficient_curves.hpp"
#include "mopred/regression/covariate_table.hpp"
#include "mopred/regression/design_matrix.hpp"
#include "mopred/regression/manova.hpp"

namespace mopred::regression {

/// How the coefficients are estimated.
enum class FitMethod { LeastSquares, Huber, Bisquare };
/// "least-squares", "huber", "bisquare".
[[nodiscard]] const char* fit_method_name(FitMethod method) noexcept;
/// Accepts the names above (and "ls", "none" for least squares); throws ParameterError.
[[nodiscard]] FitMethod parse_fit_method(const std::string& text);

/// The model of one region (or of all motions when not by region).
struct RegionModel {
  std::string name;                      ///< the region's experimental target label ("all" when not by region)
  Vec3 target = Vec3::Zero();            ///< the experimental target (metres; mean target of its label's motions)
  int motions = 0;                       ///< motions fitted
  std::vector<std::string> factor_names;               ///< the design coding of this region's data
  std::vector<std::vector<std::string>> factor_levels; ///< per factor, byte order
  std::vector<std::string> column_names;  ///< the p design columns
  int df_residual = 0;                    ///< n - p
  Eigen::MatrixXd coefficients;           ///< B, p x (curve_count m): curve c, coefficient k at column c m + k
  Eigen::MatrixXd scalar_coefficients;    ///< p x scalar count (DescriptorModelData::scalar_names)
  Eigen::MatrixXd xtx_inverse;            ///< (X'X)^-1, p x p
  std::vector<Eigen::MatrixXd> curve_covariance;  ///< per curve, the residual covariance Sigma_c (m x m)
  double rate_hz = 0.0;                   ///< median rate of the region's motions
  std::vector<double> link_lengths_m;     ///< mean measured lengths, link order
  bool converged = true;                  ///< robust: every column converged
};

/// Everything a model file holds.
struct DescriptorModelData {
  std::string linkage_id;
  int linkage_version = 0;
  int m = 0;
  std::vector<std::string> curve_names;   ///< DescriptorPlan::curve_names()
  std::vector<std::string> scalar_names;  ///< descriptor_scalar_names(plan)
  std::string formula;                    ///< the formula text as given
  FitMethod method = FitMethod::LeastSquares;
  bool by_region = false;
  std::vector<std::string> numeric_covariates;  ///< the covariates the formula reads, by type
  std::vector<std::string> factor_covariates;
  std::optional<std::string> task;        ///< the task label of the motions fitted, when one
  std::string selection;                  ///< the motions fitted, described (informative)
  std::vector<RegionModel> regions;       ///< at least one
};

/// Names of the regressed scalars of a plan: "log_duration_s", "start.x" .. "target.z",
/// "anchor.<marker>.x" .. per input path (Linkage::input_paths() order).
[[nodiscard]] std::vector<std::string> descriptor_scalar_names(const DescriptorPlan& plan);

/// One row of the test table: the whole effect of a term on one curve.
struct CurveTermTest {
  std::string curve;
  std::string term;
  int coefficients = 0;  ///< the curve's coefficients tested: those that vary between the motions
  std::optional<ManovaTerm> wilks, pillai;  ///< nullopt when the curve cannot be tested
  std::string not_tested;                   ///< why (e.g. "residuals have rank 0 < 8" for a constant curve)
};

struct DescriptorModelFit {
  DescriptorModelData data;
  std::vector<CurveTermTest> tests;  ///< curve-major, terms in formula order
  int residual_df = 0;               ///< of the pooled least-squares fit the tests use
  std::vector<std::string> columns;  ///< the design columns of the pooled fit (a region's may have fewer levels)
};

/// Fits the model. descriptors: the n motions (each checked against `plan`); covariates: n rows,
/// a column for every covariate the formula reads (others are ignored); region_labels: n labels
/// for a by-region model, or empty for one model of all motions.
/// Throws ParameterError naming the problem: the formula (parse, unknown covariate, a factor with
/// one level), collinear covariates or more parameters than motions (per region, the region
/// named), an empty region (no motion is nearest to its target), sizes that do not match.
/// with_tests = false skips the tests (DescriptorModelFit::tests stays empty; the pooled design
/// is still checked for rank and size): a cross-validation refitting once per fold needs only
/// the coefficients.
[[nodiscard]] DescriptorModelFit fit_descriptor_model(const DescriptorPlan& plan, std::span<const Descriptor> descriptors,
                                                      const CovariateTable& covariates, const std::string& formula,
                                                      FitMethod method,
                                                      const std::vector<std::string>& region_labels = {},
                                                      bool with_tests = true);

/// A predicted descriptor and the region whose model made it.
struct DescriptorModelPrediction {
  Descriptor descriptor;
  std::size_t region = 0;
};

class DescriptorModel {
 public:
  /// Checks the data (shapes, finite values, formula and codings: the rebuilt design columns must
  /// equal the stored ones) and builds the codings. Throws ParameterError naming the region and
  /// member.
  explicit DescriptorModel(DescriptorModelData data);

  [[nodiscard]] const DescriptorModelData& data() const noexcept { return data_; }
  [[nodiscard]] const Formula& formula() const noexcept { return formula_; }
  [[nodiscard]] const DesignCoding& coding(std::size_t region) const { return codings_.at(region); }
  /// Curve index by name; throws ParameterError listing the curves.
  [[nodiscard]] int curve_index(const std::string& name) const;

  /// The region for a new target: the one of the nearest experimental target (by region), else 0.
  /// Throws ParameterError when by region and no target is given.
  [[nodiscard]] std::size_t region_for(const std::optional<Vec3>& target) const;

  /// Predicts the descriptor of a new motion: covariates is one row with every covariate the
  /// formula reads (a factor level the region has not seen is an error naming it). The
  /// descriptor's target is `target` if given (else the predicted one), its start the predicted
  /// one (decoding replaces both by the request's). Throws ParameterError.
  [[nodiscard]] DescriptorModelPrediction predict(const CovariateTable& covariates,
                                                  const std::optional<Vec3>& target) const;

  /// beta_j(t) of curve `curve` for every design column of `region`, with pointwise bands at
  /// `level`, at `times` (basis: the model's m B-splines).
  [[nodiscard]] CoefficientBands bands(std::size_t region, int curve, const BSplineBasis& basis,
                                       const Eigen::Ref<const Eigen::VectorXd>& times, double level = 0.95) const;

 private:
  DescriptorModelData data_;
  Formula formula_;
  std::vector<DesignCoding> codings_;
  Eigen::MatrixX3d targets_;
};

}  // namespace mopred::regression
