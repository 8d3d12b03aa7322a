#pragma once
/// @file parse_error.hpp
/// ParseError: the one error the motion file readers of mopred::io throw on input they cannot
/// read. It names the file, where in it the problem is (a byte offset for binary formats, a
/// 1-based line number for text formats, or nothing when the file cannot be opened at all) and
/// what was expected there.
#include <cstdint>
#include <optional>
#include <string>

#include "mopred/error.hpp"

namespace mopred {

/// A motion file (C3D, TRC, ...) that cannot be read. `what()` reads
/// "<file>: byte <offset>: <detail>" or "<file>: line <n>: <detail>" or "<file>: <detail>".
class ParseError : public Error {
 public:
  /// Error at byte `byte_offset` (0-based, from the start of the file) of a binary file.
  [[nodiscard]] static ParseError at_byte(std::string file, std::uint64_t byte_offset,
                                          std::string detail) {
    return ParseError(std::move(file), byte_offset, std::nullopt, std::move(detail));
  }
  /// Error on line `line` (1-based) of a text file.
  [[nodiscard]] static ParseError at_line(std::string file, std::uint64_t line,
                                          std::string detail) {
    return ParseError(std::move(file), std::nullopt, line, std::move(detail));
  }
  /// Error with no position (the file cannot be opened or read).
  [[nodiscard]] static ParseError whole_file(std::string file, std::string detail) {
    return ParseError(std::move(file), std::nullopt, std::nullopt, std::move(detail));
  }

  /// The file name given to the reader (a path, or the name passed to a *_bytes/_text reader).
  [[nodiscard]] const std::string& file() const noexcept { return file_; }
  /// 0-based byte offset of the problem, for binary formats.
  [[nodiscard]] std::optional<std::uint64_t> byte_offset() const noexcept { return byte_; }
  /// 1-based line of the problem, for text formats.
  [[nodiscard]] std::optional<std::uint64_t> line() const noexcept { return line_; }
  /// What was expected (the message without the file and position prefix).
  [[nodiscard]] const std::string& detail() const noexcept { return detail_; }

 private:
  ParseError(std::string file, std::optional<std::uint64_t> byte, std::optional<std::uint64_t> line,
             std::string detail)
      : Error(compose(file, byte, line, detail)), file_(std::move(file)), byte_(byte),
        line_(line), detail_(std::move(detail)) {}

  static std::string compose(const std::string& file, std::optional<std::uint64_t> byte,
                             std::optional<std::uint64_t> line, const std::string& detail) {
    std::string s = file.empty() ? std::string("<unnamed>") : file;
    if (byte) s += ": byte " + std::to_string(*byte);
    if (line) s += ": line " + std::to_string(*line);
    return s + ": " + detail;
  }

  std::string file_;
  std::optional<std::uint64_t> byte_;
  std::optional<std::uint64_t> line_;
  std::string detail_;
};

}  // namespace mopred
