// The functional regression of whole descriptors. See
// include/mopred/regression/descriptor_model.hpp and docs/regression.md.
#include "mopred/regression/descriptor_model.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <utility>

#include "mopred/regression/ols.hpp"
#include "mopred/regression/robust.hpp"
#include "mopred/regression/target_regions.hpp"

namespace mopred::regression {
namespace {

constexpr const char* kXyz[3] = {"x", "y", "z"};

// The scalar responses of one descriptor, descriptor_scalar_names order.
Eigen::RowVectorXd scalars_of(const Descriptor& d) {
  Eigen::RowVectorXd out(7 + 3 * static_cast<Eigen::Index>(d.anchors.size()));
  Eigen::Index k = 0;
  out(k++) = std::log(d.duration_s);
  for (int a = 0; a < 3; ++a) out(k++) = d.start(a);
  for (int a = 0; a < 3; ++a) out(k++) = d.target(a);
  for (const Vec3& p : d.anchors)
    for (int a = 0; a < 3; ++a) out(k++) = p(a);
  return out;
}

// Coefficients and residuals of one fit of Y on a design, by the chosen method.
struct ColumnFit {
  Eigen::MatrixXd coefficients, residuals;
  bool converged = true;
};

ColumnFit fit_columns(const DesignMatrix& design, const Eigen::MatrixXd& y, FitMethod method) {
  if (method == FitMethod::LeastSquares) {
    OlsFit f = fit_ols(design, y);
    return {std::move(f.coefficients), std::move(f.residuals), true};
  }
  RobustOptions o;
  o.psi = method == FitMethod::Huber ? RobustPsi::Huber : RobustPsi::Bisquare;
  RobustFit f = fit_robust(design, y, o);
  return {std::move(f.coefficients), std::move(f.residuals), f.all_converged()};
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// A table without columns (a formula that reads no covariate, "1") still needs its rows for
// DesignCoding: a placeholder column the formula does not read.
CovariateTable with_rows(const CovariateTable& t, std::size_t rows) {
  if (!t.names().empty()) return t;
  CovariateTable out;
  out.add_numeric("(no covariates)", std::vector<double>(rows, 0.0));
  return out;
}

// A covariate table with the given numeric names (zeros) and factor levels, from which
// DesignCoding rebuilds the coding of a stored model (its constructor reads only the names,
// types and levels of the data).
CovariateTable coding_table(const DescriptorModelData& d, const RegionModel& r) {
  std::size_t rows = 1;
  for (const auto& levels : r.factor_levels) rows = std::max(rows, levels.size());
  CovariateTable t;
  for (const std::string& name : d.numeric_covariates) t.add_numeric(name, std::vector<double>(rows, 0.0));
  for (std::size_t f = 0; f < r.factor_names.size(); ++f) {
    const auto& levels = r.factor_levels[f];
    if (levels.empty()) throw ParameterError("factor '" + r.factor_names[f] + "' has no levels");
    std::vector<std::string> col(rows, levels.front());
    std::copy(levels.begin(), levels.end(), col.begin());
    t.add_factor(r.factor_names[f], std::move(col));
  }
  return with_rows(t, rows);
}

std::string region_prefix(const DescriptorModelData& d, const RegionModel& r) {
  return d.by_region ? "region '" + r.name + "' (" + std::to_string(r.motions) + " motions): " : std::string();
}

}  // namespace

const char* fit_method_name(FitMethod method) noexcept {
  switch (method) {
    case FitMethod::LeastSquares: return "least-squares";
    case FitMethod::Huber: return "huber";
    case FitMethod::Bisquare: return "bisquare";
  }
  return "least-squares";
}

FitMethod parse_fit_method(const std::string& text) {
  if (text == "least-squares" || text == "ls" || text == "none") return FitMethod::LeastSquares;
  if (text == "huber") return FitMethod::Huber;
  if (text == "bisquare") return FitMethod::Bisquare;
  throw ParameterError("robust: expected huber or bisquare (or least-squares), got '" + text + "'");
}

std::vector<std::string> descriptor_scalar_names(const DescriptorPlan& plan) {
  std::vector<std::string> out{"log_duration_s"};
  for (const char* what : {"start", "target"})
    for (const char* a : kXyz) out.push_back(std::string(what) + "." + a);
  const Linkage& lk = plan.linkage();
  for (const InputPath& p : lk.input_paths())
    for (const char* a : kXyz) out.push_back("anchor." + lk.marker_name(p.marker) + "." + a);
  return out;
}

DescriptorModelFit fit_descriptor_model(const DescriptorPlan& plan, std::span<const Descriptor> descriptors,
                                        const CovariateTable& given, const std::string& formula_text,
                                        FitMethod method, const std::vector<std::string>& region_labels,
                                        bool with_tests) {
  const std::size_t n = descriptors.size();
  if (n == 0) throw ParameterError("descriptor model: no motions to fit");
  const CovariateTable covariates = with_rows(given, n);
  if (covariates.rows() != n)
    throw ParameterError("descriptor model: " + std::to_string(covariates.rows()) + " covariate rows for " +
                         std::to_string(n) + " motions");
  if (!region_labels.empty() && region_labels.size() != n)
    throw ParameterError("descriptor model: " + std::to_string(region_labels.size()) + " region labels for " +
                         std::to_string(n) + " motions");
  const int m = plan.m(), curves = plan.curve_count();
  const std::vector<std::string> scalar_names = descriptor_scalar_names(plan);
  const auto s = static_cast<Eigen::Index>(scalar_names.size());
  Eigen::MatrixXd y(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(curves) * m);
  Eigen::MatrixXd ys(static_cast<Eigen::Index>(n), s);
  Eigen::MatrixX3d targets(static_cast<Eigen::Index>(n), 3);
  for (std::size_t i = 0; i < n; ++i) {
    const Descriptor& d = descriptors[i];
    check_descriptor(plan, d);
    const auto r = static_cast<Eigen::Index>(i);
    for (int c = 0; c < curves; ++c) y.row(r).segment(static_cast<Eigen::Index>(c) * m, m) = d.coefficients.col(c).transpose();
    ys.row(r) = scalars_of(d);
    targets.row(r) = d.target.transpose();
  }

  const Formula formula = parse_formula(formula_text);
  DescriptorModelFit out;
  DescriptorModelData& data = out.data;
  data.linkage_id = plan.linkage().id();
  data.linkage_version = plan.linkage().version();
  data.m = m;
  data.curve_names = plan.curve_names();
  data.scalar_names = scalar_names;
  data.formula = formula_text;
  data.method = method;
  data.by_region = !region_labels.empty();

  // The tests: every curve's m coefficients on the pooled least-squares design.
  const DesignMatrix pooled = design_matrix(formula, covariates);
  {
    std::vector<std::string> seen;
    for (const FormulaVariable& v : formula.variables)
      for (const std::string& c : v.covariates) {
        if (std::find(seen.begin(), seen.end(), c) != seen.end()) continue;
        seen.push_back(c);
        (covariates.type(c) == CovariateTable::Type::Numeric ? data.numeric_covariates : data.factor_covariates)
            .push_back(c);
      }
  }
  const OlsFit all = fit_ols(pooled, y);  // checks rank and size once for the pooled data
  out.residual_df = all.df_residual;
  out.columns = pooled.coding.column_names();
  const std::vector<std::string> labels = pooled.coding.term_labels();
  for (int c = 0; with_tests && c < curves; ++c) {
    std::vector<CurveTermTest> rows(labels.size());
    for (std::size_t t = 0; t < labels.size(); ++t) rows[t] = {plan.curve_name(c), labels[t], 0, std::nullopt, std::nullopt, ""};
    // Coefficients that are the same for every motion (the end marker's curves are fixed at
    // t = 0 and 1) carry no information and make the residual SSP singular: left out.
    const auto yc = y.middleCols(static_cast<Eigen::Index>(c) * m, m);
    std::vector<Eigen::Index> free;
    for (Eigen::Index k = 0; k < m; ++k) {
      const double range = yc.col(k).maxCoeff() - yc.col(k).minCoeff();
      if (range > 1e-12 * (1.0 + yc.col(k).cwiseAbs().maxCoeff())) free.push_back(k);
    }
    for (auto& row : rows) row.coefficients = static_cast<int>(free.size());
    try {
      if (free.size() < 2)
        throw ParameterError(std::to_string(free.size()) + " of the " + std::to_string(m) +
                             " coefficients vary between the motions; a multivariate test needs 2");
      Eigen::MatrixXd yf(yc.rows(), static_cast<Eigen::Index>(free.size()));
      for (std::size_t k = 0; k < free.size(); ++k) yf.col(static_cast<Eigen::Index>(k)) = yc.col(free[k]);
      const OlsFit fc = fit_ols(pooled, yf);
      const ManovaTable w = manova(fc, pooled.coding, MultivariateStatistic::Wilks);
      const ManovaTable p = manova(fc, pooled.coding, MultivariateStatistic::Pillai);
      for (std::size_t t = 0; t < labels.size(); ++t) {
        rows[t].wilks = w.terms.at(t);
        rows[t].pillai = p.terms.at(t);
      }
    } catch (const ParameterError& e) {
      for (auto& row : rows) row.not_tested = e.what();
    }
    out.tests.insert(out.tests.end(), rows.begin(), rows.end());
  }

  // The regions: experimental targets from the labels, motions by their nearest one.
  std::vector<std::vector<std::size_t>> members;
  std::vector<std::string> names;
  std::vector<Vec3> centres;
  if (region_labels.empty()) {
    names.push_back("all");
    members.emplace_back();
    for (std::size_t i = 0; i < n; ++i) members[0].push_back(i);
    centres.push_back(targets.colwise().mean().transpose());
  } else {
    std::map<std::string, std::vector<std::size_t>> by_label;
    for (std::size_t i = 0; i < n; ++i) by_label[region_labels[i]].push_back(i);
    Eigen::MatrixX3d experimental(static_cast<Eigen::Index>(by_label.size()), 3);
    Eigen::Index k = 0;
    for (const auto& [label, rows] : by_label) {
      Vec3 sum = Vec3::Zero();
      for (std::size_t i : rows) sum += targets.row(static_cast<Eigen::Index>(i)).transpose();
      centres.push_back(sum / static_cast<double>(rows.size()));
      experimental.row(k++) = centres.back().transpose();
      names.push_back(label);
    }
    const std::vector<std::size_t> region = target_regions(targets, experimental);
    for (std::size_t r = 0; r < names.size(); ++r) {
      members.push_back(region_rows(region, r));
      if (members.back().empty())
        throw ParameterError("region '" + names[r] + "' is empty: each of its " +
                             std::to_string(by_label[names[r]].size()) +
                             " motions is nearer to another experimental target than to its mean target; "
                             "fit without --by-region or relabel the targets");
    }
  }

  for (std::size_t r = 0; r < names.size(); ++r) {
    RegionModel rm;
    rm.name = names[r];
    rm.target = centres[r];
    rm.motions = static_cast<int>(members[r].size());
    const std::string prefix = region_prefix(data, rm);
    try {
      const CovariateTable sub = covariates.subset(members[r]);
      const DesignMatrix design = design_matrix(formula, sub);
      Eigen::MatrixXd yr(rm.motions, y.cols()), ysr(rm.motions, s);
      std::vector<double> rates;
      Eigen::VectorXd lengths = Eigen::VectorXd::Zero(plan.linkage().link_count());
      for (std::size_t i = 0; i < members[r].size(); ++i) {
        const auto row = static_cast<Eigen::Index>(members[r][i]);
        yr.row(static_cast<Eigen::Index>(i)) = y.row(row);
        ysr.row(static_cast<Eigen::Index>(i)) = ys.row(row);
        const Descriptor& d = descriptors[members[r][i]];
        rates.push_back(d.rate_hz);
        lengths += Eigen::Map<const Eigen::VectorXd>(d.link_lengths_m.data(), lengths.size());
      }
      const OlsFit ls = fit_ols(design, yr);  // the checks, (X'X)^-1 and df
      rm.column_names = design.coding.column_names();
      rm.factor_names = design.coding.factor_names();
      rm.factor_levels = design.coding.factor_levels();
      rm.df_residual = ls.df_residual;
      rm.xtx_inverse = ls.xtx_inverse;
      ColumnFit fit = method == FitMethod::LeastSquares ? ColumnFit{ls.coefficients, ls.residuals, true}
                                                        : fit_columns(design, yr, method);
      ColumnFit sfit = fit_columns(design, ysr, method);
      rm.coefficients = std::move(fit.coefficients);
      rm.scalar_coefficients = std::move(sfit.coefficients);
      rm.converged = fit.converged && sfit.converged;
      for (int c = 0; c < curves; ++c) {
        const auto e = fit.residuals.middleCols(static_cast<Eigen::Index>(c) * m, m);
        rm.curve_covariance.push_back(e.transpose() * e / static_cast<double>(rm.df_residual));
      }
      rm.rate_hz = median(rates);
      lengths /= static_cast<double>(rm.motions);
      rm.link_lengths_m.assign(lengths.data(), lengths.data() + lengths.size());
    } catch (const ParameterError& e) {
      throw ParameterError(prefix + e.what());
    }
    data.regions.push_back(std::move(rm));
  }
  return out;
}

DescriptorModel::DescriptorModel(DescriptorModelData data) : data_(std::move(data)), formula_(parse_formula(data_.formula)) {
  const DescriptorModelData& d = data_;
  const auto fail = [](const std::string& what) { throw ParameterError("descriptor model: " + what); };
  if (d.m < 4) fail("m must be >= 4, got " + std::to_string(d.m));
  if (d.curve_names.empty()) fail("no curves");
  if (d.scalar_names.empty() || d.scalar_names.front() != "log_duration_s" || d.scalar_names.size() < 7 ||
      (d.scalar_names.size() - 7) % 3 != 0)
    fail("scalar names: expected log_duration_s, start.x .. target.z and 3 per anchor");
  if (d.regions.empty()) fail("no regions");
  if (!d.by_region && d.regions.size() != 1) fail("a model not by region has exactly one region");
  const auto responses = static_cast<Eigen::Index>(d.curve_names.size()) * d.m;
  const auto scalars = static_cast<Eigen::Index>(d.scalar_names.size());
  targets_.resize(static_cast<Eigen::Index>(d.regions.size()), 3);
  for (std::size_t r = 0; r < d.regions.size(); ++r) {
    const RegionModel& rm = d.regions[r];
    const std::string at = "region " + std::to_string(r + 1) + " '" + rm.name + "': ";
    codings_.emplace_back(formula_, coding_table(d, rm));
    const DesignCoding& coding = codings_.back();
    if (coding.column_names() != rm.column_names)
      fail(at + "the design columns of formula '" + d.formula + "' with the stored factor levels are not the stored columns");
    const auto p = static_cast<Eigen::Index>(rm.column_names.size());
    if (rm.coefficients.rows() != p || rm.coefficients.cols() != responses)
      fail(at + "coefficients: expected " + std::to_string(p) + " x " + std::to_string(responses) + ", got " +
           std::to_string(rm.coefficients.rows()) + " x " + std::to_string(rm.coefficients.cols()));
    if (rm.scalar_coefficients.rows() != p || rm.scalar_coefficients.cols() != scalars)
      fail(at + "scalar coefficients: expected " + std::to_string(p) + " x " + std::to_string(scalars));
    if (rm.xtx_inverse.rows() != p || rm.xtx_inverse.cols() != p)
      fail(at + "xtx_inverse: expected " + std::to_string(p) + " x " + std::to_string(p));
    if (rm.curve_covariance.size() != d.curve_names.size())
      fail(at + "curve covariances: expected " + std::to_string(d.curve_names.size()));
    for (const Eigen::MatrixXd& c : rm.curve_covariance)
      if (c.rows() != d.m || c.cols() != d.m || !c.allFinite()) fail(at + "a curve covariance is not a finite m x m matrix");
    if (!rm.coefficients.allFinite() || !rm.scalar_coefficients.allFinite() || !rm.xtx_inverse.allFinite() ||
        !rm.target.allFinite())
      fail(at + "a non-finite value");
    if (rm.df_residual < 1) fail(at + "df_residual must be >= 1");
    if (!(std::isfinite(rm.rate_hz) && rm.rate_hz > 0.0)) fail(at + "rate_hz must be > 0");
    for (double l : rm.link_lengths_m)
      if (!(std::isfinite(l) && l > 0.0)) fail(at + "link lengths must be > 0");
    targets_.row(static_cast<Eigen::Index>(r)) = rm.target.transpose();
  }
}

int DescriptorModel::curve_index(const std::string& name) const {
  for (std::size_t c = 0; c < data_.curve_names.size(); ++c)
    if (data_.curve_names[c] == name) return static_cast<int>(c);
  std::string list;
  for (const std::string& c : data_.curve_names) list += (list.empty() ? "" : ", ") + c;
  throw ParameterError("unknown curve '" + name + "'; the model's curves are: " + list);
}

std::size_t DescriptorModel::region_for(const std::optional<Vec3>& target) const {
  if (!data_.by_region) return 0;
  if (!target) throw ParameterError("target: required to choose the region of a by-region model");
  return nearest_target(target->transpose(), targets_);
}

DescriptorModelPrediction DescriptorModel::predict(const CovariateTable& given,
                                                   const std::optional<Vec3>& target) const {
  const CovariateTable covariates = with_rows(given, 1);
  if (covariates.rows() != 1)
    throw ParameterError("descriptor model: predict takes one row of covariates, got " + std::to_string(covariates.rows()));
  DescriptorModelPrediction out;
  out.region = region_for(target);
  const RegionModel& rm = data_.regions[out.region];
  Eigen::MatrixXd x0;
  try {
    x0 = codings_[out.region].matrix(covariates);
  } catch (const ParameterError& e) {
    throw ParameterError(region_prefix(data_, rm) + e.what());
  }
  const Eigen::RowVectorXd yc = x0.row(0) * rm.coefficients;
  const Eigen::RowVectorXd ys = x0.row(0) * rm.scalar_coefficients;
  const int m = data_.m, curves = static_cast<int>(data_.curve_names.size());
  Descriptor& d = out.descriptor;
  d.linkage_id = data_.linkage_id;
  d.linkage_version = data_.linkage_version;
  d.coefficients.resize(m, curves);
  for (int c = 0; c < curves; ++c) d.coefficients.col(c) = yc.segment(static_cast<Eigen::Index>(c) * m, m).transpose();
  d.link_lengths_m = rm.link_lengths_m;
  d.duration_s = std::exp(ys(0));
  if (!(std::isfinite(d.duration_s) && d.duration_s > 0.0))
    throw ParameterError(region_prefix(data_, rm) + "the predicted duration is not a positive number (covariates far outside the data?)");
  d.rate_hz = rm.rate_hz;
  d.frame_count = static_cast<int>(std::lround(d.duration_s * d.rate_hz)) + 1;
  d.start = ys.segment(1, 3).transpose();
  d.target = target.value_or(Vec3(ys.segment(4, 3).transpose()));
  for (Eigen::Index k = 7; k + 2 < ys.size(); k += 3) d.anchors.emplace_back(ys(k), ys(k + 1), ys(k + 2));
  return out;
}

CoefficientBands DescriptorModel::bands(std::size_t region, int curve, const BSplineBasis& basis,
                                        const Eigen::Ref<const Eigen::VectorXd>& times, double level) const {
  const RegionModel& rm = data_.regions.at(region);
  if (curve < 0 || curve >= static_cast<int>(data_.curve_names.size()))
    throw ParameterError("descriptor model: curve index " + std::to_string(curve) + " out of range");
  const int m = data_.m;
  const Eigen::Index p = rm.xtx_inverse.rows();
  const Eigen::MatrixXd& sigma = rm.curve_covariance[static_cast<std::size_t>(curve)];
  Eigen::MatrixXd cov(p * m, p * m);  // Sigma (x) (X'X)^-1, response-major
  for (int a = 0; a < m; ++a)
    for (int b = 0; b < m; ++b) cov.block(a * p, b * p, p, p) = sigma(a, b) * rm.xtx_inverse;
  return coefficient_bands(rm.coefficients.middleCols(static_cast<Eigen::Index>(curve) * m, m), cov, rm.column_names,
                           rm.df_residual, basis, times, level);
}

}  // namespace mopred::regression
