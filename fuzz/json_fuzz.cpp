// libFuzzer target for the JSON documents of mopred::io: linkage files and marker maps. Any input
// either parses (and, for a linkage, validates into a Linkage whose body plan builds) or throws a
// mopred::Error (JsonError, LinkageError). Anything else is a bug.
#include <cstddef>
#include <cstdint>
#include <string>

#include "mopred/chain/body_plan.hpp"
#include "mopred/io/linkage_json.hpp"
#include "mopred/io/marker_map_json.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const mopred::io::LinkageFile f = mopred::io::parse_linkage(text, "fuzz.json");
    const mopred::BodyPlan plan(f.linkage);
    (void)plan.param_names();
  } catch (const mopred::Error&) {
  }
  try {
    (void)mopred::io::parse_marker_map(text, "fuzz.json");
  } catch (const mopred::Error&) {
  }
  return 0;
}
