#include "mopred/db/database.hpp"

#include <sqlite3.h>

#include <cstring>
#include <fstream>
#include <limits>

#include <gtest/gtest.h>

#include "db_test_util.hpp"
#include "mopred/db/marker_blob.hpp"

using namespace mopred;
using namespace mopred::db;
using mopred::dbtest::ScratchDir;

namespace {

Motion make_motion(int frames, int seed) {
  const RawMotion r = dbtest::synthetic_arm(frames, seed);
  const CleanResult c = clean_motion(r);
  return *c.motion;
}

TrialRecord trial(const Motion& m, int index, const std::string& subject, const std::string& task) {
  TrialRecord t = make_trial(m, CleanReport{}, dbtest::arm3(), "file.trc", "sha");
  t.index_in_file = index;
  t.subject_id = subject;
  t.task = task;
  return t;
}

Subject sub(const std::string& id, std::optional<double> stature = std::nullopt) {
  Subject s;
  s.id = id;
  s.stature_m = stature;
  return s;
}

FileRecord file(const std::string& name, const std::string& sha) {
  return {name, sha, "identity", "m", "arm3", 1, "{}"};
}

int user_version(const std::string& path) {
  sqlite3* db = nullptr;
  sqlite3_open(path.c_str(), &db);
  sqlite3_stmt* st = nullptr;
  sqlite3_prepare_v2(db, "PRAGMA user_version", -1, &st, nullptr);
  sqlite3_step(st);
  const int v = sqlite3_column_int(st, 0);
  sqlite3_finalize(st);
  sqlite3_close(db);
  return v;
}

void exec_raw(const std::string& path, const std::string& sql) {
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(path.c_str(), &db), SQLITE_OK);
  ASSERT_EQ(sqlite3_exec(db, sql.c_str(), nullptr, nullptr, nullptr), SQLITE_OK) << sqlite3_errmsg(db);
  sqlite3_close(db);
}

}  // namespace

TEST(db_schema, migrates_from_empty_version_0_to_current_in_steps) {
  ScratchDir dir("schema");
  const std::string path = dir.file("m.db");
  {
    auto db = Database::open(path, {.target_version = 0});
    EXPECT_EQ(db.schema_version(), 0);
  }
  {
    auto db = Database::open(path, {.target_version = 1});
    EXPECT_EQ(db.schema_version(), 1);
  }
  EXPECT_EQ(user_version(path), 1);
  {
    auto db = Database::open(path);
    EXPECT_EQ(db.schema_version(), kSchemaVersion);
    EXPECT_EQ(db.integrity_check(), "ok");
    EXPECT_EQ(db.info().trials, 0);
  }
  // Straight from 0 to current, and WAL + foreign keys are on.
  const std::string p2 = dir.file("direct.db");
  auto db = Database::open(p2);
  EXPECT_EQ(db.schema_version(), kSchemaVersion);
  sqlite3* raw = nullptr;
  sqlite3_open(p2.c_str(), &raw);
  sqlite3_stmt* st = nullptr;
  sqlite3_prepare_v2(raw, "PRAGMA journal_mode", -1, &st, nullptr);
  sqlite3_step(st);
  EXPECT_STREQ(reinterpret_cast<const char*>(sqlite3_column_text(st, 0)), "wal");
  sqlite3_finalize(st);
  sqlite3_close(raw);
}

TEST(db_schema, a_failing_migration_leaves_the_old_version) {
  ScratchDir dir("schema");
  const std::string path = dir.file("m.db");
  (void)Database::open(path, {.target_version = 1});
  // Sabotage migration 2 (it creates index trials_task): a table of that name makes it fail.
  exec_raw(path, "CREATE TABLE trials_task (x)");
  EXPECT_THROW((void)Database::open(path), DatabaseError);
  EXPECT_EQ(user_version(path), 1);
  exec_raw(path, "DROP TABLE trials_task");
  EXPECT_EQ(Database::open(path).schema_version(), kSchemaVersion);
}

TEST(db_schema, future_version_non_database_and_foreign_sqlite_are_clear_errors) {
  ScratchDir dir("schema");
  const std::string future = dir.file("future.db");
  (void)Database::open(future);
  exec_raw(future, "PRAGMA user_version = 99");
  try {
    (void)Database::open(future);
    FAIL();
  } catch (const DatabaseError& e) {
    EXPECT_EQ(e.kind(), DatabaseError::Kind::FutureVersion);
    EXPECT_NE(std::string(e.what()).find("schema version 99 is newer"), std::string::npos) << e.what();
  }
  const std::string text = dir.file("notes.db");
  std::ofstream(text) << "these are not the tables you are looking for, not at all, no sir\n"
                      << std::string(200, 'x');
  try {
    (void)Database::open(text);
    FAIL();
  } catch (const DatabaseError& e) {
    EXPECT_EQ(e.kind(), DatabaseError::Kind::NotADatabase);
    EXPECT_NE(std::string(e.what()).find(text), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("not a mopred database"), std::string::npos) << e.what();
  }
  const std::string other = dir.file("other.db");
  exec_raw(other, "CREATE TABLE t (x)");
  try {
    (void)Database::open(other);
    FAIL();
  } catch (const DatabaseError& e) {
    EXPECT_EQ(e.kind(), DatabaseError::Kind::NotADatabase) << e.what();
  }
}

TEST(db_schema, read_only_mode_never_writes) {
  ScratchDir dir("ro");
  const std::string path = dir.file("m.db");
  EXPECT_THROW((void)Database::open(path, {.mode = OpenMode::read_only}), DatabaseError);  // absent
  EXPECT_FALSE(std::filesystem::exists(path));
  (void)Database::open(path, {.target_version = 1});
  try {
    (void)Database::open(path, {.mode = OpenMode::read_only});
    FAIL();
  } catch (const DatabaseError& e) {
    EXPECT_EQ(e.kind(), DatabaseError::Kind::OldVersion) << e.what();
  }
  (void)Database::open(path);
  auto ro = Database::open(path, {.mode = OpenMode::read_only});
  EXPECT_TRUE(ro.read_only());
  EXPECT_THROW((void)ro.store_file(file("a.trc", "1"), {}, {trial(make_motion(20, 1), 0, "S1", "t")}, {}),
               DatabaseError);
}

TEST(db_schema, a_locked_database_is_a_clear_error) {
  ScratchDir dir("lock");
  const std::string path = dir.file("m.db");
  auto db = Database::open(path, {.busy_timeout_ms = 100});
  sqlite3* other = nullptr;
  ASSERT_EQ(sqlite3_open(path.c_str(), &other), SQLITE_OK);
  ASSERT_EQ(sqlite3_exec(other, "BEGIN EXCLUSIVE", nullptr, nullptr, nullptr), SQLITE_OK);
  try {
    (void)db.store_file(file("a.trc", "1"), {}, {trial(make_motion(20, 1), 0, "S1", "t")}, {});
    FAIL() << "stored into a locked database";
  } catch (const DatabaseError& e) {
    EXPECT_EQ(e.kind(), DatabaseError::Kind::Locked);
    EXPECT_NE(std::string(e.what()).find("locked"), std::string::npos) << e.what();
  }
  sqlite3_exec(other, "ROLLBACK", nullptr, nullptr, nullptr);
  sqlite3_close(other);
  EXPECT_EQ(db.store_file(file("a.trc", "1"), {}, {trial(make_motion(20, 1), 0, "S1", "t")}, {}).trial_ids.size(), 1U);
}

TEST(db_store, store_then_load_is_bit_exact) {
  ScratchDir dir("store");
  auto db = Database::open(dir.file("m.db"));
  const Motion m = make_motion(57, 3);
  TrialRecord t = trial(m, 0, "S7", "reach");
  t.from = "R";
  t.to = "12";
  t.repetition = 4;
  t.labels_json = R"({"note":"x"})";
  t.warnings = {"a warning"};
  const StoreResult r = db.store_file(file("a.trc", "abc"), {{"S7", 1.81, "f", 33.0, 70.5, R"({"hand":"right"})"}}, {t}, {});
  ASSERT_EQ(r.trial_ids.size(), 1U);
  const TrialRecord back = db.load_trial(r.trial_ids[0]);
  ASSERT_TRUE(back.motion);
  EXPECT_EQ(back.motion->markers(), m.markers());
  EXPECT_EQ(back.motion->rate_hz(), m.rate_hz());
  ASSERT_EQ(back.motion->data().cols(), m.data().cols());
  EXPECT_EQ(std::memcmp(back.motion->data().data(), m.data().data(), sizeof(double) * static_cast<std::size_t>(m.data().size())), 0);
  EXPECT_EQ(back.start, m.at(0, 2));
  EXPECT_EQ(back.target, m.at(m.frame_count() - 1, 2));
  EXPECT_EQ(back.end_marker, "RWRIST");
  EXPECT_EQ(back.subject_id, "S7");
  EXPECT_EQ(back.task, "reach");
  EXPECT_EQ(back.from, "R");
  EXPECT_EQ(back.to, "12");
  EXPECT_EQ(back.repetition, 4);
  EXPECT_EQ(back.warnings, std::vector<std::string>{"a warning"});
  EXPECT_EQ(back.frame_count, 57);
  EXPECT_FALSE(back.imported_at.empty());
  const auto s = db.subject("S7");
  ASSERT_TRUE(s);
  EXPECT_EQ(s->stature_m, 1.81);
  EXPECT_EQ(s->sex, "f");
  EXPECT_EQ(s->mass_kg, 70.5);
  EXPECT_THROW((void)db.load_trial(999), DatabaseError);
}

TEST(db_store, same_file_twice_is_idempotent) {
  ScratchDir dir("store");
  auto db = Database::open(dir.file("m.db"));
  const auto t = trial(make_motion(20, 1), 0, "S1", "t");
  EXPECT_FALSE(db.store_file(file("a.trc", "abc"), {sub("S1")}, {t}, {}).already_imported);
  const StoreResult again = db.store_file(file("copy-of-a.trc", "abc"), {sub("S1")}, {t}, {});
  EXPECT_TRUE(again.already_imported);
  EXPECT_EQ(db.info().trials, 1);
  // A different map or linkage version is a different import.
  FileRecord other = file("a.trc", "abc");
  other.map_sha256 = "other";
  EXPECT_FALSE(db.store_file(other, {sub("S1")}, {t}, {}).already_imported);
  EXPECT_EQ(db.info().trials, 2);
}

TEST(db_store, a_file_whose_second_trial_fails_leaves_nothing) {
  ScratchDir dir("store");
  auto db = Database::open(dir.file("m.db"));
  TrialRecord good = trial(make_motion(20, 1), 0, "S1", "t");
  TrialRecord bad = trial(make_motion(20, 2), 1, "S2", "t");
  bad.target.y() = std::numeric_limits<double>::quiet_NaN();
  try {
    (void)db.store_file(file("two.trc", "x"), {sub("S1"), sub("S2")}, {good, bad}, {{2, "why", "{}"}});
    FAIL();
  } catch (const DatabaseError& e) {
    EXPECT_EQ(e.kind(), DatabaseError::Kind::Invalid);
    EXPECT_NE(std::string(e.what()).find("two.trc"), std::string::npos) << e.what();
  }
  // A failure inside the transaction (a duplicate index_in_file violates a constraint).
  TrialRecord dup = trial(make_motion(20, 3), 0, "S1", "t");
  try {
    (void)db.store_file(file("dup.trc", "y"), {sub("S1")}, {good, dup}, {});
    FAIL();
  } catch (const DatabaseError& e) {
    EXPECT_EQ(e.kind(), DatabaseError::Kind::Invalid) << e.what();
  }
  const DatabaseInfo i = db.info();
  EXPECT_EQ(i.trials, 0);
  EXPECT_EQ(i.imports, 0);
  EXPECT_EQ(i.subjects, 0);
  EXPECT_EQ(i.discarded, 0);
  EXPECT_FALSE(db.find_import(file("two.trc", "x")));
  EXPECT_EQ(db.integrity_check(), "ok");
}

TEST(db_store, conflicting_stature_is_refused) {
  ScratchDir dir("store");
  auto db = Database::open(dir.file("m.db"));
  const auto t = trial(make_motion(20, 1), 0, "S1", "t");
  (void)db.store_file(file("a.trc", "1"), {sub("S1", 1.70)}, {t}, {});
  EXPECT_THROW((void)db.store_file(file("b.trc", "2"), {sub("S1", 1.80)}, {t}, {}), DatabaseError);
  EXPECT_EQ(db.info().trials, 1);
}

TEST(db_store, list_filters_by_subject_and_task) {
  ScratchDir dir("store");
  auto db = Database::open(dir.file("m.db"));
  int n = 0;
  for (const char* s : {"S1", "S2"})
    for (const char* task : {"1", "2", "3"}) {
      const auto t = trial(make_motion(20, n), 0, s, task);
      (void)db.store_file(file(std::string(s) + task, std::to_string(n++)), {sub(s)}, {t}, {});
    }
  EXPECT_EQ(db.list_trials().size(), 6U);
  EXPECT_EQ(db.list_trials({.subject = "S1"}).size(), 3U);
  EXPECT_EQ(db.list_trials({.task = "2"}).size(), 2U);
  const auto one = db.list_trials({.subject = "S2", .task = "3"});
  ASSERT_EQ(one.size(), 1U);
  EXPECT_EQ(one[0].subject_id, "S2");
  EXPECT_EQ(one[0].task, "3");
  EXPECT_FALSE(one[0].motion);
  EXPECT_TRUE(db.list_trials({.subject = "nobody"}).empty());
  const DatabaseInfo i = db.info();
  EXPECT_EQ(i.subjects, 2);
  ASSERT_EQ(i.tasks.size(), 3U);
  EXPECT_EQ(i.tasks[0].trials, 2);
  ASSERT_EQ(i.linkages.size(), 1U);
  EXPECT_EQ(i.linkages[0].name, "arm3 v1");
}

TEST(db_store, a_corrupted_blob_is_reported_on_load) {
  ScratchDir dir("store");
  const std::string path = dir.file("m.db");
  std::int64_t id = 0;
  {
    auto db = Database::open(path);
    id = db.store_file(file("a.trc", "1"), {}, {trial(make_motion(20, 1), 0, "S1", "t")}, {}).trial_ids[0];
  }
  // Flip one payload byte inside the blob (offset 24 + 5, SQLite substr is 1-based).
  exec_raw(path, "UPDATE marker_data SET data = substr(data, 1, 29) || x'FF' || substr(data, 31)");
  auto db = Database::open(path);
  try {
    (void)db.load_trial(id);
    FAIL();
  } catch (const DatabaseError& e) {
    EXPECT_EQ(e.kind(), DatabaseError::Kind::Corrupt);
    EXPECT_NE(std::string(e.what()).find("checksum"), std::string::npos) << e.what();
  }
}
