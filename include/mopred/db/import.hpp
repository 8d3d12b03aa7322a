#pragma once
/// @file import.hpp
/// Import of motion files into the database: read (format by extension, read_motion.hpp) ->
/// apply the marker map -> clean_motion -> store, one transaction per file. See docs/database.md.
#include <array>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "mopred/db/database.hpp"
#include "mopred/linkage/linkage.hpp"
#include "mopred/motion/clean.hpp"
#include "mopred/motion/marker_map.hpp"

namespace mopred::db {

/// A metadata CSV: a header line, then one row per file. Column `file` is the path of the motion
/// file relative to the CSV's folder; the other columns label the trial. Recognised columns:
/// subject, task, from, to, repetition (trial columns), stature_m (or stature), sex, age,
/// mass_kg (subject columns), first_frame and last_frame (the frames of the file to import, 0-based,
/// inclusive, either may be empty: one task cut out of a whole recording, motion/frame_range.hpp;
/// one range per file and database, since a file is imported once); every column except `file`
/// also goes into the trial's labels JSON.
/// Fields may be quoted ("a, b" with "" for a quote).
class MetaTable {
 public:
  /// Reads a CSV; throws mopred::Error naming the file and line.
  [[nodiscard]] static MetaTable load(const std::string& csv_path);
  /// The row of a motion file (matched by its path relative to the CSV's folder), or nullptr.
  [[nodiscard]] const std::map<std::string, std::string>* find(const std::string& motion_path) const;
  [[nodiscard]] const std::string& path() const noexcept { return path_; }
  [[nodiscard]] std::size_t size() const noexcept { return rows_.size(); }

 private:
  std::string path_, dir_;
  std::map<std::string, std::map<std::string, std::string>> rows_;
};

struct ImportSettings {
  Linkage linkage;
  MarkerMap map;
  std::string map_sha256;   ///< identity of the map (sha256 of its file, or of "identity:<linkage>")
  CleanOptions clean;
  std::optional<MetaTable> meta;
  std::optional<std::string> subject_id;  ///< --subject (overrides the CSV)
  std::optional<double> stature_m;        ///< --stature
  /// --place ORIGIN,LEFT,RIGHT: every cleaned motion placed at the origin facing +x at its first
  /// frame (motion/placement.hpp); marker names of the linkage. nullopt: as recorded.
  std::optional<std::array<std::string, 3>> place = std::nullopt;
};

/// The identity map of a linkage: each marker from the source label of the same name, metres, no
/// axis change.
[[nodiscard]] MarkerMap identity_map(const Linkage& linkage);

/// The default map of a linkage: the one map in `maps_dir` (*.json) whose linkage is
/// `linkage.id()`; nullopt when there is none. Throws mopred::Error when several match.
[[nodiscard]] std::optional<std::string> find_default_map(const std::string& maps_dir,
                                                          const Linkage& linkage);

enum class FileStatus { imported, already_imported, discarded, error };

struct FileOutcome {
  std::string file;
  FileStatus status = FileStatus::error;
  std::vector<std::int64_t> trial_ids;  ///< stored trials
  std::vector<std::string> discard_reasons;
  std::vector<std::string> warnings;
  std::string error;  ///< "file: what is wrong" when status == error (nothing was stored)
};

/// Imports one file. Never throws for a bad file (the outcome says error and nothing is stored);
/// throws DatabaseError for database faults that should stop an import (locked, read-only, ...).
FileOutcome import_file(Database& db, const std::string& path, const ImportSettings& settings);

/// Builds the trial of a cleaned motion (start/target of the main chain's distal marker; labels
/// from the metadata). Exposed for tests.
[[nodiscard]] TrialRecord make_trial(const Motion& motion, const CleanReport& report,
                                     const Linkage& linkage, const std::string& source_file,
                                     const std::string& sha256);

/// The cleaning report as JSON text (stored in trials.clean_report and import_log.clean_report).
[[nodiscard]] std::string clean_report_json(const CleanReport& report);

}  // namespace mopred::db
