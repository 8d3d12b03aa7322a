#pragma once
/// @file frame_range.hpp
/// A contiguous range of the frames of a raw motion: how `mopred import` cuts one task out of a
/// whole recording (metadata columns first_frame / last_frame, docs/database.md), e.g. the reach
/// down of a CMU pick-up clip, or frame 0 of a cgspeed BVH (the converter's reference pose) left
/// out. Pure computation.
#include <optional>
#include <string>

#include "mopred/motion/raw_motion.hpp"

namespace mopred {

/// Frames first..last (0-based, inclusive) of `raw`: positions, missing flags and time stamps of
/// those frames (time stamps as stored, not shifted), everything else unchanged. nullopt first
/// means 0, nullopt last the last frame.
/// @throws ParameterError naming `where` (e.g. the file) for first < 0, last < first, or a last
///   frame beyond the motion's ("last_frame 200 is beyond the 141 frames (0..140) of f.bvh").
[[nodiscard]] RawMotion cut_frames(const RawMotion& raw, std::optional<int> first, std::optional<int> last,
                                   const std::string& where);

}  // namespace mopred
