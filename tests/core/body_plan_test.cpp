// Tests of include/mopred/chain/body_plan.hpp: whole-body coding on the shipped humosim23 linkage.
#include "mopred/chain/body_plan.hpp"

#include <set>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include "mopred/io/linkage_json.hpp"
#include "random_chain.hpp"

namespace mopred {
namespace {

const io::LinkageFile& humosim() {
  static const io::LinkageFile f = io::load_linkage(MOPRED_SOURCE_DIR "/linkages/humosim23.json");
  return f;
}

double max_length_error(const Linkage& lk, const Positions& x, const std::vector<double>& lengths) {
  const auto got = measure_link_lengths(lk, x);
  double worst = 0;
  for (std::size_t i = 0; i < got.size(); ++i) worst = std::max(worst, std::abs(got[i] - lengths[i]));
  return worst;
}

TEST(BodyPlan, HumosimHasThePapersChainsAndParameters) {
  const BodyPlan plan(humosim().linkage);
  ASSERT_EQ(plan.chain_count(), 5);
  EXPECT_EQ(humosim().linkage.chains()[0].link_count(), 10);
  // 35 (main) + 11 (right leg) + 15 (left arm) + 6 (head) + 3 (sternum)
  EXPECT_EQ(plan.param_count(), 70);
  const auto names = plan.param_names();
  EXPECT_EQ(std::set<std::string>(names.begin(), names.end()).size(), names.size());
  EXPECT_EQ(names[0], "main/C7T1.qs");
  EXPECT_EQ(names.back(), "sternum/SUPSTERNALE.dz");
}

TEST(BodyPlan, ReferencePostureRoundTripsExactly) {
  const io::LinkageFile& f = humosim();
  const BodyPlan plan(f.linkage);
  BodyWorkspace ws(plan);
  Eigen::VectorXd p(plan.param_count());
  encode_body(plan, *f.reference_posture, p, ws);
  const BodyLengths len(plan, measure_link_lengths(f.linkage, *f.reference_posture));
  Positions x = Positions::Zero(3, f.linkage.marker_count());
  for (int m : f.linkage.input_markers()) x.col(m) = f.reference_posture->col(m);
  decode_body(plan, len, p, x, ws);
  EXPECT_LT((x - *f.reference_posture).cwiseAbs().maxCoeff(), 1e-12);
}

RC_GTEST_PROP(BodyPlanProperty, RandomBodyPosturesRoundTripAndRetargetValidly, ()) {
  // A random valid body posture: decode random parameters with random lengths near the
  // reference (+-30 %) and the inputs near the reference; then encode it, and decode the code
  // for another random subject: every segment length exact, inputs untouched, no NaN.
  const io::LinkageFile& f = humosim();
  const Linkage& lk = f.linkage;
  const BodyPlan plan(lk);
  BodyWorkspace ws(plan);
  testing::Rng r(*rc::gen::arbitrary<std::uint64_t>());
  const auto ref_len = measure_link_lengths(lk, *f.reference_posture);
  auto random_subject = [&] {
    std::vector<double> l = ref_len;
    const double scale = r.uniform(0.85, 1.15);
    for (double& x : l) x *= scale * r.uniform(0.9, 1.1);
    return l;
  };
  auto random_inputs = [&](Positions& x) {
    for (int m : lk.input_markers())
      x.col(m) = f.reference_posture->col(m) + Vec3(r.uniform(-0.08, 0.08), r.uniform(-0.08, 0.08), r.uniform(-0.08, 0.08));
    x.col(lk.input_markers()[0]) = f.reference_posture->col(lk.input_markers()[0]);
  };
  Eigen::VectorXd p(plan.param_count());
  encode_body(plan, *f.reference_posture, p, ws);
  for (int i = 0; i < plan.param_count(); ++i) p[i] += r.uniform(-0.05, 0.05);  // perturbed code
  for (int i = 0; i < plan.param_count(); ++i) p[i] = std::clamp(p[i], -1.0, 1.0);
  for (int c = 0; c < plan.chain_count(); ++c)
    if (const ChainPlan* cp = plan.closed_plan(c))
      for (int i = 0; i < cp->param_count(); ++i) {
        const ParamKind k = cp->param_kind(i);
        if (k == ParamKind::Qs || k == ParamKind::Qd || k == ParamKind::Q)
          // Away from exactly 0 and 1: a fully stretched or folded pivot is collinear, where the
          // apex is only determined to sqrt(rounding) (docs/stretch-pivot.md, "Conditioning").
          p[plan.chain_offset(c) + i] = std::clamp(p[plan.chain_offset(c) + i], 1e-3, 1.0 - 1e-3);
      }
  const auto len1 = random_subject();
  Positions x = Positions::Zero(3, lk.marker_count());
  random_inputs(x);
  DecodeOptions opt;
  opt.nearest_reachable = true;  // inputs are random; a short subject may not reach
  const bool stretched = decode_body(plan, BodyLengths(plan, len1), p, x, ws, opt).clamped;
  RC_ASSERT(x.allFinite());
  RC_ASSERT(max_length_error(lk, x, len1) < 1e-9);

  Eigen::VectorXd code(plan.param_count());
  encode_body(plan, x, code, ws);
  Positions y = Positions::Zero(3, lk.marker_count());
  for (int m : lk.input_markers()) y.col(m) = x.col(m);
  decode_body(plan, BodyLengths(plan, len1), code, y, ws);
  // A clamped chain is fully stretched, i.e. collinear: there the round trip is only good to
  // sqrt(rounding) across the axis (ChainConditioning test, docs/stretch-pivot.md).
  RC_ASSERT((y - x).cwiseAbs().maxCoeff() < (stretched ? 1e-7 : 1e-9));

  const auto len2 = random_subject();
  Positions z = Positions::Zero(3, lk.marker_count());
  random_inputs(z);
  const Positions inputs = z;
  decode_body(plan, BodyLengths(plan, len2), code, z, ws, opt);
  RC_ASSERT(z.allFinite());
  RC_ASSERT(max_length_error(lk, z, len2) < 1e-9);
  RC_ASSERT(z.col(lk.input_markers()[0]) == inputs.col(lk.input_markers()[0]));
}

TEST(BodyPlan, UnreachableBranchNamesTheChain) {
  const io::LinkageFile& f = humosim();
  const BodyPlan plan(f.linkage);
  BodyWorkspace ws(plan);
  Eigen::VectorXd p(plan.param_count());
  encode_body(plan, *f.reference_posture, p, ws);
  const BodyLengths len(plan, measure_link_lengths(f.linkage, *f.reference_posture));
  Positions x = *f.reference_posture;
  x.col(f.linkage.marker_index("RBOF")) = Vec3(0, -3.0, 0);  // right foot 3 m away
  EXPECT_THAT([&] { decode_body(plan, len, p, x, ws); },
              ::testing::ThrowsMessage<UnreachableError>(::testing::HasSubstr("chain 'right_leg': decode: endpoints")));
  DecodeOptions o;
  o.nearest_reachable = true;
  const BodyDecodeReport r = decode_body(plan, len, p, x, ws, o);
  EXPECT_TRUE(r.clamped);
  EXPECT_EQ(r.clamped_chains, std::vector<int>{1});
}

TEST(BodyPlan, LengthAndSizeErrorsNameTheLink) {
  const io::LinkageFile& f = humosim();
  const BodyPlan plan(f.linkage);
  auto l = measure_link_lengths(f.linkage, *f.reference_posture);
  l[3] = 0.0;
  EXPECT_THAT([&] { BodyLengths b(plan, l); },
              ::testing::ThrowsMessage<LengthError>(::testing::HasSubstr("link LHIP-L5S1 has length 0")));
  l.pop_back();
  EXPECT_THAT([&] { BodyLengths b(plan, l); },
              ::testing::ThrowsMessage<LengthError>(::testing::HasSubstr("expected 22 link lengths for linkage 'humosim23', got 21")));
}

TEST(BodyPlan, DegenerateFreeFrameDoesNotProduceNaN) {
  const io::LinkageFile& f = humosim();
  const BodyPlan plan(f.linkage);
  BodyWorkspace ws(plan);
  Positions x = *f.reference_posture;
  // Put RSHOULDER on the L5S1-C7T1 line: the torso frame has no plane.
  const Vec3 a = x.col(f.linkage.marker_index("L5S1")), b = x.col(f.linkage.marker_index("C7T1"));
  x.col(f.linkage.marker_index("RSHOULDER")) = b + 0.2 * (b - a).normalized();
  Eigen::VectorXd p(plan.param_count());
  encode_body(plan, x, p, ws);
  EXPECT_TRUE(p.allFinite());
  const BodyLengths len(plan, measure_link_lengths(f.linkage, x));
  Positions y = Positions::Zero(3, f.linkage.marker_count());
  for (int m : f.linkage.input_markers()) y.col(m) = x.col(m);
  decode_body(plan, len, p, y, ws);
  EXPECT_LT((y - x).cwiseAbs().maxCoeff(), 1e-9);
}

}  // namespace
}  // namespace mopred
