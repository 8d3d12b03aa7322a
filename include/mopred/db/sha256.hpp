#pragma once
/// @file sha256.hpp
/// SHA-256 (FIPS 180-4), used to identify imported source files. Self-contained; tested against
/// the NIST example vectors.
#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>

namespace mopred::db {

/// Incremental SHA-256.
class Sha256 {
 public:
  Sha256() noexcept;
  void update(std::span<const std::uint8_t> bytes) noexcept;
  void update(std::string_view text) noexcept;
  /// Finishes and returns the 32-byte digest; the object is reset afterwards.
  [[nodiscard]] std::array<std::uint8_t, 32> finish() noexcept;

 private:
  void block(const std::uint8_t* p) noexcept;
  std::array<std::uint32_t, 8> h_{};
  std::array<std::uint8_t, 64> buf_{};
  std::size_t buf_len_ = 0;
  std::uint64_t total_ = 0;
};

/// Lower-case hex digest of `bytes`.
[[nodiscard]] std::string sha256_hex(std::span<const std::uint8_t> bytes);
[[nodiscard]] std::string sha256_hex(std::string_view text);
/// Lower-case hex digest of a file's bytes; throws mopred::Error naming the file if unreadable.
[[nodiscard]] std::string sha256_file(const std::string& path);

}  // namespace mopred::db
