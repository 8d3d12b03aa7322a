#pragma once
/// @file predictor.hpp
/// Motion prediction from a set of stored descriptors (Faraway 2003; docs/prediction.md):
///   - knn:  the k most similar stored motions (neighbours.hpp), their descriptors averaged
///           (combine.hpp: weighted median by default), decoded for the new subject and task;
///   - warp: one stored motion (a given trial, or the most similar) decoded for the new subject
///           and task ("use them to predict the motion for the new individual").
/// A task is one or more phases (the paper's box task: carry, release and return, reach back,
/// return), predicted as one continuous motion: phase i + 1 starts where phase i ended — the
/// end marker exactly, every other curve by an offset that fades out over the first
/// `blend_fraction` of the phase (minimum-jerk profile), so the posture is continuous at the seam.
///
/// A Predictor is built once from exemplars and descriptors (immutable, shareable between
/// threads); predict() needs a per-thread DescriptorWorkspace. Pure computation.
#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "mopred/descriptor/descriptor.hpp"
#include "mopred/predict/combine.hpp"
#include "mopred/predict/neighbours.hpp"

namespace mopred {

/// Regression: the descriptor of each phase is predicted by a fitted model
/// (regression/descriptor_model.hpp) and given to the predictor through a PhaseDescriptorSource.
enum class Method { Knn, Warp, Regression };

/// "knn" / "warp" / "regression"; parse throws ParameterError for anything else.
[[nodiscard]] const char* method_name(Method m) noexcept;
[[nodiscard]] Method parse_method(const std::string& text);

/// The new subject: lengths are required (from explicit values, a stature model, ...); stature,
/// sex and age only steer the neighbour choice.
struct SubjectSpec {
  std::vector<double> lengths_m;  ///< linkage link order
  std::optional<double> stature_m;
  std::optional<std::string> sex;
  std::optional<double> age;
  /// First-frame positions of Displacement input paths (input order; nullopt: the neighbours').
  std::vector<std::optional<Vec3>> anchors;
};

/// One phase of a task.
struct PhaseSpec {
  std::optional<std::string> task;   ///< candidates with this task label only (nullopt: all)
  /// End marker at the end of the phase; nullopt: the neighbours' combined target (e.g. the rest
  /// position the hand returns to after releasing a box), chosen by the other criteria.
  std::optional<Vec3> target;
  std::optional<double> duration_s;  ///< nullopt: the neighbours' combined duration
};

struct PredictOptions {
  Method method = Method::Knn;
  int k = 5;
  Average average = Average::WeightedMedian;
  SimilarityScheme scheme;
  std::optional<std::int64_t> warp_trial;  ///< warp only, single phase: this stored trial
  std::optional<double> rate_hz;           ///< output rate (nullopt: the first phase's)
  std::span<const std::uint8_t> allowed;   ///< candidate mask (empty: all), e.g. for cross-validation
};

struct PhasePrediction {
  std::string task;                   ///< "" when not restricted
  Vec3 start = Vec3::Zero(), target = Vec3::Zero();
  std::vector<Neighbour> neighbours;  ///< with ranks and weights (warp: the one motion used)
  Descriptor descriptor;              ///< the combined (and blended) descriptor decoded
  int first_frame = 0, last_frame = 0;  ///< in the whole motion
  std::vector<ClampRecord> clamps;
};

struct Prediction {
  Motion motion;  ///< all phases, continuous (a seam frame appears once)
  std::vector<PhasePrediction> phases;
};

/// Gives the descriptor of one phase (the regression method): called in phase order with the
/// phase index, the phase and its start (the previous phase's target; for the first phase the
/// requested start, which may be nullopt). Returns the phase's task, neighbours (may be empty) and
/// descriptor; the predictor blends, decodes and joins the phases as for knn.
using PhaseDescriptorSource =
    std::function<PhasePrediction(std::size_t phase, const PhaseSpec& spec, const std::optional<Vec3>& start)>;

class Predictor {
 public:
  /// @param exemplars    what is known of each stored motion (parallel to descriptors)
  /// @param descriptors  of `linkage` with m coefficients, each checked (check_descriptor)
  /// @param blend_fraction  continuity blend window of later phases, in (0, 1]
  /// Throws ParameterError naming the first bad descriptor or a size mismatch.
  Predictor(const Linkage& linkage, int m, std::vector<Exemplar> exemplars, std::vector<Descriptor> descriptors,
            double blend_fraction = 0.3, const DescriptorOptions& options = {});

  [[nodiscard]] const DescriptorPlan& plan() const noexcept { return plan_; }
  [[nodiscard]] std::span<const Exemplar> exemplars() const noexcept { return exemplars_; }
  /// The exemplars as the neighbour selection reads them (select_neighbours): all of them, or
  /// those of one task label (nullptr when no exemplar has it).
  [[nodiscard]] const NeighbourTable& neighbour_table() const noexcept { return table_; }
  [[nodiscard]] const NeighbourTable* neighbour_table(const std::string& task) const {
    const auto it = task_tables_.find(task);
    return it == task_tables_.end() ? nullptr : &it->second;
  }
  [[nodiscard]] const Descriptor& descriptor(int index) const { return descriptors_.at(index); }
  [[nodiscard]] int size() const noexcept { return static_cast<int>(exemplars_.size()); }
  /// Index of a stored trial, or -1.
  [[nodiscard]] int find_trial(std::int64_t trial_id) const noexcept;

  /// Predicts a motion of one or more phases. `start` is the end marker's start (nullopt: the
  /// first phase's neighbours' combined start). Throws ParameterError (bad subject, no phases,
  /// k < 1, an unknown warp trial, no stored motion for a phase's task — naming it),
  /// UnreachableError when a start or target is out of reach for these lengths (distance and reach).
  [[nodiscard]] Prediction predict(const SubjectSpec& subject, const std::optional<Vec3>& start,
                                   std::span<const PhaseSpec> phases, const PredictOptions& options,
                                   DescriptorWorkspace& ws) const;

  /// Same with the descriptor of every phase from `source` instead of the stored motions (the
  /// neighbour options are not used); decoding, continuity, clamps and checks as above.
  [[nodiscard]] Prediction predict(const SubjectSpec& subject, const std::optional<Vec3>& start,
                                   std::span<const PhaseSpec> phases, const PredictOptions& options,
                                   const PhaseDescriptorSource& source, DescriptorWorkspace& ws) const;

 private:
  DescriptorPlan plan_;
  std::vector<Exemplar> exemplars_;
  std::vector<Descriptor> descriptors_;
  NeighbourTable table_;  // the exemplars laid out for neighbour selection
  Eigen::VectorXd blend_;  // m coefficients of the fading offset profile (1 at t = 0, 0 from blend_fraction)
  std::map<std::string, NeighbourTable> task_tables_;  // the exemplars of each task label
};

}  // namespace mopred
