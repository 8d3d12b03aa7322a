#pragma once
/// @file neighbours.hpp
/// Nearest-neighbour selection by ranks (Faraway 2003, "similarity"; docs/prediction.md).
///
/// Each criterion (target distance, start distance, |stature difference|, ...) ranks the
/// candidates (ties get the average rank, as R's rank()); the weighted sum of the ranks is the
/// candidate's score; the k lowest scores are the neighbours (ties broken by the target distance,
/// then by trial id, so the choice is deterministic), weighted k, k-1, ..., 1 (triangular) or
/// equally. A criterion the query does not give is skipped; a candidate without the value is
/// ranked after every candidate that has it.
///
/// Cost: O(N) expected per query, O(N log N) at worst. Each criterion's values are counted into
/// buckets over their range; a bucket's counts bound every candidate's rank, so its score, from
/// below and above; only the few candidates whose lower bound does not exceed the k-th smallest
/// upper bound get exact ranks (by counting the members of their buckets), and the k best of
/// them are the neighbours. When the bounds are too loose (values crowded into a few buckets)
/// every rank is computed exactly by a bucket sort. Both give the ranks of the full sort
/// exactly: tested equal to the sorting reference select_neighbours_full. Pure computation;
/// thread safe (per-thread scratch, no allocation per query beyond the result).
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "mopred/error.hpp"
#include "mopred/geometry/vec.hpp"

namespace mopred {

/// What neighbour selection knows of a stored motion.
struct Exemplar {
  std::int64_t trial_id = 0;
  std::string subject;               ///< "" when unknown
  std::optional<double> stature_m;
  std::optional<std::string> sex;    ///< "f" / "m" (any string compares by equality)
  std::optional<double> age;
  std::string task;                  ///< task label ("" when none)
  Vec3 start = Vec3::Zero();         ///< end marker at the first frame
  Vec3 target = Vec3::Zero();        ///< end marker at the last frame
};

/// The new subject and task.
struct NeighbourQuery {
  std::optional<Vec3> target;        ///< nullopt: the target criterion is skipped
  std::optional<Vec3> start;
  std::optional<double> stature_m;
  std::optional<std::string> sex;
  std::optional<double> age;
  std::optional<std::string> task;   ///< only candidates with this task label
};

enum class Criterion {
  Target,   ///< |target - candidate target| (skipped when the query has no target)
  Start,    ///< |start - candidate start| (skipped when the query has no start)
  Stature,  ///< |stature - candidate stature|
  Age,      ///< |age - candidate age|
  Sex,      ///< 0 for the same sex, 1 otherwise
};

struct WeightedCriterion {
  Criterion criterion = Criterion::Target;
  double weight = 1.0;  ///< multiplies the criterion's ranks; finite and > 0
};

enum class NeighbourWeights {
  Triangular,  ///< k, k-1, ..., 1 (the paper)
  Equal,       ///< 1 each
};

/// A pluggable similarity scheme. The default is the paper's (target + stature) plus the start
/// distance whenever the query gives a start (the hand's start matters as much as its target
/// when motions start from different places, as in hugmp-reach).
struct SimilarityScheme {
  std::vector<WeightedCriterion> criteria{{Criterion::Target, 1.0}, {Criterion::Start, 1.0},
                                          {Criterion::Stature, 1.0}};
  NeighbourWeights weights = NeighbourWeights::Triangular;
  /// Throws ParameterError for no criteria, a repeated criterion or a weight that is not > 0.
  void validate() const;
  /// e.g. "target+start+stature/triangular", or with weights "target*2+stature/equal".
  [[nodiscard]] std::string name() const;
  /// Parses name(): criteria joined by '+', each optionally "*weight", then "/triangular" or
  /// "/equal" (optional). Throws ParameterError naming the bad token.
  [[nodiscard]] static SimilarityScheme parse(const std::string& text);
};

struct Neighbour {
  int index = 0;                 ///< into the exemplars
  std::int64_t trial_id = 0;
  int rank = 0;                  ///< 1 = most similar
  double score = 0.0;            ///< weighted rank sum
  double weight = 0.0;           ///< un-normalised neighbour weight
  double target_distance_m = 0.0;  ///< 0 when the query has no target
};

/// The exemplars' values laid out for selection (one array per coordinate, labels as codes),
/// built once from the exemplars (a Predictor keeps one), so that a query reads a few dense
/// arrays instead of every exemplar's record. Immutable.
class NeighbourTable {
 public:
  NeighbourTable() = default;
  explicit NeighbourTable(std::span<const Exemplar> exemplars);
  /// A table of some of the exemplars only (`rows`: their indices, e.g. one task's), so that a
  /// query over them reads contiguous arrays. Neighbours still carry the exemplar indices, and a
  /// candidate mask is still one flag per exemplar; `among` cannot be given with such a table.
  NeighbourTable(std::span<const Exemplar> exemplars, std::span<const int> rows);
  /// Rows (the exemplars it holds).
  [[nodiscard]] std::size_t size() const noexcept { return trial_id_.size(); }
  /// Exemplars of the set it was built from (the size of a candidate mask).
  [[nodiscard]] std::size_t exemplar_count() const noexcept { return exemplar_count_; }

 private:
  friend struct NeighbourTableAccess;
  void fill(std::span<const Exemplar> exemplars, std::span<const int> rows, bool subset);
  std::size_t exemplar_count_ = 0;
  bool subset_ = false;                              // rows are index_'s exemplars, not all of them
  std::vector<int> index_;                           // exemplar index per row (subset only)
  std::vector<std::int64_t> trial_id_;
  std::vector<double> tx_, ty_, tz_, sx_, sy_, sz_;  // target, start
  std::vector<double> stature_, age_;                // NaN: unknown
  std::vector<int> sex_, task_;                      // codes into the name lists; sex -1: unknown
  std::vector<std::string> sex_names_, task_names_;
};

/// The k most similar exemplars (fewer when fewer candidates; weights then n, n-1, ..., 1).
/// `allowed` (empty = all, else one flag per exemplar) restricts the candidates, e.g. for
/// cross-validation. Throws ParameterError for k < 1, a non-finite query value, a bad scheme or a
/// mask of the wrong size. Returns an empty list when no candidate is left.
/// `among` (empty = every exemplar) lists the exemplar indices to consider, e.g. a per-task index
/// built once (the task and mask filters still apply to them).
[[nodiscard]] std::vector<Neighbour> select_neighbours(std::span<const Exemplar> exemplars,
                                                       const NeighbourQuery& query,
                                                       const SimilarityScheme& scheme, int k,
                                                       std::span<const std::uint8_t> allowed = {},
                                                       std::span<const int> among = {});

/// The same from a table built from the same exemplars (the same result; no per-query pass over
/// the exemplar records).
[[nodiscard]] std::vector<Neighbour> select_neighbours(const NeighbourTable& table, const NeighbourQuery& query,
                                                       const SimilarityScheme& scheme, int k,
                                                       std::span<const std::uint8_t> allowed = {},
                                                       std::span<const int> among = {});

/// The same by sorting every criterion's values, O(N log N): the reference the fast path is
/// tested against (and a readable statement of the rule).
[[nodiscard]] std::vector<Neighbour> select_neighbours_full(std::span<const Exemplar> exemplars,
                                                            const NeighbourQuery& query,
                                                            const SimilarityScheme& scheme, int k,
                                                            std::span<const std::uint8_t> allowed = {},
                                                            std::span<const int> among = {});

}  // namespace mopred
