// knn and warp under evaluation. See include/mopred/evaluation/predictor_methods.hpp.
#include "mopred/evaluation/predictor_methods.hpp"

#include <memory>

namespace mopred {

const char* length_source_name(LengthSource s) noexcept { return s == LengthSource::measured ? "measured" : "stature"; }

LengthSource parse_length_source(const std::string& text) {
  if (text == "measured") return LengthSource::measured;
  if (text == "stature") return LengthSource::stature;
  throw ParameterError("segment lengths: expected measured or stature, got '" + text + "'");
}

const char* average_name(Average a) noexcept { return a == Average::WeightedMedian ? "median" : "mean"; }

Average parse_average(const std::string& text) {
  if (text == "median") return Average::WeightedMedian;
  if (text == "mean") return Average::WeightedMean;
  throw ParameterError("average: expected median or mean, got '" + text + "'");
}

EvalDescriptors::EvalDescriptors(const EvalSet& set, int m, const DescriptorOptions& options)
    : set_(&set), m_(m), coding_(coding_name(options)), predictor_([&] {
        const DescriptorPlan plan(set.linkage(), m, options);  // throws ParameterError for m < 4
        BSplineFitCache cache(plan.basis());
        std::vector<Exemplar> exemplars;
        std::vector<Descriptor> descriptors;
        for (int i = 0; i < set.size(); ++i) {
          const EvalTrial& t = set.trial(i);
          try {
            descriptors.push_back(encode_descriptor(plan, t.motion, &cache));
          } catch (const Error& e) {
            exemplar_of_.push_back(-1);
            unencoded_.emplace_back(t.id, e.what());
            continue;
          }
          exemplar_of_.push_back(static_cast<int>(exemplars.size()));
          trial_of_.push_back(i);
          exemplars.push_back(Exemplar{t.id, t.subject, t.stature_m, t.sex, std::nullopt, t.task, set.start(i),
                                       set.target(i)});
        }
        return Predictor(set.linkage(), m, std::move(exemplars), std::move(descriptors), 0.3, options);
      }()) {}

HeldOutWorkspace::HeldOutWorkspace(const EvalDescriptors& d)
    : allowed(static_cast<std::size_t>(d.predictor().size()), 0), decode(d.predictor().plan()) {}

namespace {

// Sets the mask of the training exemplars and clears it again on leaving (also on a throw).
class TrainingMask {
 public:
  TrainingMask(const EvalDescriptors& d, std::span<const int> training, std::vector<std::uint8_t>& mask)
      : d_(d), training_(training), mask_(mask) {
    for (const int t : training_)
      if (const int e = d_.exemplar_of(t); e >= 0) {
        mask_[static_cast<std::size_t>(e)] = 1;
        ++count_;
      }
  }
  ~TrainingMask() {
    for (const int t : training_)
      if (const int e = d_.exemplar_of(t); e >= 0) mask_[static_cast<std::size_t>(e)] = 0;
  }
  TrainingMask(const TrainingMask&) = delete;
  TrainingMask& operator=(const TrainingMask&) = delete;
  [[nodiscard]] int count() const noexcept { return count_; }

 private:
  const EvalDescriptors& d_;
  std::span<const int> training_;
  std::vector<std::uint8_t>& mask_;
  int count_ = 0;
};

std::vector<double> query_lengths(const EvalQuery& q, LengthSource source, const StatureModel* model) {
  if (source == LengthSource::measured) return q.link_lengths_m;
  if (model == nullptr) throw ParameterError("segment lengths from stature: no stature model given");
  if (!q.stature_m) throw ParameterError("segment lengths from stature: trial " + std::to_string(q.trial_id) +
                                         " (subject " + q.subject + ") has no stature");
  return model->predict(*q.stature_m, q.sex ? sex_from_text(*q.sex) : std::nullopt).links_m;
}

}  // namespace

SubjectSpec held_out_subject(const Linkage& lk, const EvalQuery& query, LengthSource source, const StatureModel* model) {
  SubjectSpec subject;
  subject.lengths_m = query_lengths(query, source, model);
  subject.stature_m = query.stature_m;
  subject.sex = query.sex;
  const auto& paths = lk.input_paths();
  if (query.anchors.size() != paths.size())
    throw ParameterError("held-out prediction: trial " + std::to_string(query.trial_id) + " has " +
                         std::to_string(query.anchors.size()) + " anchors, linkage '" + lk.id() + "' " +
                         std::to_string(paths.size()) + " input paths");
  for (std::size_t i = 0; i < paths.size(); ++i)
    subject.anchors.push_back(paths[i].kind == PathKind::Displacement ? std::optional<Vec3>(query.anchors[i])
                                                                      : std::nullopt);
  return subject;
}

Prediction predict_held_out(const EvalDescriptors& d, const EvalQuery& query, std::span<const int> training,
                            Method method, const MethodParams& params, const StatureModel* model, HeldOutWorkspace& ws) {
  const Linkage& lk = d.set().linkage();
  if (ws.allowed.size() != static_cast<std::size_t>(d.predictor().size()))
    throw ParameterError("held-out prediction: workspace of another descriptor set");
  for (const int t : training)
    if (t < 0 || t >= d.set().size())
      throw ParameterError("held-out prediction: training index " + std::to_string(t) + " outside the set of " +
                           std::to_string(d.set().size()) + " trials");
  const SubjectSpec subject = held_out_subject(lk, query, params.lengths, model);
  const TrainingMask mask(d, training, ws.allowed);
  if (mask.count() == 0)
    throw ParameterError("held-out prediction: none of the " + std::to_string(training.size()) +
                         " training trials of trial " + std::to_string(query.trial_id) + " has a descriptor");
  const PhaseSpec phase{params.same_task ? std::optional<std::string>(query.task) : std::nullopt, query.target,
                        std::nullopt};
  PredictOptions options;
  options.method = method;
  options.k = params.k;
  options.average = params.average;
  options.scheme = params.scheme;
  options.allowed = ws.allowed;
  return d.predictor().predict(subject, query.start, std::span<const PhaseSpec>(&phase, 1), options, ws.decode);
}

void check_length_source(const EvalSet& set, LengthSource source, const StatureModel* model) {
  if (source != LengthSource::stature) return;
  if (model == nullptr) throw ParameterError("segment lengths from stature: no stature model given");
  model->check_linkage(set.linkage());
  for (int i = 0; i < set.size(); ++i)
    if (!set.trial(i).stature_m)
      throw ParameterError("segment lengths from stature: trial " + std::to_string(set.trial(i).id) + " (subject " +
                           set.trial(i).subject + ") has no stature; give the subjects' statures or use measured lengths");
}

Predict make_predictor_method(const EvalDescriptors& d, Method method, const MethodParams& params,
                              const StatureModel* model) {
  if (method != Method::Knn && method != Method::Warp)
    throw ParameterError(std::string("held-out prediction: knn or warp, not ") + method_name(method));
  if (params.k < 1) throw ParameterError("k must be >= 1, got " + std::to_string(params.k));
  params.scheme.validate();
  if (params.m != d.m())
    throw ParameterError("method parameters ask for m = " + std::to_string(params.m) + ", the descriptors have m = " +
                         std::to_string(d.m()));
  if (coding_name(params.coding) != d.coding())
    throw ParameterError("method parameters ask for the coding " + coding_name(params.coding) +
                         ", the descriptors are coded " +
                         d.coding());
  check_length_source(d.set(), params.lengths, model);
  auto ws = std::make_shared<HeldOutWorkspace>(d);
  return [&d, method, params, model, ws](const EvalQuery& q, std::span<const int> training) {
    return predict_held_out(d, q, training, method, params, model, *ws).motion;
  };
}

}  // namespace mopred
