// Tests of include/mopred/io/marker_map_json.hpp, and the shipped maps on real data.
#include "mopred/io/marker_map_json.hpp"

#include <filesystem>
#include <fstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "mopred/chain/body_plan.hpp"
#include "mopred/io/linkage_json.hpp"
#include "mopred/io/trc.hpp"
#include "mopred/motion/clean.hpp"
#include "mopred/motion/phases.hpp"

namespace mopred {
namespace {

using ::testing::HasSubstr;

const std::string kSource = MOPRED_SOURCE_DIR;
const std::string kData = MOPRED_SHARED_DATA;

TEST(MarkerMapJson, ParsesLabelsWeightsUnitsAndAxes) {
  const MarkerMap m = io::parse_marker_map(R"({"format": "mopred-marker-map", "format_version": 1,
    "id": "t", "linkage": "arm", "unit_to_m": 0.001, "axes": ["+Z", "+x", "+y"],
    "markers": {"S": "shoulder", "E": {"elbow_a": 0.25, "elbow_b": 0.75}}})", "t.json");
  EXPECT_EQ(m.linkage_id, "arm");
  EXPECT_DOUBLE_EQ(m.unit_to_m, 0.001);
  Eigen::Matrix3d axes;
  axes << 0, 0, 1, 1, 0, 0, 0, 1, 0;
  EXPECT_EQ(m.axes, axes);
  ASSERT_EQ(m.markers.size(), 2u);
  EXPECT_EQ(m.markers[0].first, "E");  // keys come sorted
  EXPECT_EQ(m.markers[0].second.labels, (std::vector<std::string>{"elbow_a", "elbow_b"}));
}

TEST(MarkerMapJson, ErrorsNameFileAndField) {
  const std::string head = R"({"format": "mopred-marker-map", "format_version": 1, "id": "t", "linkage": "arm")";
  EXPECT_THAT([&] { (void)io::parse_marker_map(head + R"(, "axes": ["+x", "up", "+z"], "markers": {}})", "m.json"); },
              ::testing::ThrowsMessage<io::JsonError>(HasSubstr("m.json: /axes/1: expected one of +x, -x, +y, -y, +z, -z, got \"up\"")));
  EXPECT_THAT([&] { (void)io::parse_marker_map(head + R"(, "markers": {"S": 3}})", "m.json"); },
              ::testing::ThrowsMessage<io::JsonError>(HasSubstr("m.json: /markers/S: expected a source label or an object")));
  EXPECT_THAT([&] { (void)io::parse_marker_map(head + "}", "m.json"); },
              ::testing::ThrowsMessage<io::JsonError>(HasSubstr("m.json: /markers: missing field")));
  EXPECT_THAT([&] { (void)io::parse_marker_map("{", "m.json"); },
              ::testing::ThrowsMessage<io::JsonError>(HasSubstr("m.json: byte 2: malformed JSON")));
}

TEST(MarkerMapJson, ShippedMapsMatchTheirLinkages) {
  for (const auto& entry : std::filesystem::directory_iterator(kSource + "/linkages/maps")) {
    const MarkerMap m = io::load_marker_map(entry.path().string());
    const io::LinkageFile lf = io::load_linkage(kSource + "/linkages/" + m.linkage_id + ".json");
    EXPECT_NO_THROW(validate_marker_map(m, lf.linkage)) << entry.path();
  }
}

// Real data: hugmp-reach trials through read -> map -> clean -> stretch-pivot encode/decode.
TEST(MarkerMapData, HugmpReachTrialsMapCleanAndCodeExactly) {
  const std::string dir = kData + "/hugmp-reach";
  if (!std::filesystem::exists(dir + "/trials.csv"))
    GTEST_SKIP() << "real data not found at " << dir << " (set -DMOPRED_SHARED_DATA)";
  const io::LinkageFile lf = io::load_linkage(kSource + "/linkages/arm3.json");
  const MarkerMap map = io::load_marker_map(kSource + "/linkages/maps/hugmp-reach.json");
  const BodyPlan plan(lf.linkage);
  BodyWorkspace ws(plan);
  std::ifstream csv(dir + "/trials.csv");
  std::string line;
  std::getline(csv, line);  // header
  int trials = 0, movements = 0;
  double worst_round_trip = 0.0, worst_length = 0.0;
  while (std::getline(csv, line) && trials < 60) {
    const std::string file = line.substr(0, line.find(','));
    if (trials++ % 3 != 0) continue;  // every third of the first 60 trials
    const RawMotion raw = io::read_trc(dir + "/" + file);
    const CleanResult c = clean_motion(apply_marker_map(raw, map, lf.linkage));
    ASSERT_TRUE(c.motion) << file << ": " << c.report.reason;
    const Motion& m = *c.motion;
    EXPECT_EQ(m.frame_count(), raw.frame_count()) << file;
    Eigen::VectorXd p(plan.param_count());
    for (int f = 0; f < m.frame_count(); ++f) {
      const Positions x = m.frame(f);
      encode_body(plan, x, p, ws);
      const auto lengths = measure_link_lengths(lf.linkage, x);
      Positions y = Positions::Zero(3, 3);
      for (int i : lf.linkage.input_markers()) y.col(i) = x.col(i);
      decode_body(plan, BodyLengths(plan, lengths), p, y, ws);
      worst_round_trip = std::max(worst_round_trip, (y - x).cwiseAbs().maxCoeff());
      // The data were made with fixed nominal lengths 0.30 / 0.26 m (shared/data/README.md).
      worst_length = std::max({worst_length, std::abs(lengths[0] - 0.30), std::abs(lengths[1] - 0.26)});
    }
    movements += static_cast<int>(extract_phases(m, lf.linkage.marker_index("RWRIST")).size());
  }
  EXPECT_LT(worst_round_trip, 1e-9);
  EXPECT_LT(worst_length, 1e-5);
  EXPECT_GE(movements, 20) << "each trial is one movement between two targets";
}

}  // namespace
}  // namespace mopred
