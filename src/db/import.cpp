#include "mopred/db/import.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "mopred/db/sha256.hpp"
#include "mopred/io/json_util.hpp"
#include "mopred/io/marker_map_json.hpp"
#include "mopred/io/read_motion.hpp"
#include "mopred/motion/frame_range.hpp"
#include "mopred/motion/placement.hpp"

namespace mopred::db {
namespace fs = std::filesystem;
namespace {

std::string normal_key(const fs::path& p) {
  return fs::weakly_canonical(fs::absolute(p)).lexically_normal().generic_string();
}

/// Splits one CSV record (RFC 4180 quoting, no embedded line breaks).
std::vector<std::string> split_csv(const std::string& line, const std::string& file, std::size_t lineno) {
  std::vector<std::string> out;
  std::string cur;
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char ch = line[i];
    if (quoted) {
      if (ch == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        cur += '"';
        ++i;
      } else if (ch == '"') {
        quoted = false;
      } else {
        cur += ch;
      }
    } else if (ch == '"') {
      quoted = true;
    } else if (ch == ',') {
      out.push_back(cur);
      cur.clear();
    } else {
      cur += ch;
    }
  }
  if (quoted) throw Error(file + ": line " + std::to_string(lineno) + ": unterminated quoted field");
  out.push_back(cur);
  for (auto& s : out) {
    const auto b = s.find_first_not_of(" \t");
    const auto e = s.find_last_not_of(" \t");
    s = b == std::string::npos ? std::string() : s.substr(b, e - b + 1);
  }
  return out;
}

std::optional<double> parse_double(const std::string& s, const std::string& what) {
  if (s.empty()) return std::nullopt;
  double v = 0;
  const auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || p != s.data() + s.size() || !std::isfinite(v))
    throw Error(what + ": expected a number, got '" + s + "'");
  return v;
}

std::optional<int> parse_int(const std::string& s, const std::string& what) {
  if (s.empty()) return std::nullopt;
  int v = 0;
  const auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || p != s.data() + s.size()) throw Error(what + ": expected an integer, got '" + s + "'");
  return v;
}

std::string get(const std::map<std::string, std::string>& row, const char* key) {
  const auto it = row.find(key);
  return it == row.end() ? std::string() : it->second;
}

}  // namespace

MetaTable MetaTable::load(const std::string& csv_path) {
  MetaTable t;
  t.path_ = csv_path;
  t.dir_ = normal_key(fs::path(csv_path).parent_path().empty() ? fs::path(".") : fs::path(csv_path).parent_path());
  std::ifstream in(csv_path);
  if (!in) throw Error(csv_path + ": cannot open metadata CSV");
  std::string line;
  std::vector<std::string> header;
  std::size_t lineno = 0;
  std::size_t file_col = 0;
  while (std::getline(in, line)) {
    ++lineno;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    auto fields = split_csv(line, csv_path, lineno);
    if (header.empty()) {
      header = std::move(fields);
      const auto it = std::find(header.begin(), header.end(), "file");
      if (it == header.end()) throw Error(csv_path + ": line 1: expected a column named 'file'");
      file_col = static_cast<std::size_t>(it - header.begin());
      continue;
    }
    if (fields.size() != header.size())
      throw Error(csv_path + ": line " + std::to_string(lineno) + ": " + std::to_string(fields.size()) +
                  " fields, expected " + std::to_string(header.size()) + " as in the header");
    std::map<std::string, std::string> row;
    for (std::size_t i = 0; i < header.size(); ++i)
      if (i != file_col) row[header[i]] = fields[i];
    if (fields[file_col].empty()) throw Error(csv_path + ": line " + std::to_string(lineno) + ": empty 'file'");
    const std::string key = (fs::path(t.dir_) / fs::path(fields[file_col])).lexically_normal().generic_string();
    if (!t.rows_.emplace(key, std::move(row)).second)
      throw Error(csv_path + ": line " + std::to_string(lineno) + ": file '" + fields[file_col] + "' listed twice");
  }
  if (header.empty()) throw Error(csv_path + ": empty metadata CSV (expected a header line with a 'file' column)");
  return t;
}

const std::map<std::string, std::string>* MetaTable::find(const std::string& motion_path) const {
  const auto it = rows_.find(normal_key(motion_path));
  return it == rows_.end() ? nullptr : &it->second;
}

MarkerMap identity_map(const Linkage& linkage) {
  MarkerMap m;
  m.id = "identity";
  m.linkage_id = linkage.id();
  m.description = "each linkage marker from the source label of the same name";
  for (int i = 0; i < linkage.marker_count(); ++i)
    m.markers.push_back({linkage.marker_name(i), MarkerSource{{linkage.marker_name(i)}, {1.0}}});
  return m;
}

std::optional<std::string> find_default_map(const std::string& maps_dir, const Linkage& linkage) {
  std::error_code ec;
  if (!fs::is_directory(maps_dir, ec)) return std::nullopt;
  std::vector<std::string> found;
  for (const auto& e : fs::directory_iterator(maps_dir)) {
    if (e.path().extension() != ".json") continue;
    try {
      if (io::load_marker_map(e.path().string()).linkage_id == linkage.id()) found.push_back(e.path().string());
    } catch (const Error&) {
      // not a readable map: not a candidate
    }
  }
  std::sort(found.begin(), found.end());
  if (found.size() > 1) {
    std::string list;
    for (const auto& f : found) list += " " + f;
    throw Error("several marker maps for linkage " + linkage.id() + " in " + maps_dir + ":" + list +
                "; choose one with --map");
  }
  if (found.empty()) return std::nullopt;
  return found.front();
}

std::string clean_report_json(const CleanReport& r) {
  nlohmann::json j;
  j["source_frames"] = r.source_frames;
  j["source_rate_hz"] = r.source_rate_hz;
  j["trimmed_leading"] = r.trimmed_leading;
  j["trimmed_trailing"] = r.trimmed_trailing;
  j["filled"] = nlohmann::json::array();
  for (const auto& g : r.filled)
    j["filled"].push_back({{"marker", g.marker}, {"first_frame", g.first_frame}, {"frames", g.frames}});
  j["discarded"] = r.discarded;
  j["reason"] = r.reason;
  j["resampled_hz"] = r.resampled_hz;
  return j.dump();
}

TrialRecord make_trial(const Motion& motion, const CleanReport& report, const Linkage& linkage,
                       const std::string& source_file, const std::string& sha256) {
  TrialRecord t;
  const int end = linkage.chains().front().markers.back();
  t.end_marker = linkage.marker_name(end);
  const auto col = [&] {
    for (int m = 0; m < motion.marker_count(); ++m)
      if (motion.markers()[static_cast<std::size_t>(m)] == t.end_marker) return m;
    throw Error(source_file + ": the motion lacks the end marker " + t.end_marker);
  }();
  t.start = motion.at(0, col);
  t.target = motion.at(motion.frame_count() - 1, col);
  t.linkage_id = linkage.id();
  t.linkage_version = linkage.version();
  t.source_file = source_file;
  t.source_sha256 = sha256;
  t.clean_report_json = clean_report_json(report);
  t.rate_hz = motion.rate_hz();
  t.frame_count = motion.frame_count();
  t.marker_names = motion.markers();
  t.motion = motion;
  return t;
}

FileOutcome import_file(Database& db, const std::string& path, const ImportSettings& s) {
  FileOutcome out;
  out.file = path;
  try {
    FileRecord fr;
    fr.source_file = path;
    fr.source_sha256 = sha256_file(path);
    fr.map_id = s.map.id;
    fr.map_sha256 = s.map_sha256;
    fr.linkage_id = s.linkage.id();
    fr.linkage_version = s.linkage.version();
    fr.options_json = nlohmann::json{{"max_gap_s", s.clean.max_gap_s}, {"resample_hz", s.clean.resample_hz},
                                     {"min_frames", s.clean.min_frames}}.dump();
    if (s.place) {
      nlohmann::json o = nlohmann::json::parse(fr.options_json);
      o["place"] = {(*s.place)[0], (*s.place)[1], (*s.place)[2]};
      fr.options_json = o.dump();
    }
    if (db.find_import(fr)) {
      out.status = FileStatus::already_imported;
      return out;
    }

    // Metadata first: a file missing from the CSV is an error before any reading.
    const std::map<std::string, std::string>* row = nullptr;
    if (s.meta) {
      row = s.meta->find(path);
      if (!row) throw Error("not listed in the metadata CSV " + s.meta->path() + " (column 'file')");
    }
    std::vector<Subject> subjects;
    std::optional<std::string> subject_id = s.subject_id;
    if (!subject_id && row && !get(*row, "subject").empty()) subject_id = get(*row, "subject");
    if (subject_id) {
      Subject sub;
      sub.id = *subject_id;
      sub.stature_m = s.stature_m;
      if (row) {
        const std::string where = s.meta->path() + ": " + path;
        if (!sub.stature_m) sub.stature_m = parse_double(get(*row, "stature_m"), where + ": stature_m");
        if (!sub.stature_m) sub.stature_m = parse_double(get(*row, "stature"), where + ": stature");
        if (!get(*row, "sex").empty()) sub.sex = get(*row, "sex");
        sub.age = parse_double(get(*row, "age"), where + ": age");
        sub.mass_kg = parse_double(get(*row, "mass_kg"), where + ": mass_kg");
      }
      if (sub.stature_m && !(*sub.stature_m > 0))
        throw Error("stature " + std::to_string(*sub.stature_m) + " m is not positive");
      subjects.push_back(sub);
    } else if (s.stature_m) {
      throw Error("--stature needs --subject");
    }

    RawMotion raw = io::read_motion(path);
    out.warnings = raw.warnings;
    // A frame range of the file (metadata columns first_frame, last_frame; 0-based, inclusive).
    if (row && (!get(*row, "first_frame").empty() || !get(*row, "last_frame").empty())) {
      const std::string where = s.meta->path() + ": " + path;
      raw = cut_frames(raw, parse_int(get(*row, "first_frame"), where + ": first_frame"),
                       parse_int(get(*row, "last_frame"), where + ": last_frame"), path);
    }
    const RawMotion mapped = apply_marker_map(raw, s.map, s.linkage);
    const CleanResult cleaned = clean_motion(mapped, s.clean);

    std::vector<TrialRecord> trials;
    std::vector<DiscardRecord> discards;
    if (!cleaned.motion) {
      discards.push_back({0, cleaned.report.reason, clean_report_json(cleaned.report)});
      out.discard_reasons.push_back(cleaned.report.reason);
    } else {
      const Motion motion =
          s.place ? place_at_origin(*cleaned.motion, (*s.place)[0], (*s.place)[1], (*s.place)[2]) : *cleaned.motion;
      TrialRecord t = make_trial(motion, cleaned.report, s.linkage, path, fr.source_sha256);
      t.subject_id = subject_id;
      t.warnings = raw.warnings;
      if (row) {
        const std::string where = s.meta->path() + ": " + path;
        nlohmann::json labels = nlohmann::json::object();
        for (const auto& [k, v] : *row) labels[k] = v;
        t.labels_json = labels.dump();
        if (!get(*row, "task").empty()) t.task = get(*row, "task");
        if (!get(*row, "from").empty()) t.from = get(*row, "from");
        if (!get(*row, "to").empty()) t.to = get(*row, "to");
        t.repetition = parse_int(get(*row, "repetition"), where + ": repetition");
      }
      trials.push_back(std::move(t));
    }
    const StoreResult r = db.store_file(fr, subjects, trials, discards);
    if (r.already_imported) {
      out.status = FileStatus::already_imported;
      out.discard_reasons.clear();
      return out;
    }
    out.trial_ids = r.trial_ids;
    out.status = trials.empty() ? FileStatus::discarded : FileStatus::imported;
    return out;
  } catch (const DatabaseError& e) {
    if (e.kind() != DatabaseError::Kind::Invalid) throw;  // the database itself: stop the import
    out.status = FileStatus::error;
    out.error = e.what();
  } catch (const std::exception& e) {
    out.status = FileStatus::error;
    out.error = e.what();
  }
  out.trial_ids.clear();
  out.discard_reasons.clear();
  if (out.error.rfind(path, 0) != 0) out.error = path + ": " + out.error;
  return out;
}

}  // namespace mopred::db
