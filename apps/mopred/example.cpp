// mopred example: decode the shipped linkage's reference posture for a new stature and target and
// print the posture with its validity checks. The main job until the motion database exists.
#include <cmath>
#include <cstdio>
#include <iostream>

#include "commands.hpp"
#include "mopred/chain/body_plan.hpp"
#include "mopred/io/chain_json.hpp"
#include "mopred/io/linkage_json.hpp"

namespace mopred::cli {

void add_example(CLI::App& app, int& exit_code) {
  CLI::App* cmd = app.add_subcommand(
      "example", "Retarget the reference posture of a linkage to a new stature and hand target, print it");
  struct Opts { std::string linkage = "humosim23", target; double stature = 1.60; bool json = false; };
  auto o = std::make_shared<Opts>();
  cmd->add_option("--linkage", o->linkage, "Linkage file or shipped id (needs a reference_posture)")->capture_default_str();
  cmd->add_option("--stature", o->stature, "Stature of the new subject in metres (segment lengths scale with it)")
      ->capture_default_str()->check(CLI::Range(0.5, 2.5));
  cmd->add_option("--target", o->target, "Target of the main chain's distal end (right grip), x,y,z in metres; default: the reference grip scaled to the stature");
  cmd->add_flag("--json", o->json, "Print the posture as JSON instead of a table");
  cmd->callback([o, &exit_code] {
    exit_code = run_reporting("example", [&] {
      const io::LinkageFile lf = io::load_linkage(resolve_linkage(o->linkage));
      if (!lf.reference_posture) throw Error(lf.path + ": the linkage has no reference_posture");
      const Linkage& lk = lf.linkage;
      const BodyPlan plan(lk);
      BodyWorkspace ws(plan);
      const Positions& ref = *lf.reference_posture;
      Eigen::VectorXd params(plan.param_count());
      encode_body(plan, ref, params, ws);

      const double scale = o->stature / lf.reference_stature_m;
      std::vector<double> lengths = measure_link_lengths(lk, ref);
      for (double& l : lengths) l *= scale;
      const BodyLengths body_lengths(plan, lengths);
      Positions x = Positions::Zero(3, lk.marker_count());
      const int origin = lk.chains()[0].markers.front();
      for (int m : lk.input_markers()) x.col(m) = ref.col(origin) + scale * (ref.col(m) - ref.col(origin));
      const int grip = lk.chains()[0].markers.back();
      if (!o->target.empty()) x.col(grip) = parse_point(o->target, "--target");
      const Vec3 target = x.col(grip);
      const BodyDecodeReport report = decode_body(plan, body_lengths, params, x, ws);

      const std::vector<double> got = measure_link_lengths(lk, x);
      double worst = 0.0;
      for (std::size_t l = 0; l < got.size(); ++l) worst = std::max(worst, std::abs(got[l] - lengths[l]));
      const double on_target = (x.col(grip) - target).norm();
      if (o->json) {
        std::cout << io::posture_to_json(lk, x);
        return;
      }
      std::printf("mopred example: linkage %s v%d, reference posture (stature %.2f m) retargeted to stature %.2f m\n",
                  lk.id().c_str(), lk.version(), lf.reference_stature_m, o->stature);
      std::printf("right grip target: %.3f, %.3f, %.3f m (Z up, X forward, Y left; origin at %s)\n",
                  target.x(), target.y(), target.z(), lk.marker_name(origin).c_str());
      std::printf("%-12s %9s %9s %9s\n", "marker", "x (m)", "y (m)", "z (m)");
      for (int m = 0; m < lk.marker_count(); ++m)
        std::printf("%-12s %9.4f %9.4f %9.4f\n", lk.marker_name(m).c_str(), x(0, m), x(1, m), x(2, m));
      std::printf("checks: %d segment lengths, largest error %.2e m; grip to target %.2e m; %d parameters%s\n",
                  lk.link_count(), worst, on_target, plan.param_count(),
                  report.clamped ? "; WARNING: a chain was out of reach" : "");
    });
  });
}

}  // namespace mopred::cli
