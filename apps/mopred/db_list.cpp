// mopred db list --db DB [--subject S] [--task T]: one line per trial.
#include <cstdio>
#include <iostream>
#include <memory>

#include "commands.hpp"
#include "mopred/db/database.hpp"

namespace mopred::cli {

void add_db_list(CLI::App& db, int& exit_code) {
  struct Args {
    std::string db, subject, task;
  };
  auto a = std::make_shared<Args>();
  CLI::App* cmd = db.add_subcommand("list", "List trials (id, subject, task, from, to, repetition, frames, rate, file)");
  cmd->add_option("--db", a->db, "database file")->required();
  cmd->add_option("--subject", a->subject, "only this subject");
  cmd->add_option("--task", a->task, "only this task");
  cmd->callback([a, &exit_code] {
    exit_code = run_reporting("db list", [&] {
      const auto d = db::Database::open(a->db, {.mode = db::OpenMode::read_only});
      db::TrialFilter f;
      if (!a->subject.empty()) f.subject = a->subject;
      if (!a->task.empty()) f.task = a->task;
      const auto trials = d.list_trials(f);
      std::printf("%-6s %-8s %-6s %-5s %-5s %-4s %7s %7s  %s\n", "id", "subject", "task", "from", "to", "rep",
                  "frames", "rate", "source");
      for (const auto& t : trials)
        std::printf("%-6lld %-8s %-6s %-5s %-5s %-4s %7d %7.1f  %s\n", static_cast<long long>(t.id),
                    t.subject_id.value_or("-").c_str(), t.task.value_or("-").c_str(), t.from.value_or("-").c_str(),
                    t.to.value_or("-").c_str(), t.repetition ? std::to_string(*t.repetition).c_str() : "-",
                    t.frame_count, t.rate_hz, t.source_file.c_str());
      std::printf("%zu trials\n", trials.size());
    });
  });
}

}  // namespace mopred::cli
