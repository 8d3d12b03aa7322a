// libFuzzer target for the TRC reader: any input either reads into a consistent RawMotion or
// throws mopred::ParseError. Anything else (another exception, a crash, a sanitizer report) is a
// bug.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "fuzz_check.hpp"
#include "mopred/io/trc.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    const auto m = mopred::io::read_trc_text(
        std::string_view(reinterpret_cast<const char*>(data), size), "fuzz.trc");
    mopred::fuzz::check_motion(m);
  } catch (const mopred::ParseError&) {
  }
  return 0;
}
