#pragma once
/// @file error.hpp
/// Typed errors of mopred. Every check at a public boundary throws one of these with the actual
/// values in the message; the CLI turns them into exit code 1, the HTTP service into a 400 body and
/// the Python module into ValueError, so the wording is written once, here and at the throw site.
#include <stdexcept>
#include <string>

namespace mopred {

/// Base of every error mopred throws on bad input.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A linkage definition that cannot be built. `item()` names the offending marker, chain or pivot.
class LinkageError : public Error {
 public:
  enum class Kind {
    UnknownMarker,     ///< a chain, pivot or frame names a marker the linkage does not declare
    DuplicateName,     ///< a marker or chain name appears twice
    TooFewLinks,       ///< a closed chain with fewer than two links (a free chain with none)
    RepeatedMarker,    ///< a marker appears twice in one chain
    PivotNotInChain,   ///< a pivot is not an interior marker of its chain
    AnchorNotPlaced,   ///< a branch starts at (or refers to) a marker no earlier chain places
    PlacedTwice,       ///< an interior marker already placed by an earlier chain
    MarkerNotPlaced,   ///< a declared marker that no chain places
    BadValue,          ///< any other invalid field (empty name, bad kind, ...)
  };
  LinkageError(Kind kind, std::string item, const std::string& message)
      : Error(message), kind_(kind), item_(std::move(item)) {}
  [[nodiscard]] Kind kind() const noexcept { return kind_; }
  [[nodiscard]] const std::string& item() const noexcept { return item_; }

 private:
  Kind kind_;
  std::string item_;
};

/// Segment lengths that are not usable (zero, negative, not finite, wrong count).
class LengthError : public Error {
 public:
  using Error::Error;
};

/// Endpoints of a chain that the chain cannot span with its segment lengths: farther apart than
/// its total length or closer than its minimum reach max(0, 2 * longest link - total length).
class UnreachableError : public Error {
 public:
  UnreachableError(const std::string& message, double distance_m, double min_reach_m,
                   double max_reach_m)
      : Error(message), distance_m_(distance_m), min_reach_m_(min_reach_m),
        max_reach_m_(max_reach_m) {}
  [[nodiscard]] double distance_m() const noexcept { return distance_m_; }
  [[nodiscard]] double min_reach_m() const noexcept { return min_reach_m_; }
  [[nodiscard]] double max_reach_m() const noexcept { return max_reach_m_; }

 private:
  double distance_m_, min_reach_m_, max_reach_m_;
};

/// A parameter or posture array of the wrong size, or holding NaN/inf.
class ParameterError : public Error {
 public:
  using Error::Error;
};

}  // namespace mopred
