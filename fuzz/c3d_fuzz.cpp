// libFuzzer target for the C3D reader: any input either reads into a consistent RawMotion (and
// survives a write/read round trip) or throws mopred::ParseError. Anything else (another
// exception, a crash, a sanitizer report) is a bug.
#include <cstddef>
#include <cstdint>
#include <span>

#include "fuzz_check.hpp"
#include "mopred/io/c3d.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    const auto m = mopred::io::read_c3d_bytes(std::span<const std::uint8_t>(data, size), "fuzz.c3d");
    mopred::fuzz::check_motion(m);
  } catch (const mopred::ParseError&) {
  }
  return 0;
}
