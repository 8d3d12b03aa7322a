// libFuzzer target for the BVH reader: any input either reads into a consistent RawMotion (no
// NaN, missing samples zero) or throws mopred::ParseError. Anything else (another exception, a
// crash, a sanitizer report) is a bug.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "fuzz_check.hpp"
#include "mopred/io/bvh.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    mopred::fuzz::check_motion(mopred::io::read_bvh_text(text, "fuzz.bvh", 0.01));
  } catch (const mopred::ParseError&) {
  }
  return 0;
}
