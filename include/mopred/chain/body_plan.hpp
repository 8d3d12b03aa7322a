#pragma once
/// @file body_plan.hpp
/// Whole-body stretch-pivot coding: the main chain first, then every branch in linkage order.
///
/// Parameter layout: the chains' parameter blocks one after another (chain_offset()). A closed
/// chain's block is its ChainPlan layout; a free chain's block holds, per link, the unit direction
/// of the link in the chain's local frame (3 values; renormalised on decode). The local frame of a
/// free chain with frame markers (a, b, c): e1 = (b - a)/|b - a|, e3 = e1 x (c - a) normalised,
/// e2 = e3 x e1 (degenerate frames fall back to world axes; see docs/stretch-pivot.md).
///
/// Positions are a 3 x marker_count matrix in linkage marker order (metres). Decoding reads the
/// input markers (linkage.input_markers(): the main chain's endpoints and the distal ends of
/// closed branches) and writes every other column.
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "mopred/chain/chain_plan.hpp"
#include "mopred/linkage/linkage.hpp"

namespace mopred {

class BodyPlan {
 public:
  explicit BodyPlan(const Linkage& linkage);

  [[nodiscard]] const Linkage& linkage() const noexcept { return linkage_; }
  [[nodiscard]] int param_count() const noexcept { return param_count_; }
  [[nodiscard]] int chain_count() const noexcept { return static_cast<int>(linkage_.chains().size()); }
  [[nodiscard]] int chain_offset(int chain) const { return offsets_.at(chain); }
  [[nodiscard]] int chain_param_count(int chain) const;
  /// Closed chain plan of chain `chain`; nullopt-like nullptr for free chains.
  [[nodiscard]] const ChainPlan* closed_plan(int chain) const;
  /// Name of body parameter i: "<chain>/<marker>.<kind>" or "<chain>/<marker>.dx|dy|dz".
  [[nodiscard]] std::string param_name(int i) const;
  /// All parameter names in order.
  [[nodiscard]] std::vector<std::string> param_names() const;

 private:
  Linkage linkage_;
  std::vector<std::optional<ChainPlan>> closed_;
  std::vector<int> offsets_;
  int param_count_ = 0;
};

/// Segment lengths of a whole body, in linkage link order, bound to a BodyPlan.
class BodyLengths {
 public:
  BodyLengths(const BodyPlan& plan, std::span<const double> link_lengths_m);
  [[nodiscard]] const std::vector<double>& links_m() const noexcept { return links_; }
  [[nodiscard]] const ChainLengths* closed(int chain) const;

 private:
  std::vector<double> links_;
  std::vector<std::optional<ChainLengths>> closed_;
};

/// Scratch space for body encode/decode.
struct BodyWorkspace {
  explicit BodyWorkspace(const BodyPlan& plan);
  std::vector<std::optional<ChainWorkspace>> chains;
};

struct BodyDecodeReport {
  bool clamped = false;         ///< some chain's endpoints were out of reach and moved
  std::vector<int> clamped_chains;  ///< filled only when something is clamped (may allocate then)
};

/// Measured link lengths of a posture (3 x marker_count), in linkage link order.
[[nodiscard]] std::vector<double> measure_link_lengths(const Linkage& linkage,
                                                       const Eigen::Ref<const Positions>& positions);

/// Encodes a whole-body posture into `params` (size plan.param_count()).
void encode_body(const BodyPlan& plan, const Eigen::Ref<const Positions>& positions,
                 Eigen::Ref<Eigen::VectorXd> params, BodyWorkspace& ws);

/// Decodes a whole-body posture: input columns are read, all others written. No allocation unless
/// a chain is clamped (options.nearest_reachable). Throws as decode_chain, with the chain named.
BodyDecodeReport decode_body(const BodyPlan& plan, const BodyLengths& lengths,
                             const Eigen::Ref<const Eigen::VectorXd>& params,
                             Eigen::Ref<Positions> positions, BodyWorkspace& ws,
                             const DecodeOptions& options = {});

}  // namespace mopred
