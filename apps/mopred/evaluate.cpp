// mopred evaluate --db DB --cv motion|subject|kfold [--folds K] [--seed S] [--method M[,M...]]
//   [--k K] [--average median|mean] [--similarity S] [--m M] [--lengths measured|stature]
//   [--stature-model FILE] [--formula F] [--robust none|huber|bisquare] [--by-region]
//   [--sweep AXIS=VALUES]... [--save-choice FILE] [--progress]
//   [--markers A,B] [--task-key from-to|task] [--samples N] [--linkage L] [--out-json R.json]
//   [--out-md R.md]: cross-validated prediction error of each method (each configuration of a
//   sweep) against the observed motions, with the natural variation (replicate pairs) of the same
//   data. docs/accuracy.md.
#include <unistd.h>

#include <algorithm>
#include <iomanip>
#include <iostream>
#include <map>
#include <memory>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "mopred/db/database.hpp"
#include "mopred/evaluation/duplicates.hpp"
#include "mopred/evaluation/evaluate.hpp"
#include "mopred/evaluation/method_registry.hpp"
#include "mopred/evaluation/regression_method.hpp"
#include "mopred/io/evaluation_report.hpp"
#include "mopred/io/json_util.hpp"
#include "mopred/io/linkage_json.hpp"
#include "mopred/io/method_choice_json.hpp"
#include "mopred/io/stature_model_json.hpp"

namespace mopred::cli {
namespace {

struct EvaluateArgs {
  std::string db, cv, task_key = "from-to", linkage, out_json, out_md, test;
  std::vector<std::string> methods, markers, sweeps;
  int folds = 5;
  std::uint64_t seed = 1;
  int samples = kDefaultGridSamples;
  int k = 5, m = 8;
  std::string average = "median", similarity = SimilarityScheme{}.name(), lengths = "measured";
  std::string stature_model, save_choice;
  std::string formula, robust = "none";
  bool by_region = false;
  std::string coding = "polar+world", candidates = "all";
  bool progress = false;
};

// One swept setting: --sweep k=1..15, --sweep average=median,mean, --sweep similarity=A,B,
// --sweep m=6,8,10, --sweep method=knn,warp, and for regression --sweep robust=none,huber,
// --sweep by-region=no,yes, --sweep formula=F1,F2.
struct SweepAxis {
  std::string name;
  std::vector<std::string> values;
};

std::vector<std::string> split(const std::string& text, char sep) {
  std::vector<std::string> out;
  std::string cur;
  for (const char c : text) {
    if (c == sep) {
      out.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  out.push_back(cur);
  return out;
}

int parse_int(const std::string& text, const std::string& where) {
  std::size_t used = 0;
  int v = 0;
  try {
    v = std::stoi(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != text.size()) throw Error(where + ": expected an integer, got '" + text + "'");
  return v;
}

SweepAxis parse_sweep(const std::string& text) {
  const std::size_t eq = text.find('=');
  if (eq == std::string::npos || eq == 0 || eq + 1 == text.size())
    throw Error("--sweep: expected AXIS=VALUES (e.g. k=1..15 or average=median,mean), got '" + text + "'");
  SweepAxis axis{text.substr(0, eq), {}};
  const std::string values = text.substr(eq + 1);
  const std::string where = "--sweep " + axis.name;
  if (axis.name != "k" && axis.name != "m" && axis.name != "average" && axis.name != "similarity" &&
      axis.name != "method" && axis.name != "robust" && axis.name != "by-region" && axis.name != "formula" &&
      axis.name != "coding" && axis.name != "candidates")
    throw Error("--sweep: unknown axis '" + axis.name +
                "' (known: k, average, similarity, m, method, coding, candidates; for regression robust, by-region, formula)");
  // Comma-separated values; for k and m each may be a range a..b.
  for (const std::string& item : split(values, ',')) {
    const std::size_t dots = item.find("..");
    if (dots == std::string::npos) {
      axis.values.push_back(item);
      continue;
    }
    if (axis.name != "k" && axis.name != "m") throw Error(where + ": a range a..b is for k and m only");
    const int lo = parse_int(item.substr(0, dots), where), hi = parse_int(item.substr(dots + 2), where);
    if (lo > hi) throw Error(where + ": empty range " + item);
    if (hi - lo > 1000) throw Error(where + ": range " + item + " has more than 1001 values");
    for (int v = lo; v <= hi; ++v) axis.values.push_back(std::to_string(v));
  }
  for (const auto& v : axis.values) {
    if (v.empty()) throw Error(where + ": an empty value in '" + values + "'");
    if (axis.name == "k" || axis.name == "m") (void)parse_int(v, where);
    if (axis.name == "by-region" && v != "no" && v != "yes") throw Error(where + ": expected no or yes, got '" + v + "'");
    if (axis.name == "robust") (void)regression::parse_fit_method(v);
  }
  return axis;
}

// One run: a method and, for knn / warp, its settings.
struct Configuration {
  const MethodInfo* method = nullptr;
  std::string name;
  std::optional<MethodParams> params;
};

bool parse_candidates(const std::string& text, const std::string& where) {
  if (text == "all") return false;
  if (text == "task") return true;
  throw Error(where + ": expected all or task, got '" + text + "'");
}

MethodParams base_params(const EvaluateArgs& a) {
  MethodParams p;
  p.k = a.k;
  p.average = parse_average(a.average);
  p.scheme = SimilarityScheme::parse(a.similarity);
  p.m = a.m;
  p.lengths = parse_length_source(a.lengths);
  p.formula = a.formula;
  p.fit = regression::parse_fit_method(a.robust);
  p.by_region = a.by_region;
  parse_coding(a.coding, p.coding);  // checked here, so a bad --coding fails before any work
  p.same_task = parse_candidates(a.candidates, "--candidates");
  return p;
}

// Every configuration: the baselines once, knn / warp once per combination of the swept values
// (warp takes no k or average, so those axes do not multiply it).
std::vector<Configuration> configurations(const EvaluateArgs& a, const std::vector<SweepAxis>& axes) {
  std::vector<std::string> method_names = a.methods;
  for (const auto& ax : axes)
    if (ax.name == "method") {
      if (!a.methods.empty()) throw Error("--sweep method and --method: give the methods once");
      method_names = ax.values;
    }
  // Every method by default; regression only with a formula (it has no default one).
  if (method_names.empty())
    for (const auto& m : prediction_methods())
      if (!m.uses_regression || !a.formula.empty()) method_names.push_back(m.name);
  std::vector<std::vector<std::string>> product{{}};  // "axis=value" lists
  for (const auto& ax : axes) {
    if (ax.name == "method") continue;
    std::vector<std::vector<std::string>> next;
    for (const auto& settings : product)
      for (const auto& v : ax.values) {
        next.push_back(settings);
        next.back().push_back(ax.name + "=" + v);
      }
    product = std::move(next);
  }
  const MethodParams base = base_params(a);
  std::vector<Configuration> out;
  for (const auto& name : method_names) {
    const MethodInfo& info = find_method(name);
    if (!info.uses_params) {
      out.push_back({&info, info.name, std::nullopt});
      continue;
    }
    for (const auto& settings : product) {
      MethodParams p = base;
      std::string label = info.name;
      for (const auto& s : settings) {
        const std::string axis = s.substr(0, s.find('=')), value = s.substr(s.find('=') + 1);
        if (!info.uses_k && (axis == "k" || axis == "average")) continue;
        const bool regression_axis = axis == "robust" || axis == "by-region" || axis == "formula";
        if (info.uses_regression ? axis == "similarity" : regression_axis) continue;
        label += " " + s;
        if (axis == "k") p.k = parse_int(value, "--sweep k");
        else if (axis == "m") p.m = parse_int(value, "--sweep m");
        else if (axis == "average") p.average = parse_average(value);
        else if (axis == "similarity") p.scheme = SimilarityScheme::parse(value);
        else if (axis == "robust") p.fit = regression::parse_fit_method(value);
        else if (axis == "by-region") p.by_region = value == "yes";
        else if (axis == "formula") p.formula = value;
        else if (axis == "coding") parse_coding(value, p.coding);
        else if (axis == "candidates") p.same_task = parse_candidates(value, "--sweep candidates");
      }
      if (!info.uses_k) p.k = 1;
      if (!info.uses_regression) {
        p.formula.clear();
        p.fit = regression::FitMethod::LeastSquares;
        p.by_region = false;
      }
      bool seen = false;
      for (const auto& c : out) seen = seen || (c.method == &info && c.name == label);
      if (!seen) out.push_back({&info, label, p});
    }
  }
  return out;
}

std::string joined(const std::vector<std::string>& v, const char* sep = ",") {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : sep) + x;
  return s;
}

std::string shell_quoted(const std::string& s) {
  if (!s.empty() && s.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_-+=./,:@%") == std::string::npos)
    return s;
  std::string q = "'";
  for (const char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

// The command as it ran, every effective choice spelled out (so it reproduces the report).
std::string canonical_command(const EvaluateArgs& a, bool with_settings, bool with_regression) {
  std::string c = "mopred evaluate --db " + shell_quoted(a.db);
  c += a.test.empty() ? " --cv " + a.cv : " --test " + shell_quoted(a.test);
  if (a.cv == "kfold") c += " --folds " + std::to_string(a.folds) + " --seed " + std::to_string(a.seed);
  if (!a.methods.empty()) c += " --method " + joined(a.methods);
  if (with_settings) {
    c += " --k " + std::to_string(a.k) + " --average " + a.average + " --similarity " + shell_quoted(a.similarity) +
         " --m " + std::to_string(a.m) + " --lengths " + a.lengths;
    if (a.coding != "polar+world") c += " --coding " + a.coding;
    if (a.candidates != "all") c += " --candidates " + a.candidates;
    if (!a.stature_model.empty()) c += " --stature-model " + shell_quoted(a.stature_model);
  }
  if (with_regression) {
    if (!a.formula.empty()) c += " --formula " + shell_quoted(a.formula);
    c += " --robust " + a.robust;
    if (a.by_region) c += " --by-region";
  }
  for (const auto& sw : a.sweeps) c += " --sweep " + shell_quoted(sw);
  c += " --task-key " + a.task_key;
  if (!a.markers.empty()) c += " --markers " + shell_quoted(joined(a.markers));
  if (a.samples != kDefaultGridSamples) c += " --samples " + std::to_string(a.samples);
  if (!a.linkage.empty()) c += " --linkage " + shell_quoted(a.linkage);
  if (!a.out_json.empty()) c += " --out-json " + shell_quoted(a.out_json);
  if (!a.out_md.empty()) c += " --out-md " + shell_quoted(a.out_md);
  if (!a.save_choice.empty()) c += " --save-choice " + shell_quoted(a.save_choice);
  return c;
}

// The covariates a regression formula may read besides stature, sex, subject, start and target
// (as `mopred regress`): the trial's labels, then the subject's attributes, age and mass_kg.
std::map<std::string, std::string> labels_of(const db::TrialRecord& row, const db::Subject& subject) {
  std::map<std::string, std::string> out;
  const auto add = [&out](const std::string& text) {
    const nlohmann::json o = nlohmann::json::parse(text, nullptr, false);
    if (!o.is_object()) return;
    for (const auto& [k, v] : o.items()) {
      if (out.count(k) != 0) continue;
      if (v.is_string()) out[k] = v.get<std::string>();
      else if (v.is_number() || v.is_boolean()) out[k] = v.dump();
    }
  };
  add(row.labels_json);
  add(subject.attributes_json);
  const auto number = [](double v) { return nlohmann::json(v).dump(); };
  if (subject.age && out.count("age") == 0) out["age"] = number(*subject.age);
  if (subject.mass_kg && out.count("mass_kg") == 0) out["mass_kg"] = number(*subject.mass_kg);
  if (row.to && out.count("to") == 0) out["to"] = *row.to;
  if (row.from && out.count("from") == 0) out["from"] = *row.from;
  if (row.task && out.count("task") == 0) out["task"] = *row.task;
  return out;
}

// Every trial of a database (`path`), all of one linkage (id, version returned).
std::vector<EvalTrial> load_trials(const std::string& path, const EvaluateArgs& a, std::string& linkage_id,
                                   int& linkage_version) {
  const auto d = db::Database::open(path, {.mode = db::OpenMode::read_only});
  const std::vector<db::TrialRecord> listed = d.list_trials();
  if (listed.empty()) throw Error(path + ": the database has no trials");
  linkage_id = listed.front().linkage_id;
  linkage_version = listed.front().linkage_version;
  for (const auto& t : listed)
    if (t.linkage_id != linkage_id || t.linkage_version != linkage_version)
      throw Error(path + ": trials of two linkages (" + linkage_id + " v" + std::to_string(linkage_version) + ", trial " +
                  std::to_string(t.id) + " " + t.linkage_id + " v" + std::to_string(t.linkage_version) +
                  "); evaluate needs one");
  std::map<std::string, std::optional<double>> statures;
  std::map<std::string, std::optional<std::string>> sexes;
  std::map<std::string, db::Subject> subjects;
  for (const auto& s : d.subjects()) {
    statures[s.id] = s.stature_m;
    sexes[s.id] = s.sex;
    subjects[s.id] = s;
  }
  std::vector<EvalTrial> trials;
  trials.reserve(listed.size());
  for (const auto& row : listed) {
    const std::string where = path + ": trial " + std::to_string(row.id) + " (" + row.source_file + ")";
    if (!row.subject_id || row.subject_id->empty())
      throw Error(where + " has no subject; evaluate needs one per trial (import with --meta or --subject)");
    std::string task;
    if (a.task_key == "from-to") {
      if (!row.from || !row.to)
        throw Error(where + " has no from/to labels; use --task-key task, or import with --meta giving from and to");
      task = *row.from + "->" + *row.to;
    } else {
      if (!row.task) throw Error(where + " has no task label; use --task-key from-to, or import with --meta giving task");
      task = *row.task;
    }
    db::TrialRecord full = d.load_trial(row.id);
    trials.push_back({row.id, *row.subject_id, task, statures[*row.subject_id], std::move(*full.motion),
                      sexes[*row.subject_id], labels_of(row, subjects[*row.subject_id])});
  }
  return trials;
}

// What the evaluation runs on: the trials of --db and, with --test, those of the test database
// after them (their ids offset by `test_offset` so that every id is unique), less exact copies of
// an earlier trial's marker data (their ids and the originals' in `left_out`).
struct LoadedSet {
  EvalSet set;
  std::vector<std::uint8_t> is_test;  ///< per trial (empty without --test)
  std::int64_t test_offset = 0;
  std::vector<std::pair<std::int64_t, std::int64_t>> left_out;
};

LoadedSet load_set(const EvaluateArgs& a) {
  std::string linkage_id, test_linkage;
  int linkage_version = 0, test_version = 0;
  std::vector<EvalTrial> trials = load_trials(a.db, a, linkage_id, linkage_version);
  std::vector<std::uint8_t> is_test;
  std::int64_t offset = 0;
  if (!a.test.empty()) {
    std::vector<EvalTrial> test = load_trials(a.test, a, test_linkage, test_version);
    if (test_linkage != linkage_id || test_version != linkage_version)
      throw Error(a.test + ": trials of linkage " + test_linkage + " v" + std::to_string(test_version) + "; " + a.db +
                  " holds " + linkage_id + " v" + std::to_string(linkage_version));
    std::int64_t max_id = 0;
    for (const auto& t : trials) max_id = std::max(max_id, t.id);
    for (offset = 10; offset <= max_id; offset *= 10) {
    }
    is_test.assign(trials.size(), 0);
    for (auto& t : test) {
      t.id += offset;
      trials.push_back(std::move(t));
      is_test.push_back(1);
    }
  }
  const std::string linkage_path = resolve_linkage(a.linkage.empty() ? linkage_id : a.linkage);
  io::LinkageFile lf = io::load_linkage(linkage_path);
  if (lf.linkage.id() != linkage_id || lf.linkage.version() != linkage_version)
    throw Error(linkage_path + ": linkage " + lf.linkage.id() + " v" + std::to_string(lf.linkage.version()) +
                "; the trials are of " + linkage_id + " v" + std::to_string(linkage_version) + " (give it with --linkage)");
  const std::vector<int> original = find_exact_duplicates(trials);
  std::vector<EvalTrial> kept;
  std::vector<std::uint8_t> kept_test;
  std::vector<std::pair<std::int64_t, std::int64_t>> left_out;
  for (std::size_t i = 0; i < trials.size(); ++i) {
    if (original[i] < 0) {
      kept.push_back(std::move(trials[i]));
      if (!is_test.empty()) kept_test.push_back(is_test[i]);
    } else {
      left_out.emplace_back(trials[i].id, trials[static_cast<std::size_t>(original[i])].id);
    }
  }
  return {EvalSet(std::move(lf.linkage), std::move(kept), a.samples), std::move(kept_test), offset, std::move(left_out)};
}

CrossValidation make_cv(const LoadedSet& loaded, const EvaluateArgs& a) {
  const EvalSet& set = loaded.set;
  if (!a.test.empty()) return CrossValidation::external_test(loaded.is_test);
  if (a.cv == "motion") return CrossValidation::leave_one_motion_out(set.size());
  if (a.cv == "kfold") return CrossValidation::k_fold(set.size(), a.folds, a.seed);
  std::vector<std::string> subjects;
  for (int i = 0; i < set.size(); ++i) subjects.push_back(set.trial(i).subject);
  return CrossValidation::leave_one_subject_out(subjects);
}

void progress_bar(int done, int total, const std::string& method) {
  constexpr int width = 30;
  const int filled = total ? static_cast<int>(static_cast<long long>(done) * width / total) : width;
  std::cerr << "\r\033[K[" << std::string(static_cast<std::size_t>(filled), '#')
            << std::string(static_cast<std::size_t>(width - filled), ' ') << "] " << done << "/" << total << " " << method
            << std::flush;
}

std::string cm(double m) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(2) << 100.0 * m << " cm";
  return s.str();
}

void run_evaluate(EvaluateArgs& a) {
  if (!a.test.empty() && !a.cv.empty())
    throw Error("--test and --cv: an external test predicts the test database from --db; give one of them");
  if (a.test.empty() && a.cv.empty()) throw Error("--cv (motion, subject or kfold) or --test DB2 is required");
  if (a.test.empty() && a.cv != "motion" && a.cv != "subject" && a.cv != "kfold")
    throw Error("--cv: expected motion, subject or kfold, got '" + a.cv + "'");
  if (a.task_key != "from-to" && a.task_key != "task")
    throw Error("--task-key: expected from-to or task, got '" + a.task_key + "'");
  std::vector<SweepAxis> axes;
  for (const auto& sw : a.sweeps) {
    axes.push_back(parse_sweep(sw));
    for (std::size_t i = 0; i + 1 < axes.size(); ++i)
      if (axes[i].name == axes.back().name) throw Error("--sweep " + axes.back().name + " is given twice");
  }
  if (!a.formula.empty()) (void)formula_covariates(a.formula);  // a formula that does not parse, at once
  const std::vector<Configuration> configs = configurations(a, axes);
  bool with_settings = false, with_regression = false;
  for (const auto& c : configs) {
    with_settings = with_settings || c.params.has_value();
    with_regression = with_regression || c.method->uses_regression;
  }
  if (!with_regression && (!a.formula.empty() || a.robust != "none" || a.by_region))
    throw Error("--formula, --robust and --by-region are for the regression method (--method regression)");
  for (const auto& ax : axes)
    if (!with_regression && (ax.name == "robust" || ax.name == "by-region" || ax.name == "formula"))
      throw Error("--sweep " + ax.name + " is for the regression method (--method regression)");
  (void)regression::parse_fit_method(a.robust);
  const bool method_swept = std::any_of(axes.begin(), axes.end(), [](const SweepAxis& ax) { return ax.name == "method"; });
  if (a.methods.empty() && !method_swept)  // spelled out in the report's command
    for (const auto& c : configs)
      if (std::find(a.methods.begin(), a.methods.end(), c.method->name) == a.methods.end())
        a.methods.push_back(c.method->name);
  const bool choosable = std::any_of(configs.begin(), configs.end(),
                                     [](const Configuration& c) { return c.params && !c.method->uses_regression; });
  if (!a.save_choice.empty() && !choosable)
    throw Error("--save-choice: no knn or warp configuration is evaluated, so there is nothing to choose (a "
                "regression configuration is never a choice: mopred predict --choice has no model for it)");

  const LoadedSet loaded = load_set(a);
  const EvalSet& set = loaded.set;
  const auto& left_out = loaded.left_out;
  const ErrorMetric metric{a.markers, a.samples};
  const CrossValidation cv = make_cv(loaded, a);
  // The natural variation of the data predicted (external test: of the test trials only).
  const NaturalVariation nv = natural_variation(set, metric, loaded.is_test);

  // Lengths from stature need a model: the given file, else the shipped ANSUR II model.
  std::optional<StatureModel> model;
  std::string lengths_text = "measured (per trial, median over frames)";
  if (with_settings && a.lengths == "stature") {
    const std::string path =
        a.stature_model.empty() ? shipped_stature_model(set.linkage().id()) : a.stature_model;
    model = io::load_stature_model(path);
    lengths_text = "from stature: stature model " + path + " (" + model->source() + ")";
  } else if (!a.stature_model.empty()) {
    throw Error("--stature-model is for --lengths stature");
  }
  MethodContext context(set, model ? &*model : nullptr);
  // Regression settings checked on the data before anything runs (formula, covariates, labels).
  for (const auto& c : configs)
    if (c.method->uses_regression) check_regression_params(set, *c.params, model ? &*model : nullptr);

  std::vector<std::string> marker_names;
  for (const int m : set.metric_markers(metric)) marker_names.push_back(set.linkage().marker_name(m));
  const std::string task_label = a.task_key == "from-to" ? "from->to" : "task";
  std::cout << "data: " << a.db << ", " << set.size() << " trials, " << set.subjects().size() << " subjects, "
            << set.tasks().size() << " task keys (" << task_label << "), linkage " << set.linkage().id() << " v"
            << set.linkage().version() << "\n";
  if (!left_out.empty())
    std::cout << "left out: " << left_out.size() << " trials whose marker data are an exact copy of another trial's (e.g. trial "
              << left_out.front().first << " = trial " << left_out.front().second << ")\n";
  if (!a.test.empty()) {
    const auto tests = std::count(loaded.is_test.begin(), loaded.is_test.end(), std::uint8_t{1});
    std::cout << "external test: " << tests << " trials of " << a.test << " predicted from the " << set.size() - tests
              << " of " << a.db << " (test trial ids in the reports: the test database's id + " << loaded.test_offset
              << ")\n";
  }
  std::cout << "cross-validation: " << cv_scheme_name(cv.scheme()) << ", " << cv.fold_count() << " folds\n";
  std::cout << "error: mean distance over " << joined(marker_names, ", ") << " and " << a.samples << " samples\n";
  if (with_settings) {
    const std::string who = with_regression ? "knn / warp / regression" : "knn / warp";
    std::cout << "segment lengths given to " << who << ": " << lengths_text << "\n";
  }
  if (nv.summary)
    std::cout << "natural variation: " << nv.summary->count << " replicate pairs, median " << cm(nv.summary->median) << "\n";
  else
    std::cout << "natural variation: no replicate pairs\n";

  const bool show_progress = a.progress || ::isatty(STDERR_FILENO) == 1;
  std::vector<io::MethodEvaluation> results;
  std::vector<std::pair<std::int64_t, std::string>> not_encoded;
  std::set<int> encoded_m;
  const MethodParams no_params;  // the methods without settings ignore it; its coding is the default
  for (std::size_t ci = 0; ci < configs.size(); ++ci) {
    const Configuration& c = configs[ci];
    const std::string label =
        configs.size() > 1 ? "[" + std::to_string(ci + 1) + "/" + std::to_string(configs.size()) + "] " + c.name : c.name;
    const Predict predict = c.method->make(context, c.params ? *c.params : no_params);
    if (c.params && encoded_m.insert(c.params->m).second) {
      const auto& un = context.descriptors(c.params->m, c.params->coding).unencoded();
      not_encoded.insert(not_encoded.end(), un.begin(), un.end());
      if (!un.empty())
        std::cout << "not encoded with m = " << c.params->m << ": " << un.size()
                  << " trials (never a neighbour), e.g. trial " << un.front().first << ": " << un.front().second << "\n";
    }
    EvalOptions options;
    if (show_progress) options.progress = [&](int done, int total) { progress_bar(done, total, label); };
    EvalResult r = evaluate(set, cv, predict, nv, options);
    if (show_progress) std::cerr << "\r\033[K" << std::flush;
    std::cout << c.name << ": " << r.errors.size() << " predicted, " << r.failures.size() << " failed";
    if (r.summary)
      std::cout << ", median " << cm(r.summary->median) << " (quartiles " << cm(r.summary->q1) << " to "
                << cm(r.summary->q3) << "), mean " << cm(r.summary->mean);
    if (r.ratio) std::cout << ", median / natural variation " << std::fixed << std::setprecision(2) << *r.ratio;
    std::cout << "\n";
    if (!r.failures.empty())
      std::cerr << "mopred evaluate: warning: " << c.name << " failed on " << r.failures.size() << " trials, e.g. trial "
                << r.failures.front().trial_id << ": " << r.failures.front().message << "\n";
    results.push_back({c.name, c.method->description, std::move(r), c.method->name, c.params});
  }
  const std::optional<std::size_t> best = io::best_configuration(results);
  if (best && configs.size() > 1) {
    const auto& b = results[*best];
    std::cout << "best by cross-validated median error: " << b.name << " (median " << cm(b.result.summary->median);
    if (b.result.ratio) std::cout << ", " << std::fixed << std::setprecision(2) << *b.result.ratio << " x natural variation";
    std::cout << ")\n";
  }

  const std::string command = canonical_command(a, with_settings, with_regression);
  const io::EvaluationContext report_context{command,     a.db,   task_label, lengths_text, left_out,
                                             not_encoded, a.test, a.test.empty() ? 0 : loaded.test_offset};
  if (!a.out_json.empty()) {
    io::write_text_file(a.out_json, io::evaluation_report_json(report_context, set, cv, nv, results));
    std::cout << "report written to " << a.out_json << "\n";
  }
  if (!a.out_md.empty()) {
    io::write_text_file(a.out_md, io::evaluation_report_markdown(report_context, set, cv, nv, results));
    std::cout << "report written to " << a.out_md << "\n";
  }
  if (!a.save_choice.empty()) {
    if (!best) throw Error("--save-choice: every configuration with settings failed on every trial; nothing chosen");
    if (coding_name(results[*best].params->coding) != coding_name(no_params.coding) || results[*best].params->same_task)
      throw Error("--save-choice: the best configuration (" + results[*best].name +
                  ") uses a descriptor coding or a task restriction that mopred predict --choice does not apply; "
                  "evaluate without --coding / --candidates to save a choice");
    const auto& b = results[*best];
    io::MethodChoice choice{parse_method(b.method), *b.params, command, a.db, cv_scheme_name(cv.scheme()),
                            b.result.summary->median, b.result.ratio};
    io::write_text_file(a.save_choice, io::method_choice_to_json(choice));
    std::cout << "choice written to " << a.save_choice << " (" << b.name << ")\n";
  }
}

}  // namespace

void add_evaluate(CLI::App& app, int& exit_code) {
  auto a = std::make_shared<EvaluateArgs>();
  std::string known;
  for (const auto& m : prediction_methods()) known += (known.empty() ? "" : ", ") + m.name;
  CLI::App* cmd = app.add_subcommand(
      "evaluate", "Cross-validated prediction error against the observed motions, with the natural variation");
  cmd->add_option("--db", a->db, "database file")->required();
  cmd->add_option("--cv", a->cv, "motion (leave one motion out), subject (leave one subject out) or kfold");
  cmd->add_option("--test", a->test,
                  "external validation: predict every trial of this database from those of --db (instead of --cv)");
  cmd->add_option("--folds", a->folds, "number of folds (kfold)")->capture_default_str();
  cmd->add_option("--seed", a->seed, "shuffle seed (kfold)")->capture_default_str();
  cmd->add_option("--method", a->methods, "methods, comma-separated (" + known + "; default: all)")->delimiter(',');
  cmd->add_option("--k", a->k, "knn: neighbours")->capture_default_str();
  cmd->add_option("--average", a->average, "knn: median (weighted, the paper's) or mean")->capture_default_str();
  cmd->add_option("--similarity", a->similarity, "knn / warp: similarity scheme (docs/prediction.md)")
      ->capture_default_str();
  cmd->add_option("--m", a->m, "knn / warp: B-spline coefficients per descriptor curve")->capture_default_str();
  cmd->add_option("--coding", a->coding,
                  "knn / warp: descriptor coding, radial+normals: polar+world (the paper's), vector+world, "
                  "polar+transport or vector+transport (docs/descriptors.md)")
      ->capture_default_str();
  cmd->add_option("--candidates", a->candidates,
                  "knn / warp: all training motions (ranked by the similarity) or only those of the query's task key")
      ->capture_default_str();
  cmd->add_option("--lengths", a->lengths,
                  "knn / warp: the held-out subject's segment lengths: measured (on the trial) or stature "
                  "(stature model at the subject's stature)")
      ->capture_default_str();
  cmd->add_option("--stature-model", a->stature_model,
                  "stature model file for --lengths stature (default: the shipped ANSUR II model of the linkage)");
  cmd->add_option("--formula", a->formula,
                  "regression: the model formula, as mopred regress --model (e.g. 'target_x + target_y + target_z'); "
                  "adds regression to the default methods");
  cmd->add_option("--robust", a->robust, "regression: none (least squares), huber or bisquare")->capture_default_str();
  cmd->add_flag("--by-region", a->by_region,
                "regression: one model per experimental target (the trials' to labels), as mopred regress");
  cmd->add_option("--sweep", a->sweeps,
                  "vary a setting of knn / warp / regression: k=1..15,20,30, average=median,mean, similarity=S1,S2, "
                  "m=6,8,10, method=knn,warp, robust=none,huber, by-region=no,yes, formula=F1,F2 (repeatable: every "
                  "combination is run)");
  cmd->add_option("--save-choice", a->save_choice,
                  "write the best configuration (lowest median error) as JSON for mopred predict --choice");
  cmd->add_flag("--progress", a->progress, "progress bar on stderr even when it is not a terminal");
  cmd->add_option("--markers", a->markers, "markers that count, comma-separated (default: all)")->delimiter(',');
  cmd->add_option("--task-key", a->task_key, "what makes two trials the same task: from-to (labels from, to) or task")
      ->capture_default_str();
  cmd->add_option("--samples", a->samples, "samples of the normalised-time grid")->capture_default_str();
  cmd->add_option("--linkage", a->linkage, "linkage id or file (default: the trials' linkage id)");
  cmd->add_option("--out-json", a->out_json, "JSON report: every prediction's error");
  cmd->add_option("--out-md", a->out_md, "Markdown report");
  cmd->callback([a, &exit_code] { exit_code = run_reporting("evaluate", [&] { run_evaluate(*a); }); });
}

}  // namespace mopred::cli
