#pragma once
/// @file bvh.hpp
/// Biovision BVH reader: parses the HIERARCHY (ROOT / JOINT / End Site, OFFSET, CHANNELS with
/// any subset and order of Xposition Yposition Zposition Xrotation Yrotation Zrotation, 0 to 6
/// channels per joint, several roots) and the MOTION block (Frames, Frame Time, one line of
/// channel values per frame), then runs forward kinematics to give every joint's position in
/// every frame. See docs/skeletal-formats.md for the conventions, the unit factors of the CMU and
/// Bandai Namco corpora and the axis change.
#include <string>
#include <string_view>

#include "mopred/io/parse_error.hpp"
#include "mopred/motion/raw_motion.hpp"

namespace mopred::io {

/// Length of one unit of the CMU motion capture skeletons (ASF/AMC and the cgspeed BVH
/// conversion) in metres: the ASF declares `length 0.45`, i.e. 1 unit = 1/0.45 inch
/// = 0.0254 / 0.45 m = 0.056444 m. Pass it as `unit_to_m` for those files.
inline constexpr double kCmuUnitToM = 0.0254 / 0.45;

/// Length of one unit of the Bandai Namco motion dataset BVH clips in metres (centimetres: with
/// it the hips stand 0.85-0.87 m high and the statures estimated from them are 1.63-1.68 m, see
/// docs/skeletal-formats.md).
inline constexpr double kBandaiNamcoUnitToM = 0.01;

/// Axes of the positions a skeletal reader (BVH, ASF/AMC) returns.
enum class SkeletalAxes {
  /// mopred's frame (Z up): X = Z_file (forward), Y = X_file (left), Z = Y_file (up). A proper
  /// rotation (a cyclic permutation of the axes) of the Y-up frame of BVH and ASF/AMC, in which a
  /// figure stands on the X-Z plane facing +Z with its left side towards +X.
  y_up_to_z_up,
  /// The file's own axes, unchanged (Y up for BVH and CMU ASF/AMC).
  as_stored,
};

/// How the position channels of a joint combine with its OFFSET.
enum class BvhPositionChannels {
  /// A position channel replaces the matching OFFSET component: the channels hold the joint's
  /// translation in its parent's frame (Blender's and MotionBuilder's reading for a root; the
  /// Bandai Namco clips store the bone offsets themselves in the position channels of every
  /// joint, so adding them would double every bone).
  replace_offset,
  /// A position channel is added to the OFFSET (translation = OFFSET + channels).
  add_to_offset,
};

/// Options of read_bvh() / read_bvh_text() beyond the unit factor.
struct BvhOptions {
  SkeletalAxes axes = SkeletalAxes::y_up_to_z_up;                    ///< axes of the output
  BvhPositionChannels position_channels = BvhPositionChannels::replace_offset;  ///< see the enum
};

/// Reads the BVH file at `path` and computes joint positions by forward kinematics.
///
/// Per joint, the transform from its frame to its parent's is
///   T(offset with position channels applied) * R_1 * R_2 * R_3
/// where R_i are the rotation channels in the order listed (each a right-handed rotation by the
/// channel's value in degrees about the named axis of the joint's frame, i.e. intrinsic, first
/// listed outermost). A joint's position is the origin of its frame; an End Site's is its OFFSET
/// in its parent's frame.
///
/// @param unit_to_m  metres per file unit (1.0 keeps the file's units; kCmuUnitToM for CMU,
///   kBandaiNamcoUnitToM for Bandai Namco). Must be positive and finite.
/// @return labels: every ROOT and JOINT by name and every End Site as "<parent name>_End", in
///   file order; rate_hz = 1 / Frame Time; xyz (frames x 3 * joints) in metres (file units times
///   unit_to_m) in the axes chosen by `options`; missing true where a channel value of the joint
///   or of one of its ancestors is NaN or infinite (or the result overflows); time_s empty;
///   source = path; source_units describes the unit factor used.
/// @throws ParseError (file, 1-based line, what was expected) when the file cannot be opened, a
///   keyword, brace, name, number or channel name is missing or wrong, a joint name repeats, the
///   Frame Time is not positive, a frame line holds a wrong number of values, or the file holds
///   fewer frame lines than Frames declares (a truncated file).
/// @throws mopred::Error when unit_to_m is not positive and finite.
[[nodiscard]] RawMotion read_bvh(const std::string& path, double unit_to_m = 1.0,
                                 const BvhOptions& options = {});

/// Same as read_bvh() from the text of a BVH file in memory; touches no file system.
/// `name_for_errors` is used in error messages and as RawMotion::source.
/// @throws ParseError, mopred::Error as read_bvh().
[[nodiscard]] RawMotion read_bvh_text(std::string_view text, const std::string& name_for_errors,
                                      double unit_to_m = 1.0, const BvhOptions& options = {});

}  // namespace mopred::io
