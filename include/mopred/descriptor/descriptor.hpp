#pragma once
/// @file descriptor.hpp
/// The whole-body functional motion descriptor (Faraway 2003; decisions in docs/descriptors.md).
///
/// A motion becomes a set of curves over normalised time t in [0, 1], each held as m cubic
/// B-spline coefficients (functional/bspline.hpp), plus the scalars needed to decode it:
///
///   curves, in this order (DescriptorPlan::curve_names()):
///   1. the end marker (main chain's distal end, the right grip) in endpoint trajectory
///      coordinates about start -> target: p, r, cos phi, sin phi (trajectory/endpoint_trajectory.hpp);
///   2. every other input marker (Linkage::input_paths(): feet, left grip, ...) as x, y, z curves:
///      absolute (Cartesian), from its first-frame anchor (Displacement) or from another input
///      marker (Relative);
///   3. every stretch-pivot parameter of the body (BodyPlan layout): q_s, q_d, q on the logit
///      scale, normal components as they are, free-chain (head) link directions in their local frame.
///   scalars: the measured segment lengths (median over frames), duration, rate, frame count,
///   start and target of the end marker, the first-frame anchor of every input marker.
///
/// Decoding evaluates the curves at each output frame and decodes the body posture for NEW
/// segment lengths, start, target and duration: every segment length is exact, the end marker is
/// exactly on start and target, for ANY finite coefficients (so also for averages of descriptors).
///
/// Usage:
///   DescriptorPlan plan(linkage, 8);                    // once per linkage and m
///   Descriptor d = encode_descriptor(plan, motion);      // motion in linkage marker order
///   DescriptorWorkspace ws(plan);
///   Motion out = decode_descriptor(plan, d, BodyLengths(plan.body(), lengths), request, ws);
/// A plan is immutable and may be shared between threads; a workspace is per thread.
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "mopred/chain/body_plan.hpp"
#include "mopred/error.hpp"
#include "mopred/functional/bspline.hpp"
#include "mopred/geometry/vec.hpp"
#include "mopred/linkage/linkage.hpp"
#include "mopred/motion/motion.hpp"
#include "mopred/trajectory/endpoint_trajectory.hpp"

namespace mopred {

/// What one descriptor curve is (for names, averaging and decoding).
enum class CurveKind {
  Progress, Radial, CosPhi, SinPhi,  ///< end marker trajectory (EndpointCurve order)
  RadialZero, RadialQuarter,         ///< radial-vector coding: w1, w2 (EndpointVectorCurve order)
  PathX, PathY, PathZ,               ///< another input marker's path, metres
  LogitQ,                            ///< logit of a stretch parameter q_s, q_d or q
  Normal,                            ///< a component of a pivot plane normal
  Direction,                         ///< a component of a free-chain link direction
};

/// How the end marker's radial deviation from its axis is coded (docs/descriptors.md).
enum class RadialCoding {
  Polar,   ///< the paper's: r, cos phi, sin phi (4 end-marker curves ".p .r .cos_phi .sin_phi")
  Vector,  ///< the 2-D vector r (cos phi, sin phi) (3 curves ".p .w1 .w2"; EndpointVectorCurve)
};

/// In which frame the normal of the main chain's root pivot is coded (docs/descriptors.md).
enum class NormalFrame {
  World,      ///< world coordinates (the paper's; curves ".nx .ny .nz")
  /// The frame carried along with the root step's axis u (proximal -> distal) by the smallest
  /// rotation taking the rest direction -Z (a hanging arm) onto u: the normal's components in
  /// that frame (curves ".tx .ty .tz"). The swivel of an elbow is then coded relative to the
  /// arm's own axis, so a prediction for another wrist path keeps it. Singular only for u = +Z
  /// (the chain pointing straight up), where the frame is the half turn about +X (finite, but
  /// it turns quickly nearby). Other steps and chains keep world normals.
  Transport,
};

struct DescriptorOptions {
  /// Stretch parameters are clamped to [eps, 1 - eps] before the logit, so that a fully stretched
  /// or folded half-chain (q = 0 or 1) gives a finite curve (|logit| <= 13.8 for 1e-6).
  double logit_epsilon = 1e-6;
  EndpointTrajectoryOptions trajectory;
  RadialCoding radial = RadialCoding::Polar;
  NormalFrame normals = NormalFrame::World;
  /// Throws ParameterError when logit_epsilon is not in (0, 0.5) or the trajectory options are bad.
  void validate() const;
};

/// Layout of the descriptor of one linkage for one number of coefficients m. Immutable.
class DescriptorPlan {
 public:
  /// Throws ParameterError for m < 4 or bad options.
  explicit DescriptorPlan(const Linkage& linkage, int m = 8, DescriptorOptions options = {});

  [[nodiscard]] const Linkage& linkage() const noexcept { return body_.linkage(); }
  [[nodiscard]] const BodyPlan& body() const noexcept { return body_; }
  [[nodiscard]] const BSplineBasis& basis() const noexcept { return basis_; }
  [[nodiscard]] const DescriptorOptions& options() const noexcept { return options_; }
  [[nodiscard]] int m() const noexcept { return basis_.size(); }
  [[nodiscard]] int curve_count() const noexcept { return static_cast<int>(kinds_.size()); }
  [[nodiscard]] CurveKind curve_kind(int curve) const { return kinds_.at(curve); }
  /// e.g. "RFRONTHAND.p", "LBOF.x", "main/C7T1.qs", "head/TRAGION.dx".
  [[nodiscard]] const std::string& curve_name(int curve) const { return names_.at(curve); }
  [[nodiscard]] const std::vector<std::string>& curve_names() const noexcept { return names_; }
  /// First curve of input path i (i in Linkage::input_paths() order). The end marker's curves
  /// come first (offset 0), then the other paths in input order.
  [[nodiscard]] int path_offset(int input) const { return path_offsets_.at(input); }
  /// First curve of the body parameters (body parameter j is curve body_offset() + j).
  [[nodiscard]] int body_offset() const noexcept { return body_offset_; }
  /// Number of end-marker curves (4 polar, 3 radial vector); they are curves 0 .. n - 1.
  [[nodiscard]] int end_curve_count() const noexcept {
    return options_.radial == RadialCoding::Vector ? EndpointVectorCurve::count : EndpointCurve::count;
  }
  /// Body parameter index of the main chain's root-pivot normal x component when it is coded in
  /// the transport frame (NormalFrame::Transport), else -1.
  [[nodiscard]] int transported_normal() const noexcept { return transported_normal_; }
  /// "polar+world" (the default, the paper's), "vector+transport", ...
  [[nodiscard]] std::string coding_name() const;

 private:
  BodyPlan body_;
  BSplineBasis basis_;
  DescriptorOptions options_;
  std::vector<CurveKind> kinds_;
  std::vector<std::string> names_;
  std::vector<int> path_offsets_;
  int body_offset_ = 0;
  int transported_normal_ = -1;
};

/// "polar+world", "vector+world", "polar+transport" or "vector+transport".
[[nodiscard]] std::string coding_name(const DescriptorOptions& options);
/// Sets options.radial and options.normals from such a name; throws ParameterError naming the
/// expected values for anything else.
void parse_coding(const std::string& text, DescriptorOptions& options);

/// The descriptor of one motion. Plain data: averaging and storing it need no plan.
struct Descriptor {
  std::string linkage_id;
  int linkage_version = 0;
  Eigen::MatrixXd coefficients;        ///< m x curve_count
  std::vector<double> link_lengths_m;  ///< median over frames of the measured lengths, link order
  double duration_s = 0.0;             ///< (frames - 1) / rate
  double rate_hz = 0.0;
  int frame_count = 0;
  Vec3 start = Vec3::Zero();           ///< end marker at the first frame
  Vec3 target = Vec3::Zero();          ///< end marker at the last frame
  std::vector<Vec3> anchors;           ///< first-frame position of every input marker (input order)
  /// The coding of the curves (DescriptorOptions); a plan accepts only descriptors of its own.
  RadialCoding radial = RadialCoding::Polar;
  NormalFrame normals = NormalFrame::World;
  [[nodiscard]] int m() const noexcept { return static_cast<int>(coefficients.rows()); }
};

/// Encodes a motion whose markers are the linkage's, in linkage order (Motion from
/// clean_motion). Needs at least m frames. `cache` (optional, same basis) reuses fits across
/// motions of equal length. Throws ParameterError naming the problem: marker names that differ
/// from the linkage's, too few frames, non-finite data; LengthError when two linked markers coincide.
[[nodiscard]] Descriptor encode_descriptor(const DescriptorPlan& plan, const Motion& motion,
                                           BSplineFitCache* cache = nullptr);

/// Checks that a descriptor matches a plan (linkage id and version, coding, m, curve count, lengths and
/// anchors sizes, every value finite, duration and rate > 0). Throws ParameterError naming the field.
void check_descriptor(const DescriptorPlan& plan, const Descriptor& descriptor);

/// What to decode: the new task and timing. Unset values take the descriptor's own.
struct DecodeRequest {
  std::optional<Vec3> start;       ///< end marker at t = 0
  std::optional<Vec3> target;      ///< end marker at t = 1
  std::optional<double> duration_s;
  std::optional<double> rate_hz;
  /// New first-frame positions of Displacement paths (input order; nullopt keeps the stored one).
  std::vector<std::optional<Vec3>> anchors;
};

/// A chain whose endpoints could not be spanned at some frames: its distal end was moved to the
/// nearest reachable position (segment lengths stay exact).
struct ClampRecord {
  std::string chain;
  int first_frame = 0, last_frame = 0, frames = 0;
  double max_shift_m = 0.0;  ///< largest distance the distal end was moved
};

struct DescriptorDecodeReport {
  std::vector<ClampRecord> clamps;
};

/// Scratch space of decode_descriptor (per thread).
struct DescriptorWorkspace {
  explicit DescriptorWorkspace(const DescriptorPlan& plan);
  BodyWorkspace body;
  Eigen::VectorXd values;  ///< curve values at one frame
  Eigen::VectorXd params;  ///< body parameters at one frame
  Positions posture;       ///< 3 x marker_count
  Positions requested;     ///< input positions before decoding (to measure clamps)
};

/// Decodes a descriptor into a motion for `lengths` (BodyLengths of plan.body()) and the request:
/// frames = round(duration * rate) + 1 (at least 2) at exactly `rate` (the duration is rounded to
/// whole frames), every segment length exact, the end marker
/// exactly on start (first frame) and target (last frame), never NaN. A branch that cannot reach
/// its distal input (a foot, the left grip) is clamped and reported; the main chain clamped at
/// the first or last frame throws UnreachableError (the target is out of reach, with distance and
/// reach), clamped in between it is reported. No allocation per frame besides the report.
/// Throws ParameterError for a descriptor that does not match the plan or a bad request.
[[nodiscard]] Motion decode_descriptor(const DescriptorPlan& plan, const Descriptor& descriptor,
                                       const BodyLengths& lengths, const DecodeRequest& request,
                                       DescriptorWorkspace& ws,
                                       DescriptorDecodeReport* report = nullptr);

}  // namespace mopred
