// db_import_helper DB FILE...: imports arm3 TRC files with the identity map and prints
// "committed <file>" after each file's transaction commits. The kill test runs and SIGKILLs it.
#include <cstdio>
#include <exception>

#include "db_test_util.hpp"

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: db_import_helper DB FILE...\n");
    return 2;
  }
  try {
    const mopred::Linkage lk = mopred::dbtest::arm3();
    const auto s = mopred::dbtest::identity_settings(lk);
    auto db = mopred::db::Database::open(argv[1]);
    for (int i = 2; i < argc; ++i) {
      const auto o = mopred::db::import_file(db, argv[i], s);
      if (o.status == mopred::db::FileStatus::error) {
        std::fprintf(stderr, "%s\n", o.error.c_str());
        return 1;
      }
      std::printf("%s %s\n", o.status == mopred::db::FileStatus::imported ? "committed" : "skipped", argv[i]);
      std::fflush(stdout);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "db_import_helper: %s\n", e.what());
    return 1;
  }
  return 0;
}
