// mopred import FILES... --db DB --linkage L [--map MAP] [--meta CSV] [--subject ID --stature M]
//   [--max-gap S] [--rate HZ] [--place ORIGIN,LEFT,RIGHT]: read, map, clean and store motion files, one transaction per file.
#include <unistd.h>

#include <filesystem>
#include <iostream>
#include <memory>
#include <map>
#include <optional>

#include "commands.hpp"
#include "mopred/db/database.hpp"
#include "mopred/db/import.hpp"
#include "mopred/db/sha256.hpp"
#include "mopred/io/json_util.hpp"
#include "mopred/io/linkage_json.hpp"
#include "mopred/io/marker_map_json.hpp"

namespace mopred::cli {
namespace {

struct ImportArgs {
  std::vector<std::string> files;
  std::string db;
  std::string linkage = "humosim23";
  std::string map;
  std::string meta;
  std::string subject;
  double stature = 0.0;
  double max_gap = CleanOptions{}.max_gap_s;
  double rate = 0.0;
  std::vector<std::string> place;
};

void progress(std::size_t done, std::size_t total, std::size_t trials) {
  constexpr std::size_t width = 30;
  const std::size_t filled = total ? done * width / total : width;
  std::cerr << "\r\033[K[" << std::string(filled, '#') << std::string(width - filled, ' ') << "] " << done << "/"
            << total << " files, " << trials << " trials" << std::flush;
}

void run_import(const ImportArgs& a) {
  namespace fs = std::filesystem;
  const std::string linkage_path = resolve_linkage(a.linkage);
  const io::LinkageFile lf = io::load_linkage(linkage_path);
  std::optional<std::string> map_path;
  if (!a.map.empty()) map_path = a.map;
  else map_path = db::find_default_map((fs::path(linkage_path).parent_path() / "maps").string(), lf.linkage);
  db::ImportSettings s{lf.linkage, db::identity_map(lf.linkage), "", {}, std::nullopt, std::nullopt, std::nullopt};
  if (map_path) {
    const std::string text = io::read_text_file(*map_path);
    s.map = io::parse_marker_map(text, *map_path);
    s.map_sha256 = db::sha256_hex(text);
  } else {
    s.map_sha256 = db::sha256_hex("identity:" + lf.linkage.id() + " v" + std::to_string(lf.linkage.version()));
  }
  try {
    validate_marker_map(s.map, lf.linkage);
  } catch (const std::exception& e) {
    throw Error((map_path ? *map_path : std::string("identity map")) + ": " + e.what());
  }
  if (!a.place.empty()) {
    if (a.place.size() != 3)
      throw Error("--place: expected three markers ORIGIN,LEFT,RIGHT (e.g. L5S1,LHIP,RHIP), got " +
                  std::to_string(a.place.size()));
    for (const auto& m : a.place)
      if (!lf.linkage.find_marker(m)) throw Error("--place: linkage " + lf.linkage.id() + " has no marker '" + m + "'");
    s.place = std::array<std::string, 3>{a.place[0], a.place[1], a.place[2]};
  }
  s.clean.max_gap_s = a.max_gap;
  s.clean.resample_hz = a.rate;
  if (!a.meta.empty()) s.meta = db::MetaTable::load(a.meta);
  if (!a.subject.empty()) s.subject_id = a.subject;
  if (a.stature != 0.0) {
    if (a.subject.empty()) throw Error("--stature needs --subject");
    if (!(a.stature > 0.3 && a.stature < 3.0))
      throw Error("--stature: expected a stature in metres (0.3 to 3), got " + std::to_string(a.stature));
    s.stature_m = a.stature;
  }

  db::Database database = db::Database::open(a.db);
  const bool tty = ::isatty(STDERR_FILENO) == 1;
  std::size_t trials = 0, files_ok = 0, skipped = 0, discarded = 0, errors = 0;
  std::map<std::string, int> reasons;
  for (std::size_t i = 0; i < a.files.size(); ++i) {
    const db::FileOutcome o = db::import_file(database, a.files[i], s);
    switch (o.status) {
      case db::FileStatus::imported:
        trials += o.trial_ids.size();
        ++files_ok;
        break;
      case db::FileStatus::already_imported: ++skipped; break;
      case db::FileStatus::discarded: break;
      case db::FileStatus::error:
        ++errors;
        if (tty) std::cerr << "\r\033[K";
        std::cerr << "mopred import: error: " << o.error << "\n";
        break;
    }
    for (const auto& r : o.discard_reasons) {
      ++discarded;
      ++reasons[r];
      if (tty) std::cerr << "\r\033[K";
      std::cerr << "mopred import: discarded " << o.file << ": " << r << "\n";
    }
    if (tty) progress(i + 1, a.files.size(), trials);
  }
  if (tty) std::cerr << "\n";
  std::cout << "imported " << trials << " trials from " << files_ok << " files, " << skipped
            << " skipped as already imported, " << discarded << " discarded";
  std::cout << reasons_summary(reasons);
  std::cout << ", " << errors << " errors\n";
  if (errors > 0) throw Error(std::to_string(errors) + " of " + std::to_string(a.files.size()) + " files failed (see above; nothing of them was stored)");
}

}  // namespace

void add_import(CLI::App& app, int& exit_code) {
  auto args = std::make_shared<ImportArgs>();
  CLI::App* cmd = app.add_subcommand("import", "Import motion files (.c3d .trc .bvh .amc .csv .json) into a motion database");
  cmd->add_option("files", args->files, "motion files")->required();
  cmd->add_option("--db", args->db, "database file (created if absent)")->required();
  cmd->add_option("--linkage", args->linkage, "linkage id or file")->capture_default_str();
  cmd->add_option("--map", args->map, "marker map file (default: the linkage's map in linkages/maps, else identity)");
  cmd->add_option("--meta", args->meta, "metadata CSV (column 'file' relative to the CSV's folder)");
  cmd->add_option("--subject", args->subject, "subject id of the files");
  cmd->add_option("--stature", args->stature, "stature of --subject (m)");
  cmd->add_option("--max-gap", args->max_gap, "longest gap filled (s)")->capture_default_str();
  cmd->add_option("--rate", args->rate, "resample to this rate (Hz; 0 keeps the source rate)");
  cmd->add_option("--place", args->place,
                  "ORIGIN,LEFT,RIGHT: place every motion at the origin facing +x at its first frame (ORIGIN at x = y "
                  "= 0, RIGHT -> LEFT along +y; e.g. L5S1,LHIP,RHIP for recordings made in different places)")
      ->delimiter(',');
  cmd->callback([args, &exit_code] { exit_code = run_reporting("import", [&] { run_import(*args); }); });
}

}  // namespace mopred::cli
