// mopred db export --db DB --trial ID --out FILE.trc|c3d|json|csv: writes one stored trial.
#include <iostream>
#include <memory>

#include "commands.hpp"
#include "mopred/db/database.hpp"
#include "mopred/io/read_motion.hpp"

namespace mopred::cli {

void add_db_export(CLI::App& db, int& exit_code) {
  struct Args {
    std::string db, out;
    long long trial = 0;
  };
  auto a = std::make_shared<Args>();
  CLI::App* cmd = db.add_subcommand("export", "Write one trial as TRC, C3D, CSV or JSON (by the extension of --out)");
  cmd->add_option("--db", a->db, "database file")->required();
  cmd->add_option("--trial", a->trial, "trial id (see db list)")->required();
  cmd->add_option("--out", a->out, "output file; the format follows the extension")->required();
  cmd->callback([a, &exit_code] {
    exit_code = run_reporting("db export", [&] {
      const auto d = db::Database::open(a->db, {.mode = db::OpenMode::read_only});
      const db::TrialRecord t = d.load_trial(a->trial);
      io::write_motion(io::to_raw_motion(*t.motion, t.source_file), a->out);
      std::cout << "trial " << t.id << " (" << t.frame_count << " frames, " << t.marker_names.size()
                << " markers) written to " << a->out << "\n";
    });
  });
}

}  // namespace mopred::cli
