// Tests of include/mopred/chain/chain_plan.hpp: stretch-pivot encode/decode of one chain.
#include "mopred/chain/chain_plan.hpp"

#include <atomic>
#include <cstdlib>
#include <new>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include "random_chain.hpp"

// Counting global allocator: lets a test prove that decode allocates nothing.
namespace {
std::atomic<long> g_allocations{0};
}
// The replacement pair is malloc/free on both sides; GCC cannot see that through the replacement.
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
void* operator new(std::size_t n) {
  ++g_allocations;
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace mopred {
namespace {

using testing::Rng;
using ::testing::HasSubstr;

constexpr double kTol = 1e-9;

struct RandomChain {
  std::vector<double> lengths;
  std::vector<int> precedence;
  Positions posture;
};

RandomChain make_chain(Rng& r, int links) {
  RandomChain c;
  c.lengths = testing::random_lengths(r, links);
  c.precedence = testing::random_precedence(r, links);
  c.posture = testing::random_posture(r, c.lengths);
  return c;
}

bool is_stretch(ParamKind k) { return k == ParamKind::Qs || k == ParamKind::Qd || k == ParamKind::Q; }

RC_GTEST_PROP(ChainCodingProperty, EncodeThenDecodeReproducesThePosture, ()) {
  const int links = *rc::gen::inRange(2, 16);
  Rng r(*rc::gen::arbitrary<std::uint64_t>());
  const RandomChain c = make_chain(r, links);
  const ChainPlan plan(links, c.precedence);
  ChainWorkspace ws(plan);
  Eigen::VectorXd p(plan.param_count());
  encode_chain(plan, c.posture, p, ws);
  RC_ASSERT(p.allFinite());
  for (int i = 0; i < plan.param_count(); ++i)
    if (is_stretch(plan.param_kind(i))) RC_ASSERT(p[i] >= 0.0 && p[i] <= 1.0);
  const ChainLengths len(plan, ws.measured);
  Positions x = Positions::Zero(3, links + 1);
  x.col(0) = c.posture.col(0);
  x.col(links) = c.posture.col(links);
  decode_chain(plan, len, p, x, ws);
  RC_ASSERT((x - c.posture).cwiseAbs().maxCoeff() < kTol);
}

RC_GTEST_PROP(ChainCodingProperty, AnyParametersDecodeValidlyForNewLengthsAndEndpoints, ()) {
  const int links = *rc::gen::inRange(2, 16);
  Rng r(*rc::gen::arbitrary<std::uint64_t>());
  const ChainPlan plan(links, testing::random_precedence(r, links));
  const std::vector<double> lengths = testing::random_lengths(r, links);
  const ChainLengths len(plan, lengths);
  ChainWorkspace ws(plan);
  const Eigen::VectorXd p = testing::random_params(r, plan);
  Positions x = Positions::Zero(3, links + 1);
  testing::random_endpoints(r, len, x);
  const Positions ends = x;
  decode_chain(plan, len, p, x, ws);
  RC_ASSERT(x.allFinite());
  RC_ASSERT(testing::max_length_error(x, lengths) < kTol);
  RC_ASSERT(x.col(0) == ends.col(0));
  RC_ASSERT(x.col(links) == ends.col(links));
}

RC_GTEST_PROP(ChainCodingProperty, WeightedAverageOfPosturesDecodesValidly, ()) {
  const int links = *rc::gen::inRange(2, 16);
  const int count = *rc::gen::inRange(2, 6);
  Rng r(*rc::gen::arbitrary<std::uint64_t>());
  const ChainPlan plan(links, testing::random_precedence(r, links));
  ChainWorkspace ws(plan);
  Eigen::VectorXd mean = Eigen::VectorXd::Zero(plan.param_count());
  double total_weight = 0.0;
  for (int k = 0; k < count; ++k) {  // several subjects: different lengths, different postures
    const auto lengths = testing::random_lengths(r, links);
    Eigen::VectorXd p(plan.param_count());
    encode_chain(plan, testing::random_posture(r, lengths), p, ws);
    const double w = r.uniform(0.1, 1.0);
    mean += w * p;
    total_weight += w;
  }
  mean /= total_weight;
  const std::vector<double> lengths = testing::random_lengths(r, links);
  const ChainLengths len(plan, lengths);
  Positions x = Positions::Zero(3, links + 1);
  testing::random_endpoints(r, len, x);
  decode_chain(plan, len, mean, x, ws);
  RC_ASSERT(x.allFinite());
  RC_ASSERT(testing::max_length_error(x, lengths) < kTol);
}

RC_GTEST_PROP(ChainCodingProperty, DecodeThenEncodeReturnsTheParameters, ()) {
  // The q maps are inverse to each other: parameters -> posture -> the same parameters (normals
  // up to their projection onto the plane orthogonal to the axis), away from degenerate ranges.
  const int links = *rc::gen::inRange(2, 12);
  Rng r(*rc::gen::arbitrary<std::uint64_t>());
  const ChainPlan plan(links, testing::random_precedence(r, links));
  const std::vector<double> lengths = testing::random_lengths(r, links);
  const ChainLengths len(plan, lengths);
  ChainWorkspace ws(plan);
  Eigen::VectorXd p(plan.param_count());
  for (int i = 0; i < plan.param_count(); ++i)
    p[i] = is_stretch(plan.param_kind(i)) ? r.uniform(0.05, 0.95) : r.uniform(-1.0, 1.0);
  Positions x = Positions::Zero(3, links + 1);
  x.col(0) = Vec3::Zero();
  x.col(links) = r.uniform(len.min_reach_m() + 0.05 * (len.total_m() - len.min_reach_m()),
                           len.total_m() * 0.95 + 0.05 * len.min_reach_m()) * r.unit();
  decode_chain(plan, len, p, x, ws);
  Eigen::VectorXd back(plan.param_count());
  encode_chain(plan, x, back, ws);
  for (std::size_t s = 0; s < plan.steps().size(); ++s) {
    const PivotStep& st = plan.steps()[s];
    const Vec3 u = (x.col(st.distal) - x.col(st.proximal)).normalized();
    const int n = st.param_offset + st.stretch_count();
    Vec3 given = p.segment<3>(n);
    given = (given - given.dot(u) * u).normalized();
    RC_ASSERT((back.segment<3>(n) - given).norm() < 1e-6);
    for (int k = 0; k < st.stretch_count(); ++k)
      RC_ASSERT(std::abs(back[st.param_offset + k] - p[st.param_offset + k]) < 1e-6);
  }
}

TEST(ChainPlan, HasExactly2lMinus3DegreesOfFreedom) {
  for (int links = 2; links <= 15; ++links) {
    Rng r(static_cast<std::uint64_t>(links));
    const ChainPlan plan(links, testing::random_precedence(r, links));
    int stretch = 0;
    for (const PivotStep& s : plan.steps()) stretch += s.stretch_count();
    // One stretch value per stretch parameter, one angle per normal (3 values, 2 redundant).
    EXPECT_EQ(stretch + static_cast<int>(plan.steps().size()), 2 * links - 3) << links << " links";
    EXPECT_EQ(plan.dof(), 2 * links - 3);
    EXPECT_EQ(static_cast<int>(plan.steps().size()), links - 1);  // every interior marker once
  }
}

TEST(ChainPlan, FollowsPrecedenceThenMiddleRule) {
  // The paper's main chain: 10 links, precedence C7/T1 (5), left hip (3), right shoulder (6),
  // right elbow (7), left knee (2).
  const std::vector<int> prec{5, 3, 6, 7, 2};
  const ChainPlan plan(10, prec);
  std::vector<int> medials;
  for (const PivotStep& s : plan.steps()) medials.push_back(s.medial);
  // Pre-order: root, proximal subtree, distal subtree. Unlisted: the (proximal) middle marker.
  EXPECT_THAT(medials, ::testing::ElementsAre(5, 3, 2, 1, 4, 6, 7, 8, 9));
  EXPECT_EQ(plan.steps()[0].kind, StepKind::StretchBoth);
  EXPECT_EQ(plan.steps()[2].kind, StepKind::StretchProximal);  // LKNEE in LBOF..LHIP
  EXPECT_EQ(plan.steps()[3].kind, StepKind::NormalOnly);       // LANKLE
  EXPECT_EQ(plan.steps()[5].kind, StepKind::StretchDistal);    // RSHOULDER in C7T1..grip
  EXPECT_EQ(plan.param_count(), 8 + 9 * 3);
}

TEST(ChainPlan, RejectsBadTopology) {
  EXPECT_THAT([] { ChainPlan p(1, std::vector<int>{}); }, ::testing::ThrowsMessage<ParameterError>(HasSubstr("at least two links, got 1")));
  EXPECT_THAT([] { ChainPlan p(4, std::vector<int>{4}); }, ::testing::ThrowsMessage<ParameterError>(HasSubstr("pivot index 4 is not interior (expected 1..3)")));
  EXPECT_THAT([] { ChainPlan p(4, std::vector<int>{2, 2}); }, ::testing::ThrowsMessage<ParameterError>(HasSubstr("pivot index 2 twice")));
}

TEST(ChainLengths, RejectsZeroNegativeNonFiniteAndWrongCount) {
  const ChainPlan plan(3, std::vector<int>{});
  EXPECT_THAT([&] { ChainLengths l(plan, std::vector<double>{0.3, 0.0, 0.2}); },
              ::testing::ThrowsMessage<LengthError>(HasSubstr("link 1 has length 0 m; expected a finite length > 0")));
  EXPECT_THAT([&] { ChainLengths l(plan, std::vector<double>{0.3, -1.0, 0.2}); },
              ::testing::ThrowsMessage<LengthError>(HasSubstr("link 1 has length -1 m")));
  EXPECT_THAT([&] { ChainLengths l(plan, std::vector<double>{0.3, std::nan(""), 0.2}); },
              ::testing::ThrowsMessage<LengthError>(HasSubstr("link 1 has length nan")));
  EXPECT_THAT([&] { ChainLengths l(plan, std::vector<double>{0.3, 0.2}); },
              ::testing::ThrowsMessage<LengthError>(HasSubstr("expected 3 link lengths, got 2")));
}

class TwoArmChain : public ::testing::Test {
 protected:
  // Upper arm 0.3 m, forearm 0.25 m, hand 0.1 m.
  std::vector<double> lengths{0.3, 0.25, 0.1};
  ChainPlan plan{3, std::vector<int>{1}};
  ChainLengths len{plan, lengths};
  ChainWorkspace ws{plan};
  Eigen::VectorXd params = Eigen::VectorXd::Constant(plan.param_count(), 0.5);
  Positions at(const Vec3& distal) {
    Positions x = Positions::Zero(3, 4);
    x.col(3) = distal;
    return x;
  }
};

TEST_F(TwoArmChain, TooFarIsATypedErrorWithTheDistances) {
  Positions x = at(Vec3(0.7, 0, 0));
  try {
    decode_chain(plan, len, params, x, ws);
    FAIL() << "expected UnreachableError";
  } catch (const UnreachableError& e) {
    EXPECT_DOUBLE_EQ(e.distance_m(), 0.7);
    EXPECT_DOUBLE_EQ(e.max_reach_m(), 0.65);
    EXPECT_DOUBLE_EQ(e.min_reach_m(), 0.0);
    EXPECT_THAT(e.what(), HasSubstr("endpoints 0.7 m apart; the chain spans 0 to 0.65 m (too far)"));
  }
}

TEST_F(TwoArmChain, TooCloseIsATypedErrorWithTheDistances) {
  const std::vector<double> dominant{0.8, 0.25, 0.1};  // minimum reach 2 * 0.8 - 1.15 = 0.45
  const ChainLengths l2(plan, dominant);
  Positions x = at(Vec3(0.2, 0, 0));
  try {
    decode_chain(plan, l2, params, x, ws);
    FAIL() << "expected UnreachableError";
  } catch (const UnreachableError& e) {
    EXPECT_NEAR(e.min_reach_m(), 0.45, 1e-15);
    EXPECT_THAT(e.what(), HasSubstr("(too close)"));
  }
}

TEST_F(TwoArmChain, NearestReachableIsFlaggedAndValid) {
  Positions x = at(Vec3(0.0, 0.9, 0.0));
  DecodeOptions o;
  o.nearest_reachable = true;
  const DecodeReport r = decode_chain(plan, len, params, x, ws, o);
  EXPECT_TRUE(r.clamped);
  EXPECT_DOUBLE_EQ(r.requested_distance_m, 0.9);
  EXPECT_DOUBLE_EQ(r.achieved_distance_m, 0.65);
  EXPECT_LT(testing::max_length_error(x, lengths), kTol);
  EXPECT_LT((x.col(3) - Vec3(0, 0.65, 0)).norm(), 1e-15);  // moved along the axis
}

TEST_F(TwoArmChain, CollinearPostureEncodesWithoutNaNAndDecodesBack) {
  Positions straight(3, 4);
  straight << 0, 0.3, 0.55, 0.65, 0, 0, 0, 0, 0, 0, 0, 0;
  encode_chain(plan, straight, params, ws);
  ASSERT_TRUE(params.allFinite());
  // The root normal falls back to the unit vector orthogonal to the axis nearest world +Y.
  EXPECT_NEAR(params.segment<3>(plan.steps()[0].param_offset + 1).dot(Vec3::UnitY()), 1.0, 1e-12);
  Positions x = at(Vec3(0.65, 0, 0));
  decode_chain(plan, len, params, x, ws);
  EXPECT_LT((x - straight).cwiseAbs().maxCoeff(), kTol);
}

TEST(ChainConditioning, ExactlyStraightChainRoundTripsToSqrtRounding) {
  // A collinear pivot is the worst case: the medial's distance from the axis, h, comes from
  // sqrt(l_p^2 - a^2), so a rounding error e (~1e-16 m) in a length becomes sqrt(2 l e) ~ 1e-8 m
  // across the axis. Segment lengths stay exact; the bound documented is 1e-7 m per metre.
  Rng r(11);
  for (int links = 2; links <= 15; ++links) {
    const auto lengths = testing::random_lengths(r, links);
    Positions x(3, links + 1);
    const Vec3 dir = r.unit();
    x.col(0) = Vec3(0.1, 0.2, 0.3);
    for (int i = 0; i < links; ++i) x.col(i + 1) = x.col(i) + lengths[i] * dir;
    const ChainPlan plan(links, testing::random_precedence(r, links));
    ChainWorkspace ws(plan);
    Eigen::VectorXd p(plan.param_count());
    encode_chain(plan, x, p, ws);
    ASSERT_TRUE(p.allFinite());
    const ChainLengths len(plan, ws.measured);
    Positions y = Positions::Zero(3, links + 1);
    y.col(0) = x.col(0);
    y.col(links) = x.col(links);
    decode_chain(plan, len, p, y, ws);
    const double total = std::accumulate(lengths.begin(), lengths.end(), 0.0);
    EXPECT_LT((y - x).cwiseAbs().maxCoeff(), 1e-7 * total) << links << " links";
    EXPECT_LT(testing::max_length_error(y, ws.measured), kTol);
  }
}

TEST_F(TwoArmChain, NormalParallelToTheAxisFallsBackWithoutNaN) {
  params.setConstant(0.5);
  params.segment<3>(1) = Vec3(1, 0, 0);  // root normal along the axis: no plane
  Positions x = at(Vec3(0.5, 0, 0));
  decode_chain(plan, len, params, x, ws);
  EXPECT_TRUE(x.allFinite());
  EXPECT_LT(testing::max_length_error(x, lengths), kTol);
  params.segment<3>(1).setZero();  // zero normal
  decode_chain(plan, len, params, x, ws);
  EXPECT_TRUE(x.allFinite());
  EXPECT_LT(testing::max_length_error(x, lengths), kTol);
}

TEST_F(TwoArmChain, CoincidentEndpointsDecodeWithoutNaN) {
  const std::vector<double> equal{0.3, 0.2, 0.1};  // 0.3 = 0.2 + 0.1: can close to a loop
  const ChainLengths l2(plan, equal);
  Positions x = at(Vec3::Zero());
  decode_chain(plan, l2, params, x, ws);
  EXPECT_TRUE(x.allFinite());
  EXPECT_LT(testing::max_length_error(x, equal), kTol);
}

TEST_F(TwoArmChain, RejectsNonFiniteAndMisSizedInput) {
  Positions x = at(Vec3(0.5, 0, 0));
  params[2] = std::nan("");
  EXPECT_THAT([&] { decode_chain(plan, len, params, x, ws); },
              ::testing::ThrowsMessage<ParameterError>(HasSubstr("parameter 2 is not finite")));
  Eigen::VectorXd short_params(3);
  EXPECT_THAT([&] { decode_chain(plan, len, short_params, x, ws); },
              ::testing::ThrowsMessage<ParameterError>(HasSubstr("expected a parameter vector of 7 values, got 3")));
  Positions dup = Positions::Zero(3, 4);
  dup.col(2) = Vec3(0.3, 0, 0);
  dup.col(3) = Vec3(0.4, 0, 0);
  params.setConstant(0.5);
  EXPECT_THAT([&] { encode_chain(plan, dup, params, ws); },
              ::testing::ThrowsMessage<LengthError>(HasSubstr("markers 0 and 1 of the chain coincide")));
  Positions inf = at(Vec3(std::numeric_limits<double>::infinity(), 0, 0));
  EXPECT_THAT([&] { decode_chain(plan, len, params, inf, ws); },
              ::testing::ThrowsMessage<ParameterError>(HasSubstr("endpoint of the chain is not finite")));
}

TEST(ChainDecode, AllocatesNothing) {
  Rng r(7);
  const ChainPlan plan(10, std::vector<int>{5, 3, 6, 7, 2});
  const auto lengths = testing::random_lengths(r, 10);
  const ChainLengths len(plan, lengths);
  ChainWorkspace ws(plan);
  const Eigen::VectorXd p = testing::random_params(r, plan);
  Positions x = Positions::Zero(3, 11);
  testing::random_endpoints(r, len, x);
  decode_chain(plan, len, p, x, ws);  // warm
  const long before = g_allocations.load();
  for (int i = 0; i < 100; ++i) decode_chain(plan, len, p, x, ws);
  EXPECT_EQ(g_allocations.load() - before, 0);
}

TEST(ChainParamNames, NameTheMedialMarkerAndKind) {
  const ChainPlan plan(3, std::vector<int>{1});
  const std::vector<std::string> names{"SHOULDER", "ELBOW", "WRIST", "HAND"};
  EXPECT_EQ(param_name(plan, 0, names), "ELBOW.q");
  EXPECT_EQ(param_name(plan, 1, names), "ELBOW.nx");
  EXPECT_EQ(param_name(plan, 4, names), "WRIST.nx");
}

}  // namespace
}  // namespace mopred
