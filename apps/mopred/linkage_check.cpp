// mopred linkage check FILE: validates a linkage file and prints its summary.
#include <iostream>

#include "commands.hpp"
#include "mopred/chain/body_plan.hpp"
#include "mopred/io/linkage_json.hpp"

namespace mopred::cli {
namespace {

const char* step_kind_name(StepKind k) {
  switch (k) {
    case StepKind::NormalOnly: return "normal";
    case StepKind::StretchProximal: return "q (proximal half) + normal";
    case StepKind::StretchDistal: return "q (distal half) + normal";
    case StepKind::StretchBoth: return "q_s, q_d + normal";
  }
  return "";
}

void print_summary(const io::LinkageFile& f, std::ostream& out) {
  const Linkage& lk = f.linkage;
  const BodyPlan plan(lk);
  out << "linkage " << lk.id() << " version " << lk.version() << " (" << f.path << ")\n";
  out << "  markers: " << lk.marker_count() << ", links: " << lk.link_count()
      << ", chains: " << lk.chains().size() << ", parameters per frame: " << plan.param_count() << "\n";
  out << "  inputs (given from outside):";
  for (int m : lk.input_markers()) out << " " << lk.marker_name(m);
  out << "\n";
  for (int c = 0; c < plan.chain_count(); ++c) {
    const Chain& ch = lk.chains()[c];
    out << "  chain " << ch.name << " (" << (ch.kind == ChainKind::Closed ? "closed" : "free")
        << ", " << ch.link_count() << " links, " << Linkage::degrees_of_freedom(ch)
        << " degrees of freedom, " << plan.chain_param_count(c) << " parameters)\n    ";
    for (std::size_t i = 0; i < ch.markers.size(); ++i)
      out << (i ? " - " : "") << lk.marker_name(ch.markers[i]);
    out << "\n";
    if (const ChainPlan* cp = plan.closed_plan(c)) {
      for (const PivotStep& s : cp->steps())
        out << "    pivot " << lk.marker_name(ch.markers[s.medial]) << " between "
            << lk.marker_name(ch.markers[s.proximal]) << " and "
            << lk.marker_name(ch.markers[s.distal]) << ": " << step_kind_name(s.kind) << "\n";
    } else {
      out << "    frame " << lk.marker_name(ch.frame[0]) << ", " << lk.marker_name(ch.frame[1])
          << ", " << lk.marker_name(ch.frame[2]) << "\n";
    }
  }
  if (f.reference_posture) out << "  reference posture: stature " << f.reference_stature_m << " m\n";
}

}  // namespace

void add_linkage_check(CLI::App& app, int& exit_code) {
  CLI::App* cmd = app.add_subcommand("check", "Validate a linkage file and print its summary");
  auto file = std::make_shared<std::string>();
  cmd->add_option("FILE", *file, "Linkage file, or the id of a shipped linkage (humosim23)")->required();
  cmd->callback([file, &exit_code] {
    exit_code = run_reporting("linkage check", [&] {
      print_summary(io::load_linkage(resolve_linkage(*file)), std::cout);
    });
  });
}

}  // namespace mopred::cli
