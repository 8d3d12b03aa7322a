#include "mopred/db/import.hpp"

#include <fstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "db_test_util.hpp"
#include "mopred/db/sha256.hpp"
#include "mopred/io/trc.hpp"

using namespace mopred;
using namespace mopred::db;
using mopred::dbtest::ScratchDir;

TEST(db_import, a_file_imports_once_and_again_is_already_imported) {
  ScratchDir dir("import");
  const Linkage lk = dbtest::arm3();
  io::write_trc(dbtest::synthetic_arm(40, 1), dir.file("a.trc"));
  auto db = Database::open(dir.file("m.db"));
  auto s = dbtest::identity_settings(lk);
  s.subject_id = "S9";
  s.stature_m = 1.66;
  const FileOutcome first = import_file(db, dir.file("a.trc"), s);
  ASSERT_EQ(first.status, FileStatus::imported) << first.error;
  ASSERT_EQ(first.trial_ids.size(), 1U);
  const FileOutcome second = import_file(db, dir.file("a.trc"), s);
  EXPECT_EQ(second.status, FileStatus::already_imported);
  EXPECT_TRUE(second.trial_ids.empty());
  EXPECT_EQ(db.info().trials, 1);
  const TrialRecord t = db.load_trial(first.trial_ids[0]);
  EXPECT_EQ(t.subject_id, "S9");
  EXPECT_EQ(db.subject("S9")->stature_m, 1.66);
  EXPECT_EQ(t.end_marker, "RWRIST");
  EXPECT_EQ(t.start, t.motion->at(0, 2));
  EXPECT_EQ(t.target, t.motion->at(t.frame_count - 1, 2));
  EXPECT_EQ(t.source_sha256, sha256_file(dir.file("a.trc")));
  // Another map identity imports the same bytes again.
  s.map_sha256 = "another map";
  EXPECT_EQ(import_file(db, dir.file("a.trc"), s).status, FileStatus::imported);
}

TEST(db_import, a_discarded_trial_is_logged_with_its_reason_not_stored) {
  ScratchDir dir("import");
  const Linkage lk = dbtest::arm3();
  io::write_trc(dbtest::synthetic_arm(80, 2, /*gap_marker=*/1, /*gap_frames=*/40), dir.file("gappy.trc"));
  auto db = Database::open(dir.file("m.db"));
  const auto s = dbtest::identity_settings(lk);
  const FileOutcome o = import_file(db, dir.file("gappy.trc"), s);
  EXPECT_EQ(o.status, FileStatus::discarded);
  ASSERT_EQ(o.discard_reasons.size(), 1U);
  EXPECT_NE(o.discard_reasons[0].find("RELBOW"), std::string::npos) << o.discard_reasons[0];
  EXPECT_EQ(db.info().trials, 0);
  const auto log = db.import_log();
  ASSERT_EQ(log.size(), 1U);
  EXPECT_EQ(log[0].status, "discarded");
  EXPECT_EQ(log[0].reason, o.discard_reasons[0]);
  EXPECT_EQ(log[0].source_file, dir.file("gappy.trc"));
  // Re-importing reports it already imported (the discard is remembered).
  EXPECT_EQ(import_file(db, dir.file("gappy.trc"), s).status, FileStatus::already_imported);
  // A longer max gap fills it (a different option does not change the file identity, so use a
  // new database).
  auto db2 = Database::open(dir.file("m2.db"));
  auto s2 = s;
  s2.clean.max_gap_s = 0.5;
  EXPECT_EQ(import_file(db2, dir.file("gappy.trc"), s2).status, FileStatus::imported);
}

TEST(db_import, a_bad_file_is_an_error_naming_it_and_stores_nothing) {
  ScratchDir dir("import");
  const Linkage lk = dbtest::arm3();
  std::ofstream(dir.file("broken.trc")) << "PathFileType\t4\t(X/Y/Z)\tbroken.trc\nDataRate\tCameraRate\n";
  std::ofstream(dir.file("motion.xyz")) << "1 2 3\n";
  io::write_trc(dbtest::synthetic_arm(40, 3), dir.file("good.trc"));
  RawMotion wrong = dbtest::synthetic_arm(40, 4);
  wrong.labels[2] = "LWRIST";  // the identity map lacks RWRIST
  io::write_trc(wrong, dir.file("wrong-labels.trc"));
  auto db = Database::open(dir.file("m.db"));
  const auto s = dbtest::identity_settings(lk);
  for (const char* name : {"broken.trc", "motion.xyz", "absent.c3d", "wrong-labels.trc"}) {
    const FileOutcome o = import_file(db, dir.file(name), s);
    EXPECT_EQ(o.status, FileStatus::error) << name;
    EXPECT_EQ(o.error.rfind(dir.file(name), 0), 0U) << o.error;
  }
  EXPECT_EQ(import_file(db, dir.file("good.trc"), s).status, FileStatus::imported);
  const DatabaseInfo i = db.info();
  EXPECT_EQ(i.trials, 1);
  EXPECT_EQ(i.imports, 1);
}

TEST(db_import, metadata_csv_labels_trials_by_relative_path) {
  ScratchDir dir("import");
  const Linkage lk = dbtest::arm3();
  std::filesystem::create_directories(dir.path() / "S01");
  io::write_trc(dbtest::synthetic_arm(30, 5), dir.file("S01/t1.trc"));
  io::write_trc(dbtest::synthetic_arm(30, 6), dir.file("S01/t2.trc"));
  io::write_trc(dbtest::synthetic_arm(30, 7), dir.file("unlisted.trc"));
  std::ofstream(dir.file("meta.csv")) << "file,subject,repetition,task,from,to,stature_m,note\r\n"
                                      << "S01/t1.trc,S01,2,reach,R,4,1.72,\"a, quoted\"\"note\"\"\"\r\n"
                                      << "S01/t2.trc,S01,3,place,4,R,1.72,\r\n";
  auto db = Database::open(dir.file("m.db"));
  auto s = dbtest::identity_settings(lk);
  s.meta = MetaTable::load(dir.file("meta.csv"));
  EXPECT_EQ(s.meta->size(), 2U);
  const FileOutcome o = import_file(db, (dir.path() / "S01" / ".." / "S01" / "t1.trc").string(), s);
  ASSERT_EQ(o.status, FileStatus::imported) << o.error;
  const TrialRecord t = db.load_trial(o.trial_ids.at(0));
  EXPECT_EQ(t.subject_id, "S01");
  EXPECT_EQ(t.task, "reach");
  EXPECT_EQ(t.from, "R");
  EXPECT_EQ(t.to, "4");
  EXPECT_EQ(t.repetition, 2);
  EXPECT_NE(t.labels_json.find(R"("note":"a, quoted\"note\"")"), std::string::npos) << t.labels_json;
  EXPECT_EQ(db.subject("S01")->stature_m, 1.72);
  EXPECT_EQ(import_file(db, dir.file("S01/t2.trc"), s).status, FileStatus::imported);
  const FileOutcome u = import_file(db, dir.file("unlisted.trc"), s);
  EXPECT_EQ(u.status, FileStatus::error);
  EXPECT_NE(u.error.find("not listed"), std::string::npos) << u.error;
  EXPECT_EQ(db.list_trials({.task = "place"}).size(), 1U);
}

TEST(db_import, metadata_frame_ranges_cut_the_file_before_cleaning) {
  ScratchDir dir("import");
  const Linkage lk = dbtest::arm3();
  const RawMotion whole = dbtest::synthetic_arm(40, 8);
  io::write_trc(whole, dir.file("a.trc"));
  io::write_trc(dbtest::synthetic_arm(40, 9), dir.file("b.trc"));
  io::write_trc(dbtest::synthetic_arm(40, 10), dir.file("c.trc"));
  io::write_trc(dbtest::synthetic_arm(40, 11), dir.file("d.trc"));
  std::ofstream(dir.file("meta.csv")) << "file,subject,first_frame,last_frame\n"
                                      << "a.trc,S1,5,24\n"
                                      << "b.trc,S1,1,\n"
                                      << "c.trc,S1,10,40\n"
                                      << "d.trc,S1,x,\n";
  auto db = Database::open(dir.file("m.db"));
  auto s = dbtest::identity_settings(lk);
  s.meta = MetaTable::load(dir.file("meta.csv"));
  const FileOutcome a = import_file(db, dir.file("a.trc"), s);
  ASSERT_EQ(a.status, FileStatus::imported) << a.error;
  const TrialRecord t = db.load_trial(a.trial_ids.at(0));
  ASSERT_EQ(t.frame_count, 20);  // frames 5..24
  const RawMotion read = io::read_trc(dir.file("a.trc"));  // the file as the importer reads it
  for (int f = 0; f < 20; ++f)
    for (int m = 0; m < 3; ++m)
      for (int c = 0; c < 3; ++c) EXPECT_EQ(t.motion->at(f, m)(c), read.xyz(f + 5, 3 * m + c)) << f;
  EXPECT_EQ(t.start, t.motion->at(0, 2));
  EXPECT_NE(t.labels_json.find(R"("first_frame":"5")"), std::string::npos) << t.labels_json;
  const FileOutcome b = import_file(db, dir.file("b.trc"), s);
  ASSERT_EQ(b.status, FileStatus::imported) << b.error;
  EXPECT_EQ(db.load_trial(b.trial_ids.at(0)).frame_count, 39);  // frame 0 left out
  const FileOutcome c = import_file(db, dir.file("c.trc"), s);
  EXPECT_EQ(c.status, FileStatus::error);
  EXPECT_THAT(c.error, ::testing::HasSubstr("last_frame 40 is beyond the 40 frames (0..39) of"));
  const FileOutcome d = import_file(db, dir.file("d.trc"), s);
  EXPECT_EQ(d.status, FileStatus::error);
  EXPECT_THAT(d.error, ::testing::HasSubstr("first_frame: expected an integer, got 'x'"));
  EXPECT_EQ(db.info().trials, 2);
}

TEST(db_import, place_puts_every_motion_at_the_origin_facing_x) {
  ScratchDir dir("import");
  const Linkage lk = dbtest::arm3();
  io::write_trc(dbtest::synthetic_arm(30, 12), dir.file("a.trc"));
  auto db = Database::open(dir.file("m.db"));
  auto s = dbtest::identity_settings(lk);
  s.place = std::array<std::string, 3>{"RSHOULDER", "RWRIST", "RELBOW"};
  const FileOutcome o = import_file(db, dir.file("a.trc"), s);
  ASSERT_EQ(o.status, FileStatus::imported) << o.error;
  const TrialRecord t = db.load_trial(o.trial_ids.at(0));
  const RawMotion raw = io::read_trc(dir.file("a.trc"));
  EXPECT_NEAR(t.motion->at(0, 0).x(), 0.0, 1e-12);
  EXPECT_NEAR(t.motion->at(0, 0).y(), 0.0, 1e-12);
  EXPECT_NEAR(t.motion->at(0, 0).z(), raw.xyz(0, 2), 1e-12);  // heights kept
  const Vec3 across = t.motion->at(0, 2) - t.motion->at(0, 1);  // RELBOW -> RWRIST
  EXPECT_NEAR(across.x(), 0.0, 1e-12);
  EXPECT_GT(across.y(), 0.0);
  EXPECT_EQ(t.start, t.motion->at(0, 2));  // start and target of the placed motion
  s.place = std::array<std::string, 3>{"RSHOULDER", "LWRIST", "RELBOW"};
  io::write_trc(dbtest::synthetic_arm(30, 13), dir.file("b.trc"));
  const FileOutcome bad = import_file(db, dir.file("b.trc"), s);
  EXPECT_EQ(bad.status, FileStatus::error);
  EXPECT_THAT(bad.error, ::testing::HasSubstr("placement: the motion has no marker 'LWRIST'"));
}

TEST(db_import, exported_trc_reads_back_equal_to_the_stored_motion) {
  ScratchDir dir("import");
  const Linkage lk = dbtest::arm3();
  io::write_trc(dbtest::synthetic_arm(40, 8), dir.file("a.trc"));
  auto db = Database::open(dir.file("m.db"));
  const FileOutcome o = import_file(db, dir.file("a.trc"), dbtest::identity_settings(lk));
  ASSERT_EQ(o.status, FileStatus::imported) << o.error;
  const TrialRecord t = db.load_trial(o.trial_ids.at(0));
  for (const char* ext : {".trc", ".c3d", ".csv", ".json"}) {
    const std::string out = dir.file(std::string("out") + ext);
    io::write_motion(io::to_raw_motion(*t.motion), out);
    const RawMotion back = io::read_motion(out);
    EXPECT_EQ(back.labels, t.motion->markers()) << ext;
    ASSERT_EQ(back.frame_count(), t.frame_count) << ext;
    const double tol = std::string(ext) == ".trc" ? 1e-9 : std::string(ext) == ".c3d" ? 1e-6 : 0.0;  // C3D: float32 mm
    for (int f = 0; f < t.frame_count; ++f)
      for (int m = 0; m < 3; ++m)
        for (int k = 0; k < 3; ++k) EXPECT_NEAR(back.xyz(f, 3 * m + k), t.motion->at(f, m)[k], tol) << ext;
  }
  EXPECT_THROW(io::write_motion(io::to_raw_motion(*t.motion), dir.file("out.bvh")), io::UnsupportedFormat);
  EXPECT_THROW(io::write_motion(io::to_raw_motion(*t.motion), dir.file("out.xyz")), io::UnsupportedFormat);
}

TEST(db_import, the_default_map_of_a_linkage_is_the_one_map_naming_it) {
  const std::string maps = std::string(MOPRED_SOURCE_DIR) + "/linkages/maps";
  const auto arm = find_default_map(maps, dbtest::arm3());
  ASSERT_TRUE(arm);
  EXPECT_EQ(std::filesystem::path(*arm).filename(), "hugmp-reach.json");
  const Linkage humosim = io::load_linkage(std::string(MOPRED_SOURCE_DIR) + "/linkages/humosim23.json").linkage;
  // humosim23 has a map per source skeleton (CMU BVH, CMU ASF, Bandai Namco): no single default,
  // so the user is told to choose, with the candidates listed.
  EXPECT_THAT([&] { (void)find_default_map(maps, humosim); },
              ::testing::ThrowsMessage<Error>(::testing::AllOf(
                  ::testing::HasSubstr("several marker maps for linkage humosim23"),
                  ::testing::HasSubstr("cmu-bvh.json"), ::testing::HasSubstr("choose one with --map"))));
  EXPECT_FALSE(find_default_map(maps + "/absent", humosim));
  const MarkerMap id = identity_map(humosim);
  EXPECT_NO_THROW(validate_marker_map(id, humosim));
}
