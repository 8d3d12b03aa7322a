#include "mopred/service/regression.hpp"

#include <algorithm>
#include <cmath>
#include <set>

#include <nlohmann/json.hpp>

#include "mopred/db/predictor_source.hpp"
#include "mopred/io/linkage_json.hpp"
#include "mopred/service/prediction_service.hpp"

namespace mopred::service {
namespace {

using nlohmann::json;
using regression::CovariateTable;

enum class Builtin { None, Stature, Age, Mass, Sex, Subject, Target, Start };

struct BuiltinName {
  const char* name;
  Builtin kind;
  int axis;
};
constexpr BuiltinName kBuiltins[] = {
    {"stature", Builtin::Stature, 0}, {"age", Builtin::Age, 0},         {"mass_kg", Builtin::Mass, 0},
    {"sex", Builtin::Sex, 0},         {"subject", Builtin::Subject, 0}, {"target_x", Builtin::Target, 0},
    {"target_y", Builtin::Target, 1}, {"target_z", Builtin::Target, 2}, {"start_x", Builtin::Start, 0},
    {"start_y", Builtin::Start, 1},   {"start_z", Builtin::Start, 2},
};

const BuiltinName* builtin(const std::string& name) {
  for (const BuiltinName& b : kBuiltins)
    if (name == b.name) return &b;
  return nullptr;
}

std::string builtin_list() {
  std::string s;
  for (const BuiltinName& b : kBuiltins) s += (s.empty() ? "" : ", ") + std::string(b.name);
  return s;
}

// The text of a label or attribute value (numbers as JSON writes them), nullopt when absent/null.
std::optional<std::string> text_of(const json& object, const std::string& key) {
  if (!object.is_object() || !object.contains(key)) return std::nullopt;
  const json& v = object[key];
  if (v.is_string()) return v.get<std::string>();
  if (v.is_number() || v.is_boolean()) return v.dump();
  return std::nullopt;
}

std::string trial_name(const db::DescriptorEntry& e) {
  return "trial " + std::to_string(e.trial.id) + " (" + e.trial.source_file + ")";
}

std::string formula_covariates_needed(const std::vector<std::string>& names) {
  std::string s;
  for (const std::string& n : names) s += (s.empty() ? "" : ", ") + n;
  return s;
}

}  // namespace

CovariateTable database_covariates(const std::vector<db::DescriptorEntry>& entries, const std::vector<std::string>& names) {
  std::vector<json> labels, attributes;
  labels.reserve(entries.size());
  for (const db::DescriptorEntry& e : entries) {
    labels.push_back(json::parse(e.trial.labels_json, nullptr, false));
    attributes.push_back(e.subject ? json::parse(e.subject->attributes_json, nullptr, false) : json::object());
  }
  CovariateTable table;
  for (const std::string& name : names) {
    const BuiltinName* b = builtin(name);
    const auto missing = [&](const db::DescriptorEntry& e, const std::string& what) -> ParameterError {
      return ParameterError("covariate '" + name + "': " + trial_name(e) + " has no " + what);
    };
    if (b != nullptr && (b->kind == Builtin::Sex || b->kind == Builtin::Subject)) {
      std::vector<std::string> col;
      for (const db::DescriptorEntry& e : entries) {
        if (b->kind == Builtin::Subject) {
          if (!e.trial.subject_id) throw missing(e, "subject");
          col.push_back(*e.trial.subject_id);
        } else {
          if (!e.subject || !e.subject->sex) throw missing(e, "subject sex");
          try {
            col.push_back(normalise_sex(*e.subject->sex));
          } catch (const ParameterError& err) {
            throw ParameterError("covariate 'sex': " + trial_name(e) + ", subject " + e.subject->id + ": " + err.what());
          }
        }
      }
      table.add_factor(name, std::move(col));
      continue;
    }
    if (b != nullptr) {
      std::vector<double> col;
      for (const db::DescriptorEntry& e : entries) {
        switch (b->kind) {
          case Builtin::Stature:
            if (!e.subject || !e.subject->stature_m) throw missing(e, "subject stature");
            col.push_back(*e.subject->stature_m);
            break;
          case Builtin::Age:
            if (!e.subject || !e.subject->age) throw missing(e, "subject age");
            col.push_back(*e.subject->age);
            break;
          case Builtin::Mass:
            if (!e.subject || !e.subject->mass_kg) throw missing(e, "subject mass");
            col.push_back(*e.subject->mass_kg);
            break;
          case Builtin::Target: col.push_back(e.descriptor.target(b->axis)); break;
          case Builtin::Start: col.push_back(e.descriptor.start(b->axis)); break;
          default: break;
        }
      }
      table.add_numeric(name, std::move(col));
      continue;
    }
    // A trial label or subject attribute.
    std::vector<std::string> texts;
    bool numeric = true;
    for (std::size_t i = 0; i < entries.size(); ++i) {
      std::optional<std::string> v = text_of(labels[i], name);
      if (!v) v = text_of(attributes[i], name);
      if (!v) {
        if (i == 0) {
          std::set<std::string> offered;
          for (const json* o : {&labels[0], &attributes[0]})
            if (o->is_object())
              for (const auto& [k, x] : o->items()) {
                (void)x;
                if (builtin(k) == nullptr) offered.insert(k);
              }
          std::string list;
          for (const std::string& k : offered) list += (list.empty() ? "" : ", ") + k;
          throw ParameterError("unknown covariate '" + name + "'; the motions offer: " + builtin_list() +
                               (list.empty() ? std::string() : "; labels and attributes: " + list));
        }
        throw ParameterError("covariate '" + name + "': " + trial_name(entries[i]) +
                             " has no such label or subject attribute (the first motion has one)");
      }
      if (v->empty()) throw ParameterError("covariate '" + name + "': " + trial_name(entries[i]) + " has an empty value");
      numeric = numeric && regression::numeric_value(*v).has_value();
      texts.push_back(std::move(*v));
    }
    if (numeric) {
      std::vector<double> col;
      for (const std::string& t : texts) col.push_back(*regression::numeric_value(t));
      table.add_numeric(name, std::move(col));
    } else {
      table.add_factor(name, std::move(texts));
    }
  }
  return table;
}

CovariateTable request_covariates(const regression::DescriptorModel& model, const NewMotionCovariates& given) {
  const regression::DescriptorModelData& d = model.data();
  const std::string formula = "the model's formula '" + d.formula + "'";
  for (const auto& [name, value] : given.other) {
    (void)value;
    const bool read = std::find(d.numeric_covariates.begin(), d.numeric_covariates.end(), name) != d.numeric_covariates.end() ||
                      std::find(d.factor_covariates.begin(), d.factor_covariates.end(), name) != d.factor_covariates.end();
    if (!read) {
      std::vector<std::string> all = d.numeric_covariates;
      all.insert(all.end(), d.factor_covariates.begin(), d.factor_covariates.end());
      throw ParameterError("covariate '" + name + "': not read by " + formula + " (it reads: " +
                           formula_covariates_needed(all) + ")");
    }
  }
  const auto other = [&](const std::string& name, const std::string& how) -> std::string {
    auto it = given.other.find(name);
    if (it == given.other.end())
      throw ParameterError("covariate '" + name + "': required by " + formula + "; give " + how);
    return it->second;
  };
  CovariateTable t;
  for (const std::string& name : d.numeric_covariates) {
    const BuiltinName* b = builtin(name);
    double v = 0.0;
    const auto need = [&](const std::optional<double>& x, const std::string& how) {
      if (!x) throw ParameterError("covariate '" + name + "': required by " + formula + "; give " + how);
      return *x;
    };
    if (b != nullptr && b->kind == Builtin::Stature) v = need(given.stature_m, "the stature");
    else if (b != nullptr && b->kind == Builtin::Age) v = need(given.age, "the age");
    else if (b != nullptr && (b->kind == Builtin::Target || b->kind == Builtin::Start)) {
      const std::optional<Vec3>& p = b->kind == Builtin::Target ? given.target : given.start;
      if (!p)
        throw ParameterError("covariate '" + name + "': required by " + formula + "; give the " +
                             (b->kind == Builtin::Target ? "target" : "start"));
      v = (*p)(b->axis);
    } else {
      const std::string text = other(name, "covariate " + name + "=NUMBER");
      const std::optional<double> x = regression::numeric_value(text);
      if (!x) throw ParameterError("covariate '" + name + "': expected a number, got '" + text + "'");
      v = *x;
    }
    t.add_numeric(name, std::vector<double>{v});
  }
  for (const std::string& name : d.factor_covariates) {
    const BuiltinName* b = builtin(name);
    std::string v;
    if (b != nullptr && b->kind == Builtin::Sex) {
      if (!given.sex) throw ParameterError("covariate 'sex': required by " + formula + "; give the sex (f or m)");
      v = *given.sex;
    } else {
      v = other(name, "covariate " + name + "=LEVEL");
    }
    t.add_factor(name, std::vector<std::string>{v});
  }
  return t;
}

RegressResult fit_regression(const RegressOptions& o) {
  const io::LinkageFile lk = io::load_linkage(o.linkage_file);
  const db::Database database = db::Database::open(o.database, {.mode = db::OpenMode::read_only});
  db::TrialFilter filter;
  filter.task = o.task;
  filter.subject = o.subject;
  std::vector<db::DescriptorEntry> all = database.load_descriptors(lk.linkage.id(), lk.linkage.version(), o.m, filter);
  if (all.empty() && !o.task && !o.subject)
    (void)db::load_predictor(database, lk.linkage, o.m);  // throws the message naming `mopred encode`
  const auto listed = [](const std::vector<std::string>& v, const std::optional<std::string>& x) {
    return v.empty() || (x && std::find(v.begin(), v.end(), *x) != v.end());
  };
  std::vector<db::DescriptorEntry> entries;
  for (db::DescriptorEntry& e : all)
    if (listed(o.from, e.trial.from) && listed(o.to, e.trial.to)) entries.push_back(std::move(e));
  std::string selection = std::to_string(entries.size()) + " motions of " + lk.linkage.id() + " v" +
                          std::to_string(lk.linkage.version()) + " m=" + std::to_string(o.m);
  if (o.task) selection += ", task " + *o.task;
  if (o.subject) selection += ", subject " + *o.subject;
  const auto join = [](const std::vector<std::string>& v) {
    std::string s;
    for (const std::string& x : v) s += (s.empty() ? "" : ",") + x;
    return s;
  };
  if (!o.from.empty()) selection += ", from " + join(o.from);
  if (!o.to.empty()) selection += ", to " + join(o.to);
  if (entries.empty()) throw ParameterError("no stored motion matches the selection (" + selection + ")");

  const regression::Formula formula = regression::parse_formula(o.formula);
  std::vector<std::string> names;
  for (const regression::FormulaVariable& v : formula.variables)
    for (const std::string& c : v.covariates)
      if (std::find(names.begin(), names.end(), c) == names.end()) names.push_back(c);
  const CovariateTable table = database_covariates(entries, names);
  std::vector<std::string> regions;
  if (o.by_region)
    for (const db::DescriptorEntry& e : entries) {
      if (!e.trial.to || e.trial.to->empty())
        throw ParameterError("by region: " + trial_name(e) +
                             " has no 'to' label (the experimental target of a motion comes from its trial's to label)");
      regions.push_back(*e.trial.to);
    }
  std::vector<Descriptor> ds;
  ds.reserve(entries.size());
  bool synthetic = false;
  for (const db::DescriptorEntry& e : entries) {
    ds.push_back(e.descriptor);
    synthetic = synthetic || db::labelled_synthetic(e.trial.labels_json);
  }
  const DescriptorPlan plan(lk.linkage, o.m);
  RegressResult out;
  out.fit = regression::fit_descriptor_model(plan, ds, table, o.formula, o.method, regions);
  out.fit.data.task = o.task;
  out.fit.data.selection = selection;
  out.motions = static_cast<std::int64_t>(entries.size());
  out.synthetic = synthetic;
  return out;
}

}  // namespace mopred::service
