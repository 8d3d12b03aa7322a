#pragma once
// Private helpers of the motion file readers: whole-file read and write with typed errors.
#include <cstdint>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "mopred/error.hpp"
#include "mopred/io/parse_error.hpp"

namespace mopred::io::detail {

// Reads the whole file; throws ParseError (no position) when it cannot be opened or read.
inline std::vector<std::uint8_t> read_file_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ParseError::whole_file(path, "cannot open the file for reading");
  std::vector<char> buf((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) throw ParseError::whole_file(path, "read error");
  return std::vector<std::uint8_t>(buf.begin(), buf.end());
}

// Writes `data` to `path` (truncating); throws mopred::Error when that fails.
inline void write_file_bytes(const std::string& path, const void* data, std::size_t size) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) throw Error(path + ": cannot open the file for writing");
  out.write(static_cast<const char*>(data), static_cast<std::streamsize>(size));
  out.close();
  if (!out) throw Error(path + ": write error");
}

}  // namespace mopred::io::detail
