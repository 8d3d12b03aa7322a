// Faults: an import is SIGKILLed at random moments (24 times); afterwards the database passes
// PRAGMA integrity_check, every trial in it is whole (its export is byte-identical to the export
// of an uninterrupted import), no file is half-stored or stored twice, and every file the helper
// reported committed before the kill is there.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <iostream>
#include <map>
#include <random>
#include <set>
#include <sstream>
#include <thread>

#include <gtest/gtest.h>

#include "db_test_util.hpp"

using namespace mopred;
using namespace mopred::db;

namespace {

struct HelperRun {
  int status = 0;
  std::vector<std::string> committed;
  double seconds = 0;
};

/// Runs the helper; kills it with SIGKILL after `kill_after_ms` (< 0: never).
HelperRun run_helper(const std::vector<std::string>& args, double kill_after_ms) {
  int fds[2];
  if (::pipe(fds) != 0) throw std::runtime_error("pipe failed");
  const auto t0 = std::chrono::steady_clock::now();
  const pid_t pid = ::fork();
  if (pid < 0) throw std::runtime_error("fork failed");
  if (pid == 0) {
    ::dup2(fds[1], STDOUT_FILENO);
    ::close(fds[0]);
    ::close(fds[1]);
    std::vector<char*> argv;
    argv.push_back(const_cast<char*>(MOPRED_DB_IMPORT_HELPER));
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    ::execv(MOPRED_DB_IMPORT_HELPER, argv.data());
    ::_exit(127);
  }
  ::close(fds[1]);
  if (kill_after_ms >= 0) {
    std::this_thread::sleep_for(std::chrono::microseconds(static_cast<long>(kill_after_ms * 1000)));
    ::kill(pid, SIGKILL);
  }
  std::string out;
  char buf[4096];
  for (;;) {
    const ssize_t n = ::read(fds[0], buf, sizeof buf);
    if (n <= 0) break;
    out.append(buf, static_cast<std::size_t>(n));
  }
  ::close(fds[0]);
  HelperRun r;
  ::waitpid(pid, &r.status, 0);
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::istringstream in(out);
  std::string line;
  while (std::getline(in, line))
    if (line.rfind("committed ", 0) == 0) r.committed.push_back(line.substr(10));
  return r;
}

}  // namespace

TEST(db_kill, sigkill_during_import_never_leaves_a_partial_or_corrupt_trial) {
  dbtest::ScratchDir dir("kill");
  const Linkage lk = dbtest::arm3();
  constexpr int kFiles = 150;
  std::vector<std::string> files;
  for (int i = 0; i < kFiles; ++i) {
    files.push_back(dir.file("trial" + std::to_string(i) + ".trc"));
    io::write_trc(dbtest::synthetic_arm(300 + i % 40, i), files.back());
  }
  // Reference: the export of every file after an uninterrupted import.
  std::map<std::string, std::string> reference;
  {
    auto ref = Database::open(dir.file("reference.db"));
    const auto s = dbtest::identity_settings(lk);
    for (const auto& f : files) ASSERT_EQ(import_file(ref, f, s).status, FileStatus::imported);
    for (const auto& t : ref.list_trials()) reference[t.source_file] = dbtest::export_trc_text(ref.load_trial(t.id));
  }
  ASSERT_EQ(reference.size(), static_cast<std::size_t>(kFiles));

  // How long an uninterrupted run of the helper takes.
  std::vector<std::string> args{dir.file("timing.db")};
  args.insert(args.end(), files.begin(), files.end());
  const HelperRun full = run_helper(args, -1);
  ASSERT_TRUE(WIFEXITED(full.status) && WEXITSTATUS(full.status) == 0) << "helper failed: status " << full.status;
  ASSERT_EQ(full.committed.size(), static_cast<std::size_t>(kFiles));
  const double window_ms = full.seconds * 1000.0 * 1.1;

  const unsigned seed = std::random_device{}();
  std::cout << "kill test: full run " << full.seconds << " s, random seed " << seed << "\n";
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> when(0.0, window_ms);
  int mid_import = 0;
  std::string db_path;
  for (int round = 0; round < 24; ++round) {
    // A fresh database, except every 4th round, which resumes the database of the round before
    // (re-import after a kill: committed files are skipped, the rest imported once).
    if (round % 4 != 3) db_path = dir.file("killed" + std::to_string(round) + ".db");
    args[0] = db_path;
    const double at = when(rng);
    const HelperRun r = run_helper(args, at);
    SCOPED_TRACE("round " + std::to_string(round) + ", killed after " + std::to_string(at) + " ms (seed " +
                 std::to_string(seed) + ")");
    if (!std::filesystem::exists(db_path)) continue;  // killed before the file was created
    auto db = Database::open(db_path);
    ASSERT_EQ(db.integrity_check(), "ok");
    std::set<std::string> stored;
    for (const auto& t : db.list_trials()) {
      EXPECT_TRUE(stored.insert(t.source_file).second) << t.source_file << " stored twice";
      const TrialRecord full_trial = db.load_trial(t.id);  // checksum verified
      ASSERT_TRUE(reference.count(t.source_file)) << t.source_file;
      EXPECT_EQ(dbtest::export_trc_text(full_trial), reference[t.source_file]) << t.source_file;
    }
    for (const auto& c : r.committed) EXPECT_TRUE(stored.count(c)) << c << " was committed but is missing";
    EXPECT_EQ(db.info().imports, static_cast<std::int64_t>(stored.size()));
    if (!r.committed.empty() && stored.size() < files.size()) ++mid_import;
  }
  std::cout << "kill test: " << mid_import << " of 24 kills landed in the middle of an import\n";
  EXPECT_GE(mid_import, 6) << "the kills should mostly land while files are being imported";
}
