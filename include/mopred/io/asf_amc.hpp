#pragma once
/// @file asf_amc.hpp
/// Acclaim ASF/AMC reader (the CMU motion capture database's original format): the ASF holds the
/// skeleton (:units, :root, :bonedata, :hierarchy), the AMC one block of bone values per frame.
/// Forward kinematics gives the position of the root and of the distal end of every bone in every
/// frame. See docs/skeletal-formats.md.
#include <string>
#include <string_view>

#include "mopred/io/bvh.hpp"  // SkeletalAxes, kCmuUnitToM
#include "mopred/io/parse_error.hpp"
#include "mopred/motion/raw_motion.hpp"

namespace mopred::io {

/// Options of read_asf_amc() / read_asf_amc_text() beyond the unit factor.
struct AsfAmcOptions {
  /// Sampling rate of the AMC (the format does not store one); the CMU database is 120 Hz.
  double rate_hz = 120.0;
  SkeletalAxes axes = SkeletalAxes::y_up_to_z_up;  ///< axes of the output
};

/// Reads the skeleton `asf_path` and the motion `amc_path` and computes positions by forward
/// kinematics, per the Acclaim definition:
///   - C_b = the bone's `axis` rotation (angles in the ASF's angle unit; the axis order string,
///     e.g. XYZ, lists the rotations in the order they are applied: C = Rz * Ry * Rx for XYZ);
///   - M_b = the bone's AMC values as rotations about the dof axes in the order of its `dof`
///     line (first listed applied first);
///   - global rotation G_b = G_parent * C_b * M_b * C_b^-1 (root: C_root * M_root * C_root^-1,
///     C_root from `orientation` and `axis`, M_root from the RX RY RZ values in `order`);
///   - bone end = bone start (the parent's end; the root's position) + G_b * direction * length,
///     plus G_b * C_b * (tx, ty, tz) and direction * l for translation and length dofs;
///   - root position = `position` + (TX, TY, TZ) of the AMC.
/// Positions are computed in the ASF's length unit (lengths and root translations as stored;
/// the `length` of :units is reported, not applied) and multiplied by `unit_to_m`.
///
/// @param unit_to_m  metres per ASF length unit (kCmuUnitToM for CMU). Positive and finite.
/// @return labels: "root", then every bone of :bonedata in file order (the position of its
///   distal end); rate_hz = options.rate_hz; xyz (frames x 3 * labels) in metres in the axes
///   of `options`; missing true where an AMC value of the bone or of an ancestor is NaN or
///   infinite; time_s empty; source = amc_path; source_units describes the unit factor.
/// @throws ParseError naming the ASF or the AMC file, the 1-based line and what was expected:
///   a file that cannot be opened, an unknown section, keyword, dof or axis order, a number that
///   does not parse, a bone without name/direction/length, a bone outside the hierarchy or with
///   two parents, an AMC line naming an unknown bone or holding a wrong number of values, a frame
///   that lacks (or repeats) a bone with dofs (a truncated file).
/// @throws mopred::Error when unit_to_m or options.rate_hz is not positive and finite.
[[nodiscard]] RawMotion read_asf_amc(const std::string& asf_path, const std::string& amc_path,
                                     double unit_to_m = 1.0, const AsfAmcOptions& options = {});

/// Same as read_asf_amc() from the texts in memory; touches no file system. The names are used
/// in error messages (asf_name for the skeleton, amc_name for the motion) and amc_name as
/// RawMotion::source.
/// @throws ParseError, mopred::Error as read_asf_amc().
[[nodiscard]] RawMotion read_asf_amc_text(std::string_view asf_text, const std::string& asf_name,
                                          std::string_view amc_text, const std::string& amc_name,
                                          double unit_to_m = 1.0, const AsfAmcOptions& options = {});

}  // namespace mopred::io
