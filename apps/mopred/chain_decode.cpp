// mopred chain decode --linkage FILE --chain NAME --params P.json [--lengths L.json]
//                     [--proximal x,y,z --distal x,y,z] [--nearest]: prints positions.
#include <iostream>

#include "commands.hpp"
#include "mopred/chain/chain_plan.hpp"
#include "mopred/io/chain_json.hpp"

namespace mopred::cli {

void add_chain_decode(CLI::App& app, int& exit_code) {
  CLI::App* cmd = app.add_subcommand("decode", "Decode stretch-pivot parameters of one chain into positions (JSON on stdout)");
  struct Opts { std::string linkage = "humosim23", chain = "main", params, lengths, proximal, distal; bool nearest = false; };
  auto o = std::make_shared<Opts>();
  cmd->add_option("--linkage", o->linkage, "Linkage file or shipped id")->capture_default_str();
  cmd->add_option("--chain", o->chain, "Closed chain name")->capture_default_str();
  cmd->add_option("--params", o->params, "Parameter JSON (as printed by `mopred chain encode`)")->required();
  cmd->add_option("--lengths", o->lengths, "Lengths JSON {\"lengths\": {\"A-B\": m}} (default: the parameter file's)");
  cmd->add_option("--proximal", o->proximal, "Proximal endpoint x,y,z in metres (default: the parameter file's)");
  cmd->add_option("--distal", o->distal, "Distal endpoint x,y,z in metres (default: the parameter file's)");
  cmd->add_flag("--nearest", o->nearest, "If the endpoints are out of reach, decode the nearest reachable posture (flagged) instead of failing");
  cmd->callback([o, &exit_code] {
    exit_code = run_reporting("chain decode", [&] {
      const ClosedChain cc = load_closed_chain(o->linkage, o->chain);
      const Linkage& lk = cc.linkage();
      const Chain& chain = cc.chain();
      const ChainPlan& plan = cc.plan;
      io::ChainParamsDoc doc = io::parse_chain_params(io::read_text_file(o->params), o->params, lk, chain, plan);
      if (!o->lengths.empty()) doc.lengths = io::parse_lengths(io::read_text_file(o->lengths), o->lengths, lk, &chain);
      if (!o->proximal.empty()) doc.proximal = parse_point(o->proximal, "--proximal");
      if (!o->distal.empty()) doc.distal = parse_point(o->distal, "--distal");
      if (!doc.lengths) throw Error(o->params + ": no \"lengths\" field and no --lengths given");
      if (!doc.proximal) throw Error(o->params + ": no \"proximal\" field and no --proximal given");
      if (!doc.distal) throw Error(o->params + ": no \"distal\" field and no --distal given");
      const ChainLengths lengths(plan, *doc.lengths);
      Positions x = Positions::Zero(3, lk.marker_count());
      x.col(chain.markers.front()) = *doc.proximal;
      x.col(chain.markers.back()) = *doc.distal;
      ChainWorkspace ws(plan);
      DecodeOptions opts;
      opts.nearest_reachable = o->nearest;
      const DecodeReport r = decode_chain(plan, lengths, doc.values, x, ws, opts);
      if (r.clamped)
        std::cerr << "mopred chain decode: warning: endpoints " << r.requested_distance_m
                  << " m apart are out of reach; decoded the nearest reachable posture ("
                  << r.achieved_distance_m << " m apart; distal moved along the axis)\n";
      std::cout << io::posture_to_json(lk, x, chain.markers);
    });
  });
}

}  // namespace mopred::cli
