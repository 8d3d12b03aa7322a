#pragma once
/// @file chain_plan.hpp
/// Stretch-pivot coding of one kinematic chain with fixed endpoints (Faraway 2003, and
/// docs/stretch-pivot.md for the decisions taken where the paper is vague).
///
/// Usage (model / workspace apart, as in Pinocchio):
///   ChainPlan plan(links, precedence);          // topology only; built once
///   ChainLengths lengths(plan, link_lengths);   // per subject; built once per set of lengths
///   ChainWorkspace ws(plan);                    // scratch; reused by every call
///   encode_chain(plan, positions, params, ws);  // positions -> parameters
///   decode_chain(plan, lengths, params, positions, ws);  // parameters -> positions (no allocation)
///
/// Positions are a 3 x N matrix (metres) addressed through plan.columns(): marker i of the chain
/// is column columns()[i]. A standalone chain uses columns 0..links; a body plan maps the chain
/// into the body's marker columns so no copy is made.
///
/// Parameters, per pivot step in decode order (see steps()):
///   - StretchBoth:  q_s, q_d, n_x, n_y, n_z
///   - StretchProximal / StretchDistal: q, n_x, n_y, n_z
///   - NormalOnly:   n_x, n_y, n_z
/// q values lie in [0, 1] (averaged on the logit scale by the descriptor layer; any value in
/// [0, 1] decodes). The normal is the unit normal of the plane through proximal, medial and
/// distal, n = (D - P) x (M - P) normalised; on decode any nonzero vector is projected onto the
/// plane orthogonal to the axis and renormalised, so averaged normals decode too.
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "mopred/chain/feasible_range.hpp"
#include "mopred/error.hpp"
#include "mopred/geometry/vec.hpp"

namespace mopred {

enum class StepKind : std::uint8_t {
  NormalOnly,       ///< both halves are single links: only the plane normal
  StretchProximal,  ///< proximal half has >= 2 links, distal half one link: q + normal
  StretchDistal,    ///< distal half has >= 2 links, proximal half one link: q + normal
  StretchBoth,      ///< both halves have >= 2 links: q_s, q_d + normal
};

/// One pivot of the recursion: places `medial` between the already placed `proximal` and `distal`
/// (local marker indices of the chain).
struct PivotStep {
  int proximal = 0;
  int medial = 0;
  int distal = 0;
  StepKind kind = StepKind::NormalOnly;
  int param_offset = 0;  ///< index of the step's first parameter
  int parent = -1;       ///< step that placed this step's proximal or distal (-1 for the root)
  /// Where decode finds the distance between this step's endpoints, which its parent chose:
  /// 2 x parent for the parent's proximal half, + 1 for its distal half; -1 for the root.
  int span_slot = -1;
  [[nodiscard]] int stretch_count() const noexcept {
    return kind == StepKind::StretchBoth ? 2 : (kind == StepKind::NormalOnly ? 0 : 1);
  }
};

/// What a parameter is (for names, logit transforms and averaging).
enum class ParamKind : std::uint8_t { Qs, Qd, Q, Nx, Ny, Nz };

/// Topology of a chain and its pivot recursion. Immutable.
class ChainPlan {
 public:
  /// @param links       number of links (>= 2); the chain has links + 1 markers, 0 = proximal.
  /// @param precedence  pivot precedence: local interior marker indices (1..links-1), each once.
  ///                    Whenever a sub-chain is split, the first listed marker strictly inside it
  ///                    is the pivot; a sub-chain holding no listed marker is split at its middle
  ///                    marker by link count (the proximal one of two middles).
  /// @param columns     column of each chain marker in the positions matrix (default 0..links).
  /// Throws ParameterError on a bad count or index.
  ChainPlan(int links, std::span<const int> precedence, std::span<const int> columns = {});

  [[nodiscard]] int link_count() const noexcept { return links_; }
  [[nodiscard]] int marker_count() const noexcept { return links_ + 1; }
  [[nodiscard]] int param_count() const noexcept { return param_count_; }
  /// Degrees of freedom, 2l - 3 (one per stretch parameter plus one angle per normal).
  [[nodiscard]] int dof() const noexcept { return 2 * links_ - 3; }
  [[nodiscard]] const std::vector<PivotStep>& steps() const noexcept { return steps_; }
  [[nodiscard]] const std::vector<int>& columns() const noexcept { return columns_; }
  /// Step indices by depth (root, its children, their children, ...): the order decode runs in,
  /// so that independent sibling steps overlap in the CPU. Parents always come first.
  [[nodiscard]] const std::vector<int>& level_order() const noexcept { return level_order_; }
  /// Largest entry of columns(): positions need at least max_column() + 1 columns.
  [[nodiscard]] int max_column() const noexcept { return max_column_; }
  [[nodiscard]] ParamKind param_kind(int i) const { return kinds_.at(i); }
  /// Step that owns parameter i.
  [[nodiscard]] int param_step(int i) const { return param_step_.at(i); }

 private:
  int links_;
  int param_count_ = 0;
  int max_column_ = 0;
  std::vector<PivotStep> steps_;
  std::vector<int> level_order_;
  std::vector<int> columns_;
  std::vector<ParamKind> kinds_;
  std::vector<int> param_step_;
};

/// Segment lengths bound to a plan: totals and minimum reaches of every half-chain, computed once
/// per subject. Throws LengthError for a wrong count or a length that is not finite and > 0.
class ChainLengths {
 public:
  ChainLengths(const ChainPlan& plan, std::span<const double> link_lengths_m);
  /// Re-binds new lengths without allocating (same plan).
  void assign(const ChainPlan& plan, std::span<const double> link_lengths_m);

  [[nodiscard]] double total_m() const noexcept { return total_; }
  [[nodiscard]] double min_reach_m() const noexcept { return min_reach_; }
  [[nodiscard]] const std::vector<double>& links_m() const noexcept { return links_; }
  [[nodiscard]] HalfChain proximal_half(int step) const { return halves_[2 * step]; }
  [[nodiscard]] HalfChain distal_half(int step) const { return halves_[2 * step + 1]; }
  /// Length-only constants of a step's ranges (meaningful for StretchBoth steps).
  [[nodiscard]] const PivotConstants& pivot_constants(int step) const { return constants_[step]; }

 private:
  std::vector<double> links_;
  std::vector<HalfChain> halves_;
  std::vector<PivotConstants> constants_;
  double total_ = 0.0, min_reach_ = 0.0;
};

struct DecodeOptions {
  /// When the endpoints are out of reach: false -> throw UnreachableError; true -> decode the
  /// nearest reachable posture (the distal end moved along the axis to the reachable distance,
  /// all segment lengths exact) and flag it in the report.
  bool nearest_reachable = false;
  /// Relative tolerance on reach (rounding of endpoint data): distances within total * (1 +
  /// tol) are accepted and decoded fully stretched.
  double reach_tolerance = 1e-9;
};

struct DecodeReport {
  bool clamped = false;              ///< the distal endpoint was moved to the nearest reach
  double requested_distance_m = 0.0; ///< |distal - proximal| asked for
  double achieved_distance_m = 0.0;  ///< distance decoded (differs only when clamped)
};

/// Scratch space of one chain, reused by every encode/decode call. Its members are internal state
/// (axes and normals of the placed steps, lengths measured while encoding), not an interface.
struct ChainWorkspace {
  explicit ChainWorkspace(const ChainPlan& plan);
  std::vector<Vec3> axis;    ///< per step: a positive multiple of the axis proximal -> distal
  std::vector<Vec3> normal;  ///< per step: a vector whose projection orthogonal to the axis is the normal
  std::vector<double> span;  ///< decode: per step, the distances its proximal and distal halves span
  std::vector<double> measured;
  ChainLengths measured_lengths;
};

/// Encodes a posture. `positions` must hold the chain's markers (via plan.columns()), finite.
/// Lengths are measured from the posture itself, so decoding the result with the same lengths and
/// endpoints reproduces the posture. Collinear proximal-medial-distal: the normal is taken as the
/// unit vector orthogonal to the axis nearest the parent step's normal (the root uses world +Y),
/// which decodes to the same positions (the medial lies on the axis). Throws ParameterError on
/// non-finite input, LengthError when two consecutive markers coincide.
void encode_chain(const ChainPlan& plan, const Eigen::Ref<const Positions>& positions,
                  Eigen::Ref<Eigen::VectorXd> params, ChainWorkspace& ws);

/// Decodes parameters into the interior markers of `positions`; the proximal and distal columns
/// are read as the endpoints. Allocates nothing. Throws UnreachableError (with the distances) when
/// the endpoints cannot be spanned and options.nearest_reachable is false, ParameterError for
/// non-finite parameters or a wrong size.
DecodeReport decode_chain(const ChainPlan& plan, const ChainLengths& lengths,
                          const Eigen::Ref<const Eigen::VectorXd>& params,
                          Eigen::Ref<Positions> positions, ChainWorkspace& ws,
                          const DecodeOptions& options = {});

/// Name of parameter i, e.g. "C7T1.qs", "C7T1.nx", using the chain's marker names.
[[nodiscard]] std::string param_name(const ChainPlan& plan, int i,
                                     std::span<const std::string> marker_names);

}  // namespace mopred
