// mopred chain encode --linkage FILE --chain NAME --in POSTURE.json: prints stretch-pivot parameters.
#include <iostream>

#include "commands.hpp"
#include "mopred/chain/chain_plan.hpp"
#include "mopred/io/chain_json.hpp"

namespace mopred::cli {

void add_chain_encode(CLI::App& app, int& exit_code) {
  CLI::App* cmd = app.add_subcommand("encode", "Encode a posture of one chain into stretch-pivot parameters (JSON on stdout)");
  struct Opts { std::string linkage = "humosim23", chain = "main", in; };
  auto o = std::make_shared<Opts>();
  cmd->add_option("--linkage", o->linkage, "Linkage file or shipped id")->capture_default_str();
  cmd->add_option("--chain", o->chain, "Closed chain name")->capture_default_str();
  cmd->add_option("--in", o->in, "Posture JSON: {\"positions\": {\"MARKER\": [x,y,z], ...}} (metres)")->required();
  cmd->callback([o, &exit_code] {
    exit_code = run_reporting("chain encode", [&] {
      const ClosedChain cc = load_closed_chain(o->linkage, o->chain);
      const Linkage& lk = cc.linkage();
      const Chain& chain = cc.chain();
      const ChainPlan& plan = cc.plan;
      const Positions x = io::parse_posture(io::read_text_file(o->in), o->in, lk, chain.markers);
      for (std::size_t i = 0; i + 1 < chain.markers.size(); ++i)
        if (x.col(chain.markers[i]) == x.col(chain.markers[i + 1]))
          throw Error(o->in + ": markers '" + lk.marker_name(chain.markers[i]) + "' and '" +
                      lk.marker_name(chain.markers[i + 1]) + "' coincide (zero-length link " +
                      lk.link_name(chain.links[i]) + ")");
      ChainWorkspace ws(plan);
      io::ChainParamsDoc doc;
      doc.chain = chain.name;
      doc.values.resize(plan.param_count());
      encode_chain(plan, x, doc.values, ws);
      doc.lengths = ws.measured;
      doc.proximal = x.col(chain.markers.front());
      doc.distal = x.col(chain.markers.back());
      std::cout << io::chain_params_to_json(lk, chain, plan, doc);
    });
  });
}

}  // namespace mopred::cli
