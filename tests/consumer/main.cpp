// Uses the installed mopred::core: decodes a three-link arm and checks the segment lengths.
#include <cmath>
#include <cstdio>
#include <vector>

#include <mopred/chain/chain_plan.hpp>

int main() {
  const std::vector<int> precedence{1};
  const mopred::ChainPlan plan(3, precedence);
  const std::vector<double> lengths{0.30, 0.26, 0.08};
  const mopred::ChainLengths len(plan, lengths);
  mopred::ChainWorkspace ws(plan);
  Eigen::VectorXd params = Eigen::VectorXd::Constant(plan.param_count(), 0.5);
  mopred::Positions x = mopred::Positions::Zero(3, 4);
  x.col(3) = mopred::Vec3(0.4, -0.2, 0.1);
  mopred::decode_chain(plan, len, params, x, ws);
  for (int i = 0; i < 3; ++i)
    if (std::abs((x.col(i + 1) - x.col(i)).norm() - lengths[i]) > 1e-12) return 1;
  std::printf("consumer: decoded a 3-link arm with mopred::core, lengths exact\n");
  return 0;
}
