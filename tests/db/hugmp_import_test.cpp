// Real data: the whole hugmp-reach corpus (1,522 TRC trials) with its trials.csv as metadata,
// linkage arm3, map linkages/maps/hugmp-reach.json. Skips when the shared data is absent.
#include <chrono>
#include <filesystem>
#include <iostream>

#include <gtest/gtest.h>

#include "db_test_util.hpp"
#include "mopred/db/sha256.hpp"
#include "mopred/io/json_util.hpp"
#include "mopred/io/marker_map_json.hpp"
#include "mopred/io/trc.hpp"

using namespace mopred;
using namespace mopred::db;

TEST(db_hugmp_import, whole_corpus_imports_idempotently_and_exports_equal) {
  namespace fs = std::filesystem;
  const fs::path root = fs::path(MOPRED_SHARED_DATA) / "hugmp-reach";
  if (!fs::exists(root / "trials.csv"))
    GTEST_SKIP() << "real data not found at " << root << " (set -DMOPRED_SHARED_DATA)";
  std::vector<std::string> files;
  for (const auto& e : fs::recursive_directory_iterator(root))
    if (e.path().extension() == ".trc") files.push_back(e.path().string());
  std::sort(files.begin(), files.end());
  ASSERT_EQ(files.size(), 1522U);

  const Linkage lk = dbtest::arm3();
  const std::string map_path = std::string(MOPRED_SOURCE_DIR) + "/linkages/maps/hugmp-reach.json";
  const std::string map_text = io::read_text_file(map_path);
  ImportSettings s{lk, io::parse_marker_map(map_text, map_path), sha256_hex(map_text), {}, MetaTable::load((root / "trials.csv").string()),
                   std::nullopt, std::nullopt};
  dbtest::ScratchDir dir("hugmp");
  auto db = Database::open(dir.file("hugmp.db"));
  const auto t0 = std::chrono::steady_clock::now();
  std::size_t trials = 0;
  for (const auto& f : files) {
    const FileOutcome o = import_file(db, f, s);
    ASSERT_EQ(o.status, FileStatus::imported) << f << ": " << o.error;
    trials += o.trial_ids.size();
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::cout << "imported " << trials << " hugmp-reach trials in " << seconds << " s\n";
  EXPECT_EQ(trials, 1522U);
  const DatabaseInfo info = db.info();
  EXPECT_EQ(info.trials, 1522);
  EXPECT_EQ(info.subjects, 5);
  EXPECT_EQ(db.integrity_check(), "ok");

  // Idempotent: a second pass over a sample stores nothing.
  for (std::size_t i = 0; i < files.size(); i += 50)
    EXPECT_EQ(import_file(db, files[i], s).status, FileStatus::already_imported) << files[i];
  EXPECT_EQ(db.info().trials, 1522);

  // Labels from trials.csv: S01/S01_rep01_task1_m2.trc,S01,1,1,2,1,12,158,100.0
  const auto task1 = db.list_trials({.subject = "S01", .task = "1"});
  ASSERT_FALSE(task1.empty());
  const auto it = std::find_if(task1.begin(), task1.end(), [](const TrialRecord& t) {
    return t.source_file.ends_with("S01/S01_rep01_task1_m2.trc");
  });
  ASSERT_NE(it, task1.end());
  EXPECT_EQ(it->repetition, 1);
  EXPECT_EQ(it->from, "1");
  EXPECT_EQ(it->to, "12");

  // Export TRC of an imported trial reads back equal to the cleaned motion.
  const TrialRecord t = db.load_trial(it->id);
  const CleanResult direct = clean_motion(apply_marker_map(io::read_trc(t.source_file), s.map, lk), s.clean);
  ASSERT_TRUE(direct.motion);
  EXPECT_EQ(direct.motion->data(), t.motion->data());  // stored bit-exact
  const std::string out = dir.file("export.trc");
  io::write_motion(io::to_raw_motion(*t.motion, t.source_file), out);
  const RawMotion back = io::read_trc(out);
  ASSERT_EQ(back.frame_count(), direct.motion->frame_count());
  EXPECT_EQ(back.labels, direct.motion->markers());
  double worst = 0;
  for (int f = 0; f < back.frame_count(); ++f)
    for (int m = 0; m < 3; ++m)
      for (int k = 0; k < 3; ++k) worst = std::max(worst, std::abs(back.xyz(f, 3 * m + k) - direct.motion->at(f, m)[k]));
  EXPECT_LE(worst, 1e-9);
  EXPECT_EQ(t.start, direct.motion->at(0, 2));
  EXPECT_EQ(t.target, direct.motion->at(direct.motion->frame_count() - 1, 2));
}
