// A range of frames of a raw motion. See include/mopred/motion/frame_range.hpp.
#include "mopred/motion/frame_range.hpp"

#include "mopred/error.hpp"

namespace mopred {

RawMotion cut_frames(const RawMotion& raw, std::optional<int> first, std::optional<int> last, const std::string& where) {
  const int frames = raw.frame_count();
  const int a = first.value_or(0);
  const int b = last.value_or(frames - 1);
  const std::string range = std::to_string(frames) + " frames (0.." + std::to_string(frames - 1) + ") of " + where;
  if (a < 0) throw ParameterError("first_frame " + std::to_string(a) + " is negative; expected a frame of the " + range);
  if (a >= frames)
    throw ParameterError("first_frame " + std::to_string(a) + " is beyond the " + range);
  if (b >= frames) throw ParameterError("last_frame " + std::to_string(b) + " is beyond the " + range);
  if (b < a)
    throw ParameterError("last_frame " + std::to_string(b) + " is before first_frame " + std::to_string(a) + " (" +
                         where + ")");
  RawMotion out = raw;
  const int n = b - a + 1;
  out.xyz = raw.xyz.middleRows(a, n);
  out.missing = raw.missing.middleRows(a, n);
  if (!raw.time_s.empty())
    out.time_s.assign(raw.time_s.begin() + a, raw.time_s.begin() + a + n);
  return out;
}

}  // namespace mopred
