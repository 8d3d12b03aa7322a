// Tests of include/mopred/motion/marker_map.hpp.
#include "mopred/motion/marker_map.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace mopred {
namespace {

using ::testing::HasSubstr;

Linkage two_link() {
  LinkageDef d;
  d.id = "arm";
  for (const char* m : {"S", "E", "W"}) d.markers.push_back({m, ""});
  d.chains.push_back({"main", ChainKind::Closed, {"S", "E", "W"}, {}, {}, ""});
  return Linkage(d);
}

RawMotion source() {
  RawMotion r;
  r.labels = {"shoulder", "elbow_a", "elbow_b", "wrist"};
  r.rate_hz = 100;
  r.xyz = Eigen::MatrixXd::Zero(2, 12);
  r.missing.setConstant(2, 4, false);
  for (int f = 0; f < 2; ++f)
    for (int m = 0; m < 4; ++m) r.xyz.block<1, 3>(f, 3 * m) << 1000.0 * m, 10.0 * f, 1.0;
  r.missing(1, 2) = true;
  r.source = "arm.trc";
  return r;
}

MarkerMap map() {
  MarkerMap m;
  m.id = "test";
  m.linkage_id = "arm";
  m.unit_to_m = 0.001;
  m.axes << 0, 0, 1, 1, 0, 0, 0, 1, 0;  // X = z_src, Y = x_src, Z = y_src (Y-up source)
  m.markers = {{"S", {{"shoulder"}, {1.0}}}, {"E", {{"elbow_a", "elbow_b"}, {0.25, 0.75}}}, {"W", {{"wrist"}, {1.0}}}};
  return m;
}

TEST(MarkerMap, AppliesUnitsAxesAndVirtualMarkers) {
  const RawMotion out = apply_marker_map(source(), map(), two_link());
  ASSERT_EQ(out.labels, (std::vector<std::string>{"S", "E", "W"}));
  // E at frame 0: x_src = 0.25 * 1000 + 0.75 * 2000 = 1750 mm -> Y = 1.75 m; z_src 1 mm -> X.
  EXPECT_NEAR(out.xyz(0, 3), 0.001, 1e-15);
  EXPECT_NEAR(out.xyz(0, 4), 1.75, 1e-12);
  EXPECT_NEAR(out.xyz(0, 5), 0.0, 1e-15);
  EXPECT_TRUE(out.missing(1, 1));  // one source missing -> the virtual marker is missing
  EXPECT_FALSE(out.missing(1, 2));
  EXPECT_NEAR(out.xyz(1, 8), 0.010, 1e-15);  // W: y_src = 10 mm at frame 1 -> Z
}

TEST(MarkerMap, NamesEveryAbsentSourceLabel) {
  MarkerMap m = map();
  m.markers[0].second.labels = {"RSHO"};
  m.markers[2].second.labels = {"RWRA"};
  EXPECT_THAT([&] { (void)apply_marker_map(source(), m, two_link()); },
              ::testing::ThrowsMessage<Error>(HasSubstr("arm.trc: marker map 'test' needs source label(s) the file does not have: 'RSHO', 'RWRA'")));
}

TEST(MarkerMap, ValidationNamesTheProblem) {
  const Linkage lk = two_link();
  MarkerMap m = map();
  m.markers.pop_back();
  EXPECT_THAT([&] { validate_marker_map(m, lk); }, ::testing::ThrowsMessage<Error>(HasSubstr("linkage marker 'W' is not mapped")));
  m = map();
  m.markers[1].second.weights = {0.5, 0.6};
  EXPECT_THAT([&] { validate_marker_map(m, lk); }, ::testing::ThrowsMessage<Error>(HasSubstr("marker 'E': weights sum to 1.1")));
  m = map();
  m.axes(0, 2) = -1;  // a reflection
  m.axes.row(0) *= 1;
  m.axes << 0, 0, -1, 1, 0, 0, 0, 1, 0;
  EXPECT_THAT([&] { validate_marker_map(m, lk); }, ::testing::ThrowsMessage<Error>(HasSubstr("axes is not a rotation")));
  m = map();
  m.linkage_id = "body";
  EXPECT_THAT([&] { validate_marker_map(m, lk); }, ::testing::ThrowsMessage<Error>(HasSubstr("is for linkage 'body', not 'arm'")));
  m = map();
  m.markers.push_back({"X", {{"wrist"}, {1.0}}});
  EXPECT_THAT([&] { validate_marker_map(m, lk); }, ::testing::ThrowsMessage<Error>(HasSubstr("'X' is not a marker of linkage 'arm'")));
}

}  // namespace
}  // namespace mopred
