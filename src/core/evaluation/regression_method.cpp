// The regression method under evaluation. See include/mopred/evaluation/regression_method.hpp.
#include "mopred/evaluation/regression_method.hpp"

#include <algorithm>
#include <cmath>
#include <set>

#include "mopred/regression/formula.hpp"

namespace mopred {
namespace {

using regression::CovariateTable;

enum class Builtin { None, Stature, Sex, Subject, Target, Start };

struct BuiltinName {
  const char* name;
  Builtin kind;
  int axis;
};
// The names of `mopred regress` (service/regression.hpp) that an EvalTrial carries itself; age,
// mass_kg and the rest come from EvalTrial::labels.
constexpr BuiltinName kBuiltins[] = {
    {"stature", Builtin::Stature, 0}, {"sex", Builtin::Sex, 0},         {"subject", Builtin::Subject, 0},
    {"target_x", Builtin::Target, 0}, {"target_y", Builtin::Target, 1}, {"target_z", Builtin::Target, 2},
    {"start_x", Builtin::Start, 0},   {"start_y", Builtin::Start, 1},   {"start_z", Builtin::Start, 2},
};

const BuiltinName* builtin(const std::string& name) {
  for (const BuiltinName& b : kBuiltins)
    if (name == b.name) return &b;
  return nullptr;
}

std::string trial_name(const EvalQuery& q) {
  return "trial " + std::to_string(q.trial_id) + " (subject " + q.subject + ")";
}

// "f" / "m" from the stored text, as `mopred regress` codes the factor.
std::string sex_level(const EvalQuery& q) {
  if (!q.sex) throw ParameterError("covariate 'sex': " + trial_name(q) + " has no sex");
  const std::optional<Sex> s = sex_from_text(*q.sex);
  if (!s) throw ParameterError("covariate 'sex': " + trial_name(q) + " has sex '" + *q.sex + "'; expected f or m");
  return *s == Sex::female ? "f" : "m";
}

// The value of a covariate that is not a number of the trial itself: sex, subject or a label.
std::string text_value(const EvalQuery& q, const std::string& name) {
  const BuiltinName* b = builtin(name);
  if (b != nullptr && b->kind == Builtin::Sex) return sex_level(q);
  if (b != nullptr && b->kind == Builtin::Subject) return q.subject;
  const auto it = q.labels.find(name);
  if (it == q.labels.end())
    throw ParameterError("covariate '" + name + "': " + trial_name(q) + " has no such label or subject attribute");
  if (it->second.empty()) throw ParameterError("covariate '" + name + "': " + trial_name(q) + " has an empty value");
  return it->second;
}

double numeric_value(const EvalQuery& q, const std::string& name) {
  const BuiltinName* b = builtin(name);
  if (b != nullptr && b->kind == Builtin::Stature) {
    if (!q.stature_m) throw ParameterError("covariate 'stature': " + trial_name(q) + " has no stature");
    return *q.stature_m;
  }
  if (b != nullptr && b->kind == Builtin::Target) return q.target(b->axis);
  if (b != nullptr && b->kind == Builtin::Start) return q.start(b->axis);
  const std::string text = text_value(q, name);
  const std::optional<double> v = regression::numeric_value(text);
  if (!v) throw ParameterError("covariate '" + name + "': " + trial_name(q) + " has '" + text + "', not a number");
  return *v;
}

std::string offered(const EvalSet& set) {
  std::string s;
  for (const BuiltinName& b : kBuiltins) s += (s.empty() ? "" : ", ") + std::string(b.name);
  std::set<std::string> labels;
  for (int i = 0; i < set.size(); ++i)
    for (const auto& [k, v] : set.query(i).labels) {
      (void)v;
      if (builtin(k) == nullptr) labels.insert(k);
    }
  std::string l;
  for (const std::string& k : labels) l += (l.empty() ? "" : ", ") + k;
  return s + (l.empty() ? std::string() : "; labels and attributes: " + l);
}

bool offers(const EvalSet& set, const std::string& name) {
  if (builtin(name) != nullptr) return true;
  for (int i = 0; i < set.size(); ++i)
    if (set.query(i).labels.count(name) != 0) return true;
  return false;
}

}  // namespace

std::vector<std::string> formula_covariates(const std::string& formula) {
  const regression::Formula f = regression::parse_formula(formula);
  std::vector<std::string> names;
  for (const regression::FormulaVariable& v : f.variables)
    for (const std::string& c : v.covariates)
      if (std::find(names.begin(), names.end(), c) == names.end()) names.push_back(c);
  return names;
}

CovariateTable trial_covariates(const EvalSet& set, std::span<const int> rows, const std::vector<std::string>& names) {
  CovariateTable table;
  for (const std::string& name : names) {
    if (!offers(set, name))
      throw ParameterError("unknown covariate '" + name + "'; the trials offer: " + offered(set));
    const BuiltinName* b = builtin(name);
    const bool factor = b != nullptr && (b->kind == Builtin::Sex || b->kind == Builtin::Subject);
    const bool number = b != nullptr && !factor;
    if (number) {
      std::vector<double> col;
      for (const int i : rows) col.push_back(numeric_value(set.query(i), name));
      table.add_numeric(name, std::move(col));
      continue;
    }
    // A factor, or a label: numeric when every trial's value of the whole set is a number (so
    // that every fold codes it alike).
    bool numeric = !factor;
    for (int i = 0; numeric && i < set.size(); ++i) {
      const auto it = set.query(i).labels.find(name);
      numeric = it != set.query(i).labels.end() && regression::numeric_value(it->second).has_value();
    }
    if (numeric) {
      std::vector<double> col;
      for (const int i : rows) col.push_back(numeric_value(set.query(i), name));
      table.add_numeric(name, std::move(col));
    } else {
      std::vector<std::string> col;
      for (const int i : rows) col.push_back(text_value(set.query(i), name));
      table.add_factor(name, std::move(col));
    }
  }
  return table;
}

CovariateTable query_covariates(const regression::DescriptorModel& model, const EvalQuery& query) {
  const regression::DescriptorModelData& d = model.data();
  CovariateTable t;
  for (const std::string& name : d.numeric_covariates) t.add_numeric(name, std::vector<double>{numeric_value(query, name)});
  for (const std::string& name : d.factor_covariates) t.add_factor(name, std::vector<std::string>{text_value(query, name)});
  return t;
}

void check_regression_params(const EvalSet& set, const MethodParams& params, const StatureModel* model) {
  if (params.formula.empty())
    throw ParameterError("regression: no formula; give one (e.g. --formula 'target_x + target_y + target_z')");
  std::vector<std::string> names;
  try {
    names = formula_covariates(params.formula);
  } catch (const ParameterError& e) {
    throw ParameterError(std::string("regression: ") + e.what());
  }
  std::vector<int> all(static_cast<std::size_t>(set.size()));
  for (int i = 0; i < set.size(); ++i) all[static_cast<std::size_t>(i)] = i;
  try {
    (void)trial_covariates(set, all, names);
  } catch (const ParameterError& e) {
    throw ParameterError("regression formula '" + params.formula + "': " + e.what());
  }
  if (params.by_region)
    for (int i = 0; i < set.size(); ++i) {
      const auto it = set.query(i).labels.find("to");
      if (it == set.query(i).labels.end() || it->second.empty())
        throw ParameterError("regression by region: " + trial_name(set.query(i)) +
                             " has no 'to' label (the experimental target of a motion is its trial's to label)");
    }
  check_length_source(set, params.lengths, model);
}

HeldOutRegression::HeldOutRegression(const EvalDescriptors& d, MethodParams params, const StatureModel* model)
    : d_(&d), params_(std::move(params)), stature_model_(model), ws_(d.predictor().plan()) {
  if (params_.m != d.m())
    throw ParameterError("method parameters ask for m = " + std::to_string(params_.m) + ", the descriptors have m = " +
                         std::to_string(d.m()));
  check_regression_params(d.set(), params_, model);
  names_ = formula_covariates(params_.formula);
}

void HeldOutRegression::refit(std::span<const int> training) {
  training_.assign(training.begin(), training.end());
  have_fold_ = true;
  ++fits_;
  fold_model_.reset();
  fit_error_.clear();
  fitted_.clear();
  const EvalSet& set = d_->set();
  std::vector<Descriptor> ds;
  std::vector<std::string> regions;
  std::vector<int> rows;  // training order, as ds and regions
  for (const int t : training) {
    const int e = d_->exemplar_of(t);
    if (e < 0) continue;
    rows.push_back(t);
    ds.push_back(d_->predictor().descriptor(e));
    if (params_.by_region) regions.push_back(set.query(t).labels.at("to"));
  }
  fitted_ = rows;
  std::sort(fitted_.begin(), fitted_.end());
  try {
    if (rows.empty()) throw ParameterError("none of the training trials has a descriptor");
    const CovariateTable table = trial_covariates(set, rows, names_);
    regression::DescriptorModelFit fit = regression::fit_descriptor_model(
        d_->predictor().plan(), ds, table, params_.formula, params_.fit, regions, /*with_tests=*/false);
    fold_model_ = std::make_unique<regression::DescriptorModel>(std::move(fit.data));
  } catch (const ParameterError& e) {
    fit_error_ = "regression fit on the " + std::to_string(fitted_.size()) + " training motions of the fold: " + e.what();
  }
}

Prediction HeldOutRegression::predict(const EvalQuery& query, std::span<const int> training) {
  const EvalSet& set = d_->set();
  for (const int t : training) {
    if (t < 0 || t >= set.size())
      throw ParameterError("held-out prediction: training index " + std::to_string(t) + " outside the set of " +
                           std::to_string(set.size()) + " trials");
    if (t == query.index)
      throw ParameterError("held-out prediction: trial " + std::to_string(query.trial_id) + " is in its own training set");
  }
  if (!have_fold_ || !std::equal(training.begin(), training.end(), training_.begin(), training_.end())) refit(training);
  if (!fold_model_) throw ParameterError(fit_error_);
  const SubjectSpec subject = held_out_subject(set.linkage(), query, params_.lengths, stature_model_);
  const CovariateTable covariates = query_covariates(*fold_model_, query);
  const PhaseSpec phase{std::nullopt, query.target, std::nullopt};
  const PhaseDescriptorSource source = [&](std::size_t, const PhaseSpec& ph, const std::optional<Vec3>&) {
    const regression::DescriptorModelPrediction p = fold_model_->predict(covariates, ph.target);
    PhasePrediction pp;
    pp.task = query.task;
    pp.descriptor = p.descriptor;
    return pp;
  };
  PredictOptions options;
  options.method = Method::Regression;
  return d_->predictor().predict(subject, query.start, std::span<const PhaseSpec>(&phase, 1), options, source, ws_);
}

Predict make_regression_method(const EvalDescriptors& d, const MethodParams& params, const StatureModel* model) {
  auto r = std::make_shared<HeldOutRegression>(d, params, model);
  return [r](const EvalQuery& q, std::span<const int> training) { return r->predict(q, training).motion; };
}

}  // namespace mopred
