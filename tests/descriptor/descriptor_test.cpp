// Whole-body descriptor: layout, round trips, validity of decoded motions for averaged
// descriptors, new lengths and new endpoints, and errors.
#include "mopred/descriptor/descriptor.hpp"

#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include "test_motions.hpp"

namespace mopred {
namespace {

using testing::arm3_file;
using testing::humosim23_file;
using testing::make_test_motion;
using testing::MotionShape;

/// Largest deviation of any link length from `lengths` over every frame.
double max_length_error(const Linkage& lk, const Motion& m, const std::vector<double>& lengths) {
  double worst = 0.0;
  for (int f = 0; f < m.frame_count(); ++f) {
    const auto l = measure_link_lengths(lk, m.frame(f));
    for (std::size_t k = 0; k < l.size(); ++k) worst = std::max(worst, std::abs(l[k] - lengths[k]));
  }
  return worst;
}

TEST(descriptor, LayoutFollowsTheLinkage) {
  const Linkage& lk = humosim23_file().linkage;
  const DescriptorPlan plan(lk, 8);
  // end marker: 4 curves; LBOF, RBOF, LFRONTHAND: 3 each; then every body parameter.
  EXPECT_EQ(plan.curve_count(), 4 + 3 * 3 + plan.body().param_count());
  EXPECT_EQ(plan.body_offset(), 13);
  EXPECT_EQ(plan.curve_name(0), "RFRONTHAND.p");
  EXPECT_EQ(plan.curve_kind(0), CurveKind::Progress);
  EXPECT_EQ(plan.curve_kind(3), CurveKind::SinPhi);
  ASSERT_EQ(lk.input_paths().size(), 4U);
  EXPECT_EQ(lk.input_paths()[0].kind, PathKind::Cartesian);  // LBOF
  EXPECT_EQ(lk.input_paths()[1].kind, PathKind::Endpoint);   // RFRONTHAND
  const auto lf = lk.input_paths()[3];
  EXPECT_EQ(lk.marker_name(lf.marker), "LFRONTHAND");
  EXPECT_EQ(lf.kind, PathKind::Relative);
  EXPECT_EQ(lk.marker_name(lf.relative_to), "RFRONTHAND");
  EXPECT_EQ(plan.curve_name(plan.path_offset(3)), "LFRONTHAND.x");
  int logits = 0, normals = 0, directions = 0;
  for (int c = plan.body_offset(); c < plan.curve_count(); ++c) {
    logits += plan.curve_kind(c) == CurveKind::LogitQ;
    normals += plan.curve_kind(c) == CurveKind::Normal;
    directions += plan.curve_kind(c) == CurveKind::Direction;
  }
  EXPECT_EQ(directions, 3 * 3);  // head (2 links) and sternum (1 link)
  EXPECT_EQ(normals % 3, 0);
  EXPECT_GT(logits, 0);
  EXPECT_EQ(logits + normals + directions, plan.body().param_count());
}

TEST(descriptor, RoundTripOfASmoothMotionIsCloseAndExactAtTheEnds) {
  const Linkage& lk = humosim23_file().linkage;
  const Motion motion = make_test_motion(humosim23_file());
  double previous = 1.0;
  for (int m : {6, 8, 12, 16}) {
    const DescriptorPlan plan(lk, m);
    const Descriptor d = encode_descriptor(plan, motion);
    EXPECT_EQ(d.m(), m);
    EXPECT_EQ(d.frame_count, motion.frame_count());
    DescriptorWorkspace ws(plan);
    const Motion back = decode_descriptor(plan, d, BodyLengths(plan.body(), d.link_lengths_m), {}, ws);
    ASSERT_EQ(back.frame_count(), motion.frame_count());
    EXPECT_NEAR(back.duration_s(), motion.duration_s(), 1e-12);
    const double err = testing::mean_marker_distance(back, motion);
    EXPECT_LT(err, 5e-3) << "m = " << m;
    EXPECT_LE(err, previous * 1.05) << "more coefficients should not fit worse (m = " << m << ")";
    previous = err;
    const int end = lk.end_marker();
    EXPECT_EQ(back.at(0, end), motion.at(0, end));
    EXPECT_EQ(back.at(back.frame_count() - 1, end), motion.at(motion.frame_count() - 1, end));
    EXPECT_LT(max_length_error(lk, back, d.link_lengths_m), 1e-9);
  }
}

TEST(descriptor, MeasuredLengthsAreThoseOfTheMotion) {
  const Linkage& lk = humosim23_file().linkage;
  const Motion motion = make_test_motion(humosim23_file(), {.length_scale = 1.1});
  const DescriptorPlan plan(lk);
  const Descriptor d = encode_descriptor(plan, motion);
  const auto ref = measure_link_lengths(lk, *humosim23_file().reference_posture);
  for (std::size_t k = 0; k < ref.size(); ++k) EXPECT_NEAR(d.link_lengths_m[k], 1.1 * ref[k], 1e-9) << k;
}

TEST(descriptor, DecodeToNewTimingGivesTheRequestedFramesAndDuration) {
  const Linkage& lk = humosim23_file().linkage;
  const DescriptorPlan plan(lk);
  const Descriptor d = encode_descriptor(plan, make_test_motion(humosim23_file()));
  DescriptorWorkspace ws(plan);
  DecodeRequest req;
  req.duration_s = 2.0;
  req.rate_hz = 30.0;
  const Motion out = decode_descriptor(plan, d, BodyLengths(plan.body(), d.link_lengths_m), req, ws);
  EXPECT_EQ(out.frame_count(), 61);
  EXPECT_NEAR(out.duration_s(), 2.0, 1e-12);
}

TEST(descriptor, DisplacementAnchorMovesThePathAndRelativePathFollowsItsReference) {
  const Linkage& arm = arm3_file().linkage;
  const DescriptorPlan plan(arm);
  const Motion motion = make_test_motion(arm3_file(), {.hand_shift = Vec3(0.1, -0.1, 0.15)});
  const Descriptor d = encode_descriptor(plan, motion);
  ASSERT_EQ(arm.input_paths()[0].kind, PathKind::Displacement);
  DescriptorWorkspace ws(plan);
  const Vec3 shift(0.02, -0.03, 0.01);
  DecodeRequest req;
  req.anchors = {d.anchors[0] + shift, std::nullopt};
  const BodyLengths lengths(plan.body(), d.link_lengths_m);
  const Motion a = decode_descriptor(plan, d, lengths, {}, ws);
  const Motion b = decode_descriptor(plan, d, lengths, req, ws);
  const int sh = arm.marker_index("RSHOULDER");
  for (int f = 0; f < a.frame_count(); f += 10) EXPECT_LT((b.at(f, sh) - a.at(f, sh) - shift).norm(), 1e-12) << f;

  // humosim23: the left grip keeps the decoded offset from the right grip (when not clamped).
  const Linkage& lk = humosim23_file().linkage;
  const DescriptorPlan hp(lk);
  const Motion hm = make_test_motion(humosim23_file());
  const Descriptor hd = encode_descriptor(hp, hm);
  DescriptorWorkspace hws(hp);
  DescriptorDecodeReport rep;
  DecodeRequest moved;
  moved.target = hd.target + Vec3(0.05, 0.0, 0.02);
  const Motion out = decode_descriptor(hp, hd, BodyLengths(hp.body(), hd.link_lengths_m), moved, hws, &rep);
  const int rf = lk.marker_index("RFRONTHAND"), lf = lk.marker_index("LFRONTHAND");
  bool left_clamped = false;
  for (const auto& c : rep.clamps) left_clamped |= c.chain == "left_arm";
  if (!left_clamped) {
    const Vec3 offset0 = hm.at(0, lf) - hm.at(0, rf);
    EXPECT_LT((out.at(0, lf) - out.at(0, rf) - offset0).norm(), 2e-3);
  }
  EXPECT_EQ(out.at(out.frame_count() - 1, rf), *moved.target);
}

// Validity of any average of descriptors, for new segment lengths and endpoints.
RC_GTEST_PROP(descriptor, AveragedDescriptorsDecodeToValidMotions, ()) {
  const Linkage& lk = humosim23_file().linkage;
  static const DescriptorPlan plan(lk);
  MotionShape a, b;
  a.hand_shift = Vec3(*rc::gen::inRange(0, 300) / 1000.0, -*rc::gen::inRange(0, 300) / 1000.0, *rc::gen::inRange(0, 300) / 1000.0);
  b.hand_shift = Vec3(*rc::gen::inRange(-100, 300) / 1000.0, *rc::gen::inRange(-200, 100) / 1000.0, *rc::gen::inRange(-200, 300) / 1000.0);
  a.phase = *rc::gen::inRange(0, 628) / 100.0;
  b.phase = *rc::gen::inRange(0, 628) / 100.0;
  b.frames = *rc::gen::inRange(20, 120);
  b.length_scale = *rc::gen::inRange(85, 115) / 100.0;
  const Descriptor da = encode_descriptor(plan, make_test_motion(humosim23_file(), a));
  const Descriptor db = encode_descriptor(plan, make_test_motion(humosim23_file(), b));
  const double w = *rc::gen::inRange(0, 1001) / 1000.0;
  Descriptor avg = da;
  avg.coefficients = w * da.coefficients + (1 - w) * db.coefficients;
  avg.duration_s = w * da.duration_s + (1 - w) * db.duration_s;
  // New subject: every segment scaled independently by 0.85..1.15.
  std::vector<double> len = da.link_lengths_m;
  for (double& l : len) l *= *rc::gen::inRange(85, 116) / 100.0;
  // New endpoints near the reference hand.
  DecodeRequest req;
  req.start = da.start + Vec3(*rc::gen::inRange(-100, 100), *rc::gen::inRange(-100, 100), *rc::gen::inRange(-100, 100)) / 1000.0;
  req.target = da.target + Vec3(*rc::gen::inRange(-150, 150), *rc::gen::inRange(-150, 150), *rc::gen::inRange(-150, 150)) / 1000.0;
  DescriptorWorkspace ws(plan);
  DescriptorDecodeReport rep;
  Motion out = [&] {
    try {
      return decode_descriptor(plan, avg, BodyLengths(plan.body(), len), req, ws, &rep);
    } catch (const UnreachableError&) {
      RC_DISCARD("endpoints out of reach for these lengths");
    }
  }();
  RC_ASSERT(out.data().allFinite());
  RC_ASSERT(max_length_error(lk, out, len) < 1e-9);
  const int end = lk.end_marker();
  RC_ASSERT(out.at(0, end) == *req.start);
  RC_ASSERT(out.at(out.frame_count() - 1, end) == *req.target);
}

DescriptorOptions coding(const std::string& name) {
  DescriptorOptions o;
  parse_coding(name, o);
  return o;
}

const std::vector<std::string> kCodings = {"polar+world", "vector+world", "polar+transport", "vector+transport"};

TEST(descriptor_coding, LayoutOfTheRadialVectorAndTransportCodings) {
  const Linkage& arm = arm3_file().linkage;
  const DescriptorPlan paper(arm, 8);
  EXPECT_EQ(paper.coding_name(), "polar+world");
  EXPECT_EQ(paper.transported_normal(), -1);
  EXPECT_EQ(paper.end_curve_count(), 4);
  const DescriptorPlan plan(arm, 8, coding("vector+transport"));
  EXPECT_EQ(plan.coding_name(), "vector+transport");
  EXPECT_EQ(plan.end_curve_count(), 3);
  const std::vector<std::string> names = {"RWRIST.p",    "RWRIST.w1",   "RWRIST.w2",   "RSHOULDER.x", "RSHOULDER.y",
                                          "RSHOULDER.z", "main/RELBOW.tx", "main/RELBOW.ty", "main/RELBOW.tz"};
  EXPECT_EQ(plan.curve_names(), names);
  EXPECT_EQ(plan.curve_kind(1), CurveKind::RadialZero);
  EXPECT_EQ(plan.curve_kind(2), CurveKind::RadialQuarter);
  EXPECT_EQ(plan.transported_normal(), 0);  // the elbow's normal is the only body parameter block
  // humosim23: only the main chain's root pivot (C7T1) is transported.
  const DescriptorPlan body(humosim23_file().linkage, 8, coding("polar+transport"));
  ASSERT_GE(body.transported_normal(), 0);
  const std::string& tx = body.curve_name(body.body_offset() + body.transported_normal());
  EXPECT_EQ(tx, "main/C7T1.tx");
  int transported = 0;
  for (const auto& n : body.curve_names()) transported += n.ends_with(".tx");
  EXPECT_EQ(transported, 1);
}

TEST(descriptor_coding, CodingNamesAreCheckedAndDescriptorsOfAnotherCodingRefused) {
  DescriptorOptions o;
  for (const auto& name : kCodings) {
    parse_coding(name, o);
    EXPECT_EQ(coding_name(o), name);
  }
  for (const std::string bad : {"", "vector", "polar+", "cartesian+world", "vector+transport+x"}) {
    try {
      parse_coding(bad, o);
      FAIL() << bad;
    } catch (const ParameterError& e) {
      EXPECT_NE(std::string(e.what()).find("expected polar+world"), std::string::npos) << e.what();
    }
  }
  // Same curve count, another meaning: refused by name, not silently misread.
  const Linkage& arm = arm3_file().linkage;
  const DescriptorPlan world(arm, 8), transport(arm, 8, coding("polar+transport"));
  const Descriptor d = encode_descriptor(world, make_test_motion(arm3_file()));
  DescriptorWorkspace ws(transport);
  try {
    (void)decode_descriptor(transport, d, BodyLengths(transport.body(), d.link_lengths_m), {}, ws);
    FAIL();
  } catch (const ParameterError& e) {
    EXPECT_NE(std::string(e.what()).find("coded polar+world, the plan codes polar+transport"), std::string::npos)
        << e.what();
  }
}

TEST(descriptor_coding, RoundTripIsCloseAndExactAtTheEndsInEveryCoding) {
  for (const auto* file : {&arm3_file(), &humosim23_file()}) {
    const Linkage& lk = file->linkage;
    const Motion motion = make_test_motion(*file);
    for (const auto& name : kCodings) {
      const DescriptorPlan plan(lk, 8, coding(name));
      const Descriptor d = encode_descriptor(plan, motion);
      EXPECT_EQ(d.radial, plan.options().radial);
      EXPECT_EQ(d.normals, plan.options().normals);
      DescriptorWorkspace ws(plan);
      const Motion out = decode_descriptor(plan, d, BodyLengths(plan.body(), d.link_lengths_m), {}, ws);
      ASSERT_EQ(out.frame_count(), motion.frame_count());
      EXPECT_LT(testing::mean_marker_distance(out, motion), 2e-3) << lk.id() << " " << name;
      EXPECT_LT(max_length_error(lk, out, d.link_lengths_m), 1e-9);
      const int end = lk.end_marker();
      EXPECT_EQ(out.at(0, end), d.start);
      EXPECT_EQ(out.at(out.frame_count() - 1, end), d.target);
    }
  }
}

// Any finite coefficients, in every coding, for new lengths, endpoints and shoulder (including
// an arm pointing straight up, the transport frame's singular direction): exact lengths, the
// wrist exactly on start and target, no NaN.
RC_GTEST_PROP(descriptor_coding, AnyCoefficientsDecodeToValidArmMotions, ()) {
  const Linkage& lk = arm3_file().linkage;
  static const std::vector<DescriptorPlan> plans = [] {
    std::vector<DescriptorPlan> v;
    for (const auto& name : kCodings) v.emplace_back(arm3_file().linkage, 8, coding(name));
    return v;
  }();
  const DescriptorPlan& plan = plans[static_cast<std::size_t>(*rc::gen::inRange(0, 4))];
  Descriptor d = encode_descriptor(plan, make_test_motion(arm3_file()));
  // Random end-marker and elbow curves (the shoulder's displacement path is kept: moved by
  // metres it would leave every target out of reach).
  for (Eigen::Index r = 0; r < d.coefficients.rows(); ++r)
    for (int c = 0; c < plan.curve_count(); ++c) {
      const CurveKind k = plan.curve_kind(c);
      if (k == CurveKind::PathX || k == CurveKind::PathY || k == CurveKind::PathZ) continue;
      if (*rc::gen::inRange(0, 3) == 0) d.coefficients(r, c) = *rc::gen::inRange(-3000, 3001) / 1000.0;
    }
  if (*rc::gen::inRange(0, 4) == 0)  // a vanishing normal
    d.coefficients.middleCols(plan.body_offset(), 3).setZero();
  std::vector<double> len = d.link_lengths_m;
  for (double& l : len) l *= *rc::gen::inRange(80, 121) / 100.0;
  std::size_t sp = 0;  // the shoulder's input path
  while (lk.input_paths()[sp].kind != PathKind::Displacement) ++sp;
  const Vec3 shoulder = d.anchors[sp] + Vec3(*rc::gen::inRange(-50, 51), *rc::gen::inRange(-50, 51), *rc::gen::inRange(-50, 51)) / 1000.0;
  const double reach = 0.95 * (len[0] + len[1]);
  auto point = [&] {
    const int kind = *rc::gen::inRange(0, 4);
    if (kind == 0) return Vec3(shoulder + Vec3(0, 0, reach * *rc::gen::inRange(30, 101) / 100.0));  // straight up
    if (kind == 1) return Vec3(shoulder + Vec3(0, 0, -reach * *rc::gen::inRange(30, 101) / 100.0));  // straight down
    Vec3 dir(*rc::gen::inRange(-100, 101), *rc::gen::inRange(-100, 101), *rc::gen::inRange(-100, 101));
    if (dir.norm() < 1.0) dir = Vec3::UnitX();
    return Vec3(shoulder + dir.normalized() * reach * *rc::gen::inRange(30, 101) / 100.0);
  };
  DecodeRequest req;
  req.start = point();
  req.target = point();
  req.anchors.assign(lk.input_paths().size(), std::nullopt);
  req.anchors[sp] = shoulder;
  DescriptorWorkspace ws(plan);
  const Motion out = decode_descriptor(plan, d, BodyLengths(plan.body(), len), req, ws);
  RC_ASSERT(out.data().allFinite());
  RC_ASSERT(max_length_error(lk, out, len) < 1e-9);
  RC_ASSERT(out.at(0, lk.end_marker()) == *req.start);
  RC_ASSERT(out.at(out.frame_count() - 1, lk.end_marker()) == *req.target);
}

// Averages of two descriptors (new lengths and endpoints) in every coding, whole body.
RC_GTEST_PROP(descriptor_coding, AveragedWholeBodyDescriptorsDecodeToValidMotions, ()) {
  const Linkage& lk = humosim23_file().linkage;
  static const std::vector<DescriptorPlan> plans = [] {
    std::vector<DescriptorPlan> v;
    for (const auto& name : kCodings) v.emplace_back(humosim23_file().linkage, 8, coding(name));
    return v;
  }();
  const DescriptorPlan& plan = plans[static_cast<std::size_t>(*rc::gen::inRange(0, 4))];
  MotionShape a, b;
  a.hand_shift = Vec3(*rc::gen::inRange(0, 300), -*rc::gen::inRange(0, 300), *rc::gen::inRange(0, 300)) / 1000.0;
  b.hand_shift = Vec3(*rc::gen::inRange(-100, 300), *rc::gen::inRange(-200, 100), *rc::gen::inRange(-200, 300)) / 1000.0;
  b.phase = *rc::gen::inRange(0, 628) / 100.0;
  b.frames = *rc::gen::inRange(20, 120);
  const Descriptor da = encode_descriptor(plan, make_test_motion(humosim23_file(), a));
  const Descriptor db = encode_descriptor(plan, make_test_motion(humosim23_file(), b));
  const double w = *rc::gen::inRange(0, 1001) / 1000.0;
  Descriptor avg = da;
  avg.coefficients = w * da.coefficients + (1 - w) * db.coefficients;
  std::vector<double> len = da.link_lengths_m;
  for (double& l : len) l *= *rc::gen::inRange(85, 116) / 100.0;
  DecodeRequest req;
  req.start = da.start + Vec3(*rc::gen::inRange(-100, 100), *rc::gen::inRange(-100, 100), *rc::gen::inRange(-100, 100)) / 1000.0;
  req.target = da.target + Vec3(*rc::gen::inRange(-150, 150), *rc::gen::inRange(-150, 150), *rc::gen::inRange(-150, 150)) / 1000.0;
  DescriptorWorkspace ws(plan);
  Motion out = [&] {
    try {
      return decode_descriptor(plan, avg, BodyLengths(plan.body(), len), req, ws);
    } catch (const UnreachableError&) {
      RC_DISCARD("endpoints out of reach for these lengths");
    }
  }();
  RC_ASSERT(out.data().allFinite());
  RC_ASSERT(max_length_error(lk, out, len) < 1e-9);
  RC_ASSERT(out.at(0, lk.end_marker()) == *req.start);
  RC_ASSERT(out.at(out.frame_count() - 1, lk.end_marker()) == *req.target);
}

TEST(descriptor, ErrorsNameTheProblem) {
  const Linkage& lk = humosim23_file().linkage;
  const DescriptorPlan plan(lk);
  const Motion motion = make_test_motion(humosim23_file());
  // Too few frames.
  const Motion short_motion = make_test_motion(humosim23_file(), {.frames = 5});
  try {
    (void)encode_descriptor(plan, short_motion);
    FAIL();
  } catch (const ParameterError& e) {
    EXPECT_NE(std::string(e.what()).find("5 frames"), std::string::npos) << e.what();
  }
  // Markers in the wrong order.
  std::vector<std::string> names = motion.markers();
  std::swap(names[0], names[1]);
  const Motion swapped(names, motion.rate_hz(), motion.data());
  EXPECT_THROW((void)encode_descriptor(plan, swapped), ParameterError);
  // A descriptor of another m.
  const DescriptorPlan plan12(lk, 12);
  const Descriptor d12 = encode_descriptor(plan12, motion);
  DescriptorWorkspace ws(plan);
  EXPECT_THROW((void)decode_descriptor(plan, d12, BodyLengths(plan.body(), d12.link_lengths_m), {}, ws), ParameterError);
  // NaN in a coefficient, a bad duration.
  Descriptor d = encode_descriptor(plan, motion);
  const BodyLengths lengths(plan.body(), d.link_lengths_m);
  Descriptor nan = d;
  nan.coefficients(2, 20) = std::nan("");
  EXPECT_THROW((void)decode_descriptor(plan, nan, lengths, {}, ws), ParameterError);
  DecodeRequest bad;
  bad.duration_s = -1.0;
  EXPECT_THROW((void)decode_descriptor(plan, d, lengths, bad, ws), ParameterError);
  // A target out of reach: UnreachableError with the distance and the reach.
  DecodeRequest far;
  far.target = Vec3(3.0, 0.0, 1.0);
  try {
    (void)decode_descriptor(plan, d, lengths, far, ws);
    FAIL();
  } catch (const UnreachableError& e) {
    EXPECT_NE(std::string(e.what()).find("target"), std::string::npos) << e.what();
    EXPECT_GT(e.distance_m(), e.max_reach_m());
  }
}

}  // namespace
}  // namespace mopred
