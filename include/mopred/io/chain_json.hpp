#pragma once
/// @file chain_json.hpp
/// JSON documents of the `mopred chain` and `mopred example` commands (docs/stretch-pivot.md):
///   posture:    {"positions": {"MARKER": [x, y, z], ...}}                      (metres)
///   lengths:    {"lengths": {"PROXIMAL-DISTAL": metres, ...}}                  (link names)
///   parameters: {"format": "mopred-chain-params", "linkage": id, "linkage_version": v,
///                "chain": name, "order": [names in plan order], "params": {"C7T1.qs": value, ...},
///                "lengths": {...}, "proximal": [x,y,z], "distal": [x,y,z]}
#include <optional>
#include <span>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "mopred/chain/chain_plan.hpp"
#include "mopred/io/json_util.hpp"
#include "mopred/linkage/linkage.hpp"

namespace mopred::io {

/// Reads a posture document; every marker in `required` must be present. Returns 3 x
/// marker_count positions with NaN in the columns the document does not give.
[[nodiscard]] Positions parse_posture(const std::string& text, const std::string& file,
                                      const Linkage& linkage, std::span<const int> required);

/// Posture document of the given markers (all when `markers` is empty), rounded to 1e-12 m.
[[nodiscard]] std::string posture_to_json(const Linkage& linkage, const Positions& x,
                                          std::span<const int> markers = {});

/// Reads a lengths document for the links of `chain` (all links of the linkage when null):
/// returns lengths in that link order. Unknown or missing link names are errors.
[[nodiscard]] std::vector<double> parse_lengths(const std::string& text, const std::string& file,
                                                const Linkage& linkage, const Chain* chain);

/// The parameter document of one chain.
struct ChainParamsDoc {
  std::string chain;
  Eigen::VectorXd values;                     ///< in plan order
  std::optional<std::vector<double>> lengths; ///< the chain's link lengths, if given
  std::optional<Vec3> proximal, distal;       ///< endpoints, if given
};

[[nodiscard]] ChainParamsDoc parse_chain_params(const std::string& text, const std::string& file,
                                                const Linkage& linkage, const Chain& chain,
                                                const ChainPlan& plan);
[[nodiscard]] std::string chain_params_to_json(const Linkage& linkage, const Chain& chain,
                                               const ChainPlan& plan, const ChainParamsDoc& doc);

/// Marker names of a chain in chain order.
[[nodiscard]] std::vector<std::string> chain_marker_names(const Linkage& linkage, const Chain& chain);

}  // namespace mopred::io
