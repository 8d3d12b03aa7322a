// Replay driver for the fuzz targets, for compilers without libFuzzer (g++): runs
// LLVMFuzzerTestOneInput over every file given (directories recursively) and, with
// --variants, over truncated and byte-flipped copies of each. Exit code 0 when every input was
// handled (read or rejected with ParseError), 77 (skip) when a path is absent; a crash or abort
// fails the run.
//   usage: <target>_replay [--variants N] PATH...
#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

namespace {

void run(const std::vector<std::uint8_t>& bytes) {
  // A copy in an exactly sized heap block, so reads past the end are caught by ASan.
  auto* buf = new std::uint8_t[std::max<std::size_t>(bytes.size(), 1)];
  std::copy(bytes.begin(), bytes.end(), buf);
  LLVMFuzzerTestOneInput(buf, bytes.size());
  delete[] buf;
}

void replay_file(const std::filesystem::path& p, int variants, std::size_t& count) {
  std::ifstream in(p, std::ios::binary);
  std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  run(bytes);
  ++count;
  if (variants <= 0 || bytes.empty()) return;
  std::uint64_t state = 0x9E3779B97F4A7C15ull ^ bytes.size();
  const auto rnd = [&]() {
    state ^= state << 13;
    state ^= state >> 7;
    state ^= state << 17;
    return state;
  };
  for (int v = 0; v < variants; ++v) {
    // Truncations at spread-out lengths, including inside the header and parameter blocks.
    const std::size_t len = v < variants / 2
                                ? static_cast<std::size_t>(rnd() % std::min<std::size_t>(bytes.size(), 4096))
                                : static_cast<std::size_t>(rnd() % bytes.size());
    run(std::vector<std::uint8_t>(bytes.begin(), bytes.begin() + static_cast<std::ptrdiff_t>(len)));
    // A few random bytes changed, mostly in the first blocks (header and parameters).
    auto flipped = bytes;
    for (int k = 0; k < 4; ++k) {
      const std::size_t limit = (k % 2 == 0) ? std::min<std::size_t>(bytes.size(), 8192) : bytes.size();
      flipped[rnd() % limit] = static_cast<std::uint8_t>(rnd());
    }
    run(flipped);
    count += 2;
  }
}

}  // namespace

int main(int argc, char** argv) {
  int variants = 0;
  std::size_t count = 0;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--variants" && i + 1 < argc) {
      variants = std::atoi(argv[++i]);
      continue;
    }
    const std::filesystem::path p(a);
    if (std::filesystem::is_directory(p)) {
      std::vector<std::filesystem::path> files;
      for (const auto& e : std::filesystem::recursive_directory_iterator(p)) {
        if (e.is_regular_file()) files.push_back(e.path());
      }
      std::sort(files.begin(), files.end());
      for (const auto& f : files) replay_file(f, variants, count);
    } else if (std::filesystem::is_regular_file(p)) {
      replay_file(p, variants, count);
    } else {
      std::printf("replay: skipped: %s is absent (shared data not available)\n", a.c_str());
      return 77;  // CTest SKIP_RETURN_CODE
    }
  }
  std::printf("replay: %zu inputs handled\n", count);
  return 0;
}
