// JSON and Markdown reports of an evaluation. See include/mopred/io/evaluation_report.hpp.
#include "mopred/io/evaluation_report.hpp"

#include <algorithm>
#include <cstdio>
#include <nlohmann/json.hpp>

namespace mopred::io {
namespace {

using nlohmann::json;

std::vector<std::string> metric_marker_names(const EvalSet& set, const ErrorMetric& metric) {
  std::vector<std::string> names;
  for (const int m : set.metric_markers(metric)) names.push_back(set.linkage().marker_name(m));
  return names;
}

json summary_json(const std::optional<Summary>& s) {
  if (!s) return nullptr;
  return {{"count", s->count}, {"min_m", s->min},       {"q1_m", s->q1},    {"median_m", s->median},
          {"q3_m", s->q3},     {"max_m", s->max},       {"mean_m", s->mean}};
}

json optional_json(const std::optional<double>& v) { return v ? json(*v) : json(nullptr); }

std::string cv_text(const CrossValidation& cv) {
  std::string s = std::string(cv_scheme_name(cv.scheme())) + ", " + std::to_string(cv.fold_count()) + " folds";
  if (cv.scheme() == CvScheme::k_fold) s += ", seed " + std::to_string(cv.seed());
  return s;
}

std::string joined(const std::vector<std::string>& v, const char* sep = ", ") {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : sep) + x;
  return s;
}

std::string cm(double metres) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f", 100.0 * metres);
  return buf;
}

std::string fixed2(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f", v);
  return buf;
}

json params_json(const std::optional<MethodParams>& p) {
  if (!p) return nullptr;
  json j = {{"k", p->k},
            {"average", average_name(p->average)},
            {"similarity", p->scheme.name()},
            {"m", p->m},
            {"segment_lengths", length_source_name(p->lengths)},
            {"coding", coding_name(p->coding)},
            {"candidates", p->same_task ? "task" : "all"}};
  if (!p->formula.empty()) {
    j["formula"] = p->formula;
    j["fit"] = regression::fit_method_name(p->fit);
    j["by_region"] = p->by_region;
  }
  return j;
}

std::string params_text(const MethodParams& p) {
  if (!p.formula.empty())
    return "formula '" + p.formula + "', fit " + regression::fit_method_name(p.fit) + (p.by_region ? ", by region" : "") +
           ", m " + std::to_string(p.m) + ", segment lengths " + length_source_name(p.lengths) + ", coding " +
           coding_name(p.coding) + " (refitted on every fold's training motions)";
  return "k " + std::to_string(p.k) + ", average " + average_name(p.average) + ", similarity " + p.scheme.name() +
         ", m " + std::to_string(p.m) + ", segment lengths " + length_source_name(p.lengths) + ", coding " +
         coding_name(p.coding) + ", candidates " + (p.same_task ? "same task" : "all");
}

std::string method_of(const MethodEvaluation& m) { return m.method.empty() ? m.name : m.method; }

}  // namespace

std::optional<std::size_t> best_configuration(std::span<const MethodEvaluation> methods) {
  std::optional<std::size_t> best;
  for (std::size_t i = 0; i < methods.size(); ++i) {
    const auto& s = methods[i].result.summary;
    if (!methods[i].params || !s || !methods[i].params->formula.empty()) continue;  // knn / warp only
    if (!best) {
      best = i;
      continue;
    }
    const Summary& b = *methods[*best].result.summary;
    if (s->median < b.median || (s->median == b.median && s->mean < b.mean)) best = i;
  }
  return best;
}

std::string evaluation_report_json(const EvaluationContext& context, const EvalSet& set, const CrossValidation& cv,
                                   const NaturalVariation& nv, std::span<const MethodEvaluation> methods) {
  json doc;
  doc["format"] = "mopred-evaluation";
  doc["format_version"] = 1;
  doc["command"] = context.command;
  doc["database"] = context.database;
  doc["linkage"] = {{"id", set.linkage().id()}, {"version", set.linkage().version()}};
  doc["task_key"] = context.task_key;
  doc["segment_lengths"] = context.segment_lengths;
  json left_out = json::array();
  for (const auto& [trial, original] : context.left_out_duplicates)
    left_out.push_back({{"trial", trial}, {"duplicate_of", original}});
  json not_encoded = json::array();
  for (const auto& [trial, reason] : context.not_encoded) not_encoded.push_back({{"trial", trial}, {"reason", reason}});
  doc["data"] = {{"trials", set.size()}, {"subjects", set.subjects()}, {"tasks", set.tasks()},
                 {"left_out_duplicates", std::move(left_out)}, {"not_encoded", std::move(not_encoded)}};
  doc["test"] = context.test_database.empty()
                    ? json(nullptr)
                    : json{{"database", context.test_database}, {"trial_id_offset", context.test_id_offset}};
  doc["metric"] = {{"markers", metric_marker_names(set, nv.metric)},
                   {"grid_samples", nv.metric.samples},
                   {"definition", "mean over markers and grid samples of the 3D distance (m) between the time-normalised "
                                  "(linear interpolation) prediction and observed motion"}};
  doc["cv"] = {{"scheme", cv_scheme_name(cv.scheme())},
               {"folds", cv.fold_count()},
               {"seed", cv.scheme() == CvScheme::k_fold ? json(cv.seed()) : json(nullptr)}};
  json pairs = json::array();
  for (const auto& p : nv.pairs)
    pairs.push_back({{"trial_a", set.trial(p.a).id},
                     {"trial_b", set.trial(p.b).id},
                     {"subject", set.trial(p.a).subject},
                     {"task", set.trial(p.a).task},
                     {"distance_m", p.distance_m}});
  doc["natural_variation"] = {{"summary", summary_json(nv.summary)}, {"pairs", std::move(pairs)}};
  json ms = json::array();
  for (const auto& m : methods) {
    json preds = json::array(), fails = json::array();
    for (const auto& e : m.result.errors)
      preds.push_back({{"trial", e.trial_id}, {"subject", e.subject}, {"task", e.task}, {"fold", e.fold}, {"error_m", e.error_m}});
    for (const auto& f : m.result.failures)
      fails.push_back({{"trial", f.trial_id}, {"subject", f.subject}, {"task", f.task}, {"fold", f.fold}, {"message", f.message}});
    ms.push_back({{"name", m.name},
                  {"method", method_of(m)},
                  {"description", m.description},
                  {"params", params_json(m.params)},
                  {"summary", summary_json(m.result.summary)},
                  {"ratio_to_natural_variation", optional_json(m.result.ratio)},
                  {"predictions", std::move(preds)},
                  {"failures", std::move(fails)}});
  }
  doc["methods"] = std::move(ms);
  doc["best"] = nullptr;
  if (const auto b = best_configuration(methods)) {
    const MethodEvaluation& m = methods[*b];
    doc["best"] = {{"name", m.name},
                   {"method", method_of(m)},
                   {"params", params_json(m.params)},
                   {"median_m", m.result.summary->median},
                   {"ratio_to_natural_variation", optional_json(m.result.ratio)}};
  }
  return doc.dump(2) + "\n";
}

std::string evaluation_report_markdown(const EvaluationContext& context, const EvalSet& set, const CrossValidation& cv,
                                       const NaturalVariation& nv, std::span<const MethodEvaluation> methods) {
  std::string md = "# mopred evaluation\n\n";
  md += "- command: `" + context.command + "`\n";
  md += "- data: `" + context.database + "`: " + std::to_string(set.size()) + " trials, " +
        std::to_string(set.subjects().size()) + " subjects (" + joined(set.subjects()) + "), " +
        std::to_string(set.tasks().size()) + " task keys (" + context.task_key + "), linkage " + set.linkage().id() +
        " v" + std::to_string(set.linkage().version()) + "\n";
  if (!context.left_out_duplicates.empty()) {
    md += "- left out: " + std::to_string(context.left_out_duplicates.size()) +
          " trials whose marker data are an exact copy of another trial's (";
    for (std::size_t i = 0; i < context.left_out_duplicates.size(); ++i) {
      if (i == 3) {
        md += ", ...";
        break;
      }
      md += (i ? ", " : "") + std::string("trial ") + std::to_string(context.left_out_duplicates[i].first) + " = " +
            std::to_string(context.left_out_duplicates[i].second);
    }
    md += ")\n";
  }
  if (!context.not_encoded.empty())
    md += "- not encoded (never a neighbour of knn / warp): " + std::to_string(context.not_encoded.size()) +
          " trials, e.g. trial " + std::to_string(context.not_encoded.front().first) + ": " +
          context.not_encoded.front().second + "\n";
  if (!context.test_database.empty())
    md += "- external test: every trial of `" + context.test_database + "` predicted from those of `" +
          context.database + "` (test trial ids here: the test database's id + " +
          std::to_string(context.test_id_offset) + "); the natural variation is the test trials'\n";
  md += "- cross-validation: " + cv_text(cv) + "\n";
  md += "- error: mean 3D distance over the markers " + joined(metric_marker_names(set, nv.metric)) + " and " +
        std::to_string(nv.metric.samples) +
        " samples of normalised time (linear interpolation), prediction against the observed motion\n";
  md += "- segment lengths given to the methods: " + context.segment_lengths + "\n\n";
  md += "## Natural variation\n\n";
  if (nv.summary) {
    const Summary& s = *nv.summary;
    md += std::to_string(s.count) + " replicate pairs (same subject, same task key): median **" + cm(s.median) +
          " cm** (quartiles " + cm(s.q1) + " to " + cm(s.q3) + " cm, mean " + cm(s.mean) + " cm).\n\n";
  } else {
    md += "No replicate pairs (no subject performed a task twice): no natural variation, no ratio.\n\n";
  }
  md += "## Prediction error\n\n";
  md += "| method | predicted | failed | median (cm) | q1 (cm) | q3 (cm) | mean (cm) | median / natural variation |\n";
  md += "|---|---|---|---|---|---|---|---|\n";
  for (const auto& m : methods) {
    const auto& r = m.result;
    md += "| " + m.name + " | " + std::to_string(r.errors.size()) + " | " + std::to_string(r.failures.size()) + " | ";
    if (r.summary) md += cm(r.summary->median) + " | " + cm(r.summary->q1) + " | " + cm(r.summary->q3) + " | " + cm(r.summary->mean);
    else md += "- | - | - | -";
    md += " | " + (r.ratio ? fixed2(*r.ratio) : std::string("-")) + " |\n";
  }
  md += "\n";
  if (const auto b = best_configuration(methods)) {
    const MethodEvaluation& m = methods[*b];
    md += "**Best by cross-validated median error** (knn / warp): **" + m.name + "**, " +
          cm(m.result.summary->median) + " cm" + (m.result.ratio ? " = " + fixed2(*m.result.ratio) + " x" : std::string()) +
          " the natural variation.\n\n";
  }
  std::vector<std::string> described;
  for (const auto& m : methods) {
    const std::string method = method_of(m);
    if (std::find(described.begin(), described.end(), method) != described.end()) continue;
    described.push_back(method);
    md += "- " + method + ": " + m.description + "\n";
  }
  for (const auto& m : methods)
    if (m.params) md += "- " + m.name + " settings: " + params_text(*m.params) + "\n";
  constexpr std::size_t kListed = 20;
  for (const auto& m : methods) {
    if (m.result.failures.empty()) continue;
    md += "\n" + m.name + " failed on " + std::to_string(m.result.failures.size()) +
          " trials (counted, left out of its summary; all in the JSON report):\n\n";
    for (std::size_t i = 0; i < m.result.failures.size() && i < kListed; ++i) {
      const auto& f = m.result.failures[i];
      md += "- trial " + std::to_string(f.trial_id) + " (" + f.subject + ", " + f.task + "): " + f.message + "\n";
    }
    if (m.result.failures.size() > kListed)
      md += "- ... and " + std::to_string(m.result.failures.size() - kListed) + " more\n";
  }
  return md;
}

}  // namespace mopred::io
