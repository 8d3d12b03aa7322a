#pragma once
/// @file fixture.hpp
/// Shared data of the chain benchmarks (as Pinocchio's model-fixture.hpp): the shipped linkage
/// linkages/humosim23.json, its reference posture, and kPostureCount perturbed postures with the
/// reference segment lengths. Their right grips are the targets that both mopred's decode and the
/// KDL peer are asked to reach, so the two solve the same problems.
///
/// A perturbed posture walks every chain from its proximal end, rotating each reference link
/// vector by a random rotation (uniform random axis, angle uniform in [0, kMaxLinkRotationRad]), so
/// every segment length is the reference length (to rounding) and the left ball of foot stays at
/// the reference position. Deterministic (fixed seed, libstdc++ distributions).
#include <algorithm>
#include <cstdint>
#include <random>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "mopred/chain/body_plan.hpp"
#include "mopred/chain/chain_plan.hpp"
#include "mopred/io/linkage_json.hpp"

#ifndef MOPRED_SOURCE_DIR
#error "MOPRED_SOURCE_DIR must be defined (bench/CMakeLists.txt does it)"
#endif

namespace mopred::bench {

/// Number of distinct problems the benchmarks cycle through (a power of two).
inline constexpr int kPostureCount = 64;
/// Largest rotation applied to one link of the reference posture (radians).
inline constexpr double kMaxLinkRotationRad = 0.10;
inline constexpr std::uint64_t kSeed = 20030415;
inline constexpr const char* kLinkagePath = MOPRED_SOURCE_DIR "/linkages/humosim23.json";

/// Median and maximum of a set of non-negative errors.
struct ErrorStats {
  double median = 0.0;
  double max = 0.0;
};

inline ErrorStats error_stats(std::vector<double> v) {
  if (v.empty()) return {};
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  const double med = n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
  return {med, v.back()};
}

/// Accuracy of one decoded chain against its nominal lengths and the requested grip.
struct ChainAccuracy {
  /// |FK(decoded) - target|: the decoded link directions chained from the proximal end with the
  /// nominal lengths (what a forward-kinematics user of the posture would see), metres.
  double endpoint_error_m = 0.0;
  /// max over links of | |x_{i+1} - x_i| - l_i |, metres.
  double max_segment_error_m = 0.0;
};

/// `x` holds a chain's markers in columns `cols` (proximal first).
inline ChainAccuracy chain_accuracy(const Positions& x, std::span<const int> cols,
                                    std::span<const double> lengths_m, const Vec3& target) {
  ChainAccuracy acc;
  Vec3 tip = x.col(cols[0]);
  for (std::size_t i = 0; i + 1 < cols.size(); ++i) {
    const Vec3 d = x.col(cols[i + 1]) - x.col(cols[i]);
    const double len = d.norm();
    acc.max_segment_error_m = std::max(acc.max_segment_error_m, std::abs(len - lengths_m[i]));
    tip += lengths_m[i] * (d / len);
  }
  acc.endpoint_error_m = (tip - target).norm();
  return acc;
}

/// Largest distance between corresponding markers of two postures (metres).
inline double max_marker_distance(const Positions& a, const Positions& b) {
  return (a - b).colwise().norm().maxCoeff();
}

inline Positions require_reference(const io::LinkageFile& file) {
  if (!file.reference_posture)
    throw std::runtime_error(file.path + ": the benchmark needs a reference_posture");
  return *file.reference_posture;
}

inline std::vector<double> select(std::span<const double> values, std::span<const int> indices) {
  std::vector<double> out;
  for (int i : indices) out.push_back(values[static_cast<std::size_t>(i)]);
  return out;
}

struct Fixture {
  io::LinkageFile file;
  Chain main_chain;                     ///< chains()[0]: LBOF ... RFRONTHAND, ten links
  Positions reference;                  ///< 3 x 23 reference posture
  std::vector<double> body_lengths_m;   ///< reference segment lengths, linkage link order
  std::vector<double> main_lengths_m;   ///< the main chain's ten of them, proximal first
  std::vector<int> main_columns;        ///< 0..10: the standalone main chain's columns
  BodyPlan body_plan;
  BodyLengths body_lengths;
  ChainPlan main_plan;                  ///< standalone main chain (3 x 11 positions)
  ChainLengths main_lengths;

  std::vector<Positions> body_postures;  ///< kPostureCount perturbed whole-body postures
  std::vector<Eigen::VectorXd> body_params;
  std::vector<Positions> main_postures;  ///< their main chains, 3 x 11
  std::vector<Eigen::VectorXd> main_params;
  std::vector<Vec3> targets;             ///< right grip of each posture (the IK targets)
  ErrorStats target_offset_m;            ///< |target - reference grip|

  Fixture()
      : file(io::load_linkage(kLinkagePath)),
        main_chain(file.linkage.chains().at(0)),
        reference(require_reference(file)),
        body_lengths_m(measure_link_lengths(file.linkage, reference)),
        main_lengths_m(select(body_lengths_m, main_chain.links)),
        body_plan(file.linkage),
        body_lengths(body_plan, body_lengths_m),
        main_plan(main_chain.link_count(), main_chain.pivots),
        main_lengths(main_plan, main_lengths_m) {
    for (int i = 0; i <= main_chain.link_count(); ++i) main_columns.push_back(i);
    const Linkage& lk = file.linkage;
    std::mt19937_64 rng(kSeed);
    std::normal_distribution<double> gauss(0.0, 1.0);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    BodyWorkspace body_ws(body_plan);
    ChainWorkspace main_ws(main_plan);
    std::vector<double> offsets;
    const Vec3 reference_grip = reference.col(main_chain.markers.back());
    for (int k = 0; k < kPostureCount; ++k) {
      Positions x = reference;
      std::vector<char> placed(static_cast<std::size_t>(lk.marker_count()), 0);
      placed[static_cast<std::size_t>(main_chain.markers.front())] = 1;
      for (const Chain& c : lk.chains()) {
        for (int i = 0; i < c.link_count(); ++i) {
          const int a = c.markers[static_cast<std::size_t>(i)];
          const int b = c.markers[static_cast<std::size_t>(i) + 1];
          if (!placed[static_cast<std::size_t>(a)] || placed[static_cast<std::size_t>(b)])
            throw std::runtime_error("fixture: chain '" + c.name + "' cannot be walked");
          const Vec3 axis = Vec3(gauss(rng), gauss(rng), gauss(rng)).normalized();
          const Eigen::AngleAxisd rot(kMaxLinkRotationRad * unit(rng), axis);
          x.col(b) = x.col(a) + rot * Vec3(reference.col(b) - reference.col(a));
          placed[static_cast<std::size_t>(b)] = 1;
        }
      }
      Eigen::VectorXd bp(body_plan.param_count());
      encode_body(body_plan, x, bp, body_ws);
      Positions m(3, main_chain.link_count() + 1);
      for (int i = 0; i <= main_chain.link_count(); ++i)
        m.col(i) = x.col(main_chain.markers[static_cast<std::size_t>(i)]);
      Eigen::VectorXd mp(main_plan.param_count());
      encode_chain(main_plan, m, mp, main_ws);
      targets.push_back(m.col(main_chain.link_count()));
      offsets.push_back((targets.back() - reference_grip).norm());
      body_postures.push_back(std::move(x));
      body_params.push_back(std::move(bp));
      main_postures.push_back(std::move(m));
      main_params.push_back(std::move(mp));
    }
    target_offset_m = error_stats(offsets);
  }
};

/// The one fixture of the benchmark binary (built on first use, before any timing).
inline const Fixture& fixture() {
  static const Fixture f;
  return f;
}

}  // namespace mopred::bench
