#pragma once
/// @file eval_query.hpp
/// What a prediction method is told about a held-out trial, and the signature every method
/// (the baselines of baselines.hpp, knn and warp of predictor_methods.hpp) implements to be evaluated.
#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "mopred/geometry/vec.hpp"
#include "mopred/motion/motion.hpp"

namespace mopred {

/// The inputs of one prediction: the held-out trial's task and subject, never its motion.
struct EvalQuery {
  int index = -1;             ///< index of the held-out trial in its EvalSet (bookkeeping only)
  std::int64_t trial_id = 0;  ///< its trial id (database id)
  std::string subject;        ///< subject id
  std::string task;           ///< task key (e.g. "1->12": from -> to for hugmp-reach)
  Vec3 start = Vec3::Zero();   ///< end marker (main chain's distal marker) at the first frame, metres
  Vec3 target = Vec3::Zero();  ///< end marker at the last frame, metres
  std::optional<double> stature_m;     ///< the subject's stature when known
  std::optional<std::string> sex;      ///< the subject's sex when known (as stored, e.g. "f" / "m")
  std::vector<double> link_lengths_m;  ///< measured segment lengths: per link (linkage link
                                       ///< order), the median over frames of measure_link_lengths
  double duration_s = 0.0;             ///< duration of the held-out motion
  /// First-frame position of every input path's marker (Linkage::input_paths() order): where the
  /// subject stands (arm3: the shoulder), a known input like start and target.
  std::vector<Vec3> anchors;
  /// The trial's labels and subject attributes (EvalTrial::labels): covariates of a regression
  /// formula, known before the motion like stature and sex.
  std::map<std::string, std::string> labels;
};

/// A prediction method under evaluation: the motion predicted for `query` from the trials whose
/// EvalSet indices are in `training` (sorted ascending; the cross-validation scheme guarantees
/// that it holds neither the query nor, for leave-one-subject-out, any trial of its subject).
/// A method must use no other trial of the set. The returned motion must hold the markers the
/// metric counts; any frame count >= 2 (it is time-normalised before comparison). A method that
/// cannot predict a query (e.g. no training motion of its task) throws a mopred::Error: the
/// runner records the failure with its message.
using Predict = std::function<Motion(const EvalQuery& query, std::span<const int> training)>;

}  // namespace mopred
