// mopred db info --db DB: schema version, counts, subjects, linkages, tasks.
// mopred db migrate --db DB: migrates an older database to this build's schema.
#include <iomanip>
#include <iostream>
#include <memory>

#include "commands.hpp"
#include "mopred/db/database.hpp"

namespace mopred::cli {

void add_db_info(CLI::App& db, int& exit_code) {
  auto path = std::make_shared<std::string>();
  CLI::App* cmd = db.add_subcommand("info", "Schema version, counts, subjects, linkages and tasks");
  cmd->add_option("--db", *path, "database file")->required();
  cmd->callback([path, &exit_code] {
    exit_code = run_reporting("db info", [&] {
      const auto d = db::Database::open(*path, {.mode = db::OpenMode::read_only});
      const db::DatabaseInfo i = d.info();
      std::cout << "database " << *path << ": schema version " << i.schema_version << "\n";
      std::cout << "  trials: " << i.trials << " (" << i.frames << " frames), subjects: " << i.subjects
                << ", imported files: " << i.imports << ", discarded trials: " << i.discarded
                << ", descriptors: " << i.descriptors << ", models: " << i.models << "\n";
      std::cout << "  subjects:";
      for (const auto& s : d.subjects()) {
        std::cout << " " << s.id;
        if (s.stature_m) std::cout << " (" << std::fixed << std::setprecision(2) << *s.stature_m << " m)";
      }
      std::cout << "\n  trials per subject:";
      for (const auto& c : i.subject_trials) std::cout << " " << (c.name.empty() ? "(none)" : c.name) << "=" << c.trials;
      std::cout << "\n  linkages:";
      for (const auto& c : i.linkages) std::cout << " " << c.name << "=" << c.trials;
      std::cout << "\n  tasks:";
      for (const auto& c : i.tasks) std::cout << " " << (c.name.empty() ? "(none)" : c.name) << "=" << c.trials;
      std::cout << "\n";
    });
  });

  auto mpath = std::make_shared<std::string>();
  CLI::App* mig = db.add_subcommand("migrate", "Create or migrate a database to this build's schema");
  mig->add_option("--db", *mpath, "database file")->required();
  mig->callback([mpath, &exit_code] {
    exit_code = run_reporting("db migrate", [&] {
      const auto d = db::Database::open(*mpath);
      std::cout << "database " << *mpath << ": schema version " << d.schema_version() << "\n";
    });
  });
}

}  // namespace mopred::cli
