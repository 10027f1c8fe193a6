#include "methods/ksys_nn.h"

#include <vector>

#include "core/error.h"
#include "core/file.h"
#include "core/json.h"
#include "core/strings.h"
#include "core/thread_pool.h"
#include "core/timing.h"
#include "methods/internal/correction_io.h"
#include "methods/internal/correction_pairs.h"
#include "metrics/prediction_files.h"

namespace posebench::methods {
namespace {

constexpr std::string_view kFormatName = "posebench.ksys_nn";

core::Json FeaturesToJson(std::span<const fitting::BoneDirections> features) {
  core::Json rows = core::Json::array();
  for (const fitting::BoneDirections& h : features) {
    core::Json row = core::Json::array();
    for (int b = 0; b < fitting::kNumBones; ++b)
      for (int a = 0; a < 3; ++a) row.push_back(h(b, a));
    rows.push_back(std::move(row));
  }
  return rows;
}

std::vector<fitting::BoneDirections> FeaturesFromJson(const core::Json& rows,
                                                      const std::string& where) {
  if (!rows.is_array() || rows.empty())
    throw core::Error::BadInput(where, "must be a non-empty array");
  std::vector<fitting::BoneDirections> features;
  for (const core::Json& row : rows) {
    if (!row.is_array() || row.size() != 3 * fitting::kNumBones)
      throw core::Error::BadInput(where, "rows must hold 57 numbers");
    fitting::BoneDirections& h = features.emplace_back();
    for (int i = 0; i < 3 * fitting::kNumBones; ++i) {
      const core::Json& v = row[static_cast<size_t>(i)];
      if (!v.is_number() || !std::isfinite(v.get<double>()))
        throw core::Error::BadInput(where, "rows must hold finite numbers");
      h(i / 3, i % 3) = v.get<double>();
    }
  }
  return features;
}

struct KsysModel {
  std::vector<fitting::BoneDirections> estimates;
  std::vector<fitting::BoneDirections> ground_truth;
};

KsysModel LoadModel(const std::filesystem::path& path) {
  const std::string where = path.string();
  const core::Json model =
      internal::ReadJsonModel(path, kFormatName, "ksys_nn", kKsysNnModelVersion);
  KsysModel out;
  out.estimates = FeaturesFromJson(model.value("estimate_features", core::Json()),
                                   where + ": estimate_features");
  out.ground_truth = FeaturesFromJson(model.value("ground_truth_features", core::Json()),
                                      where + ": ground_truth_features");
  if (out.estimates.size() != out.ground_truth.size())
    throw core::Error::BadInput(where,
                                "estimate_features and ground_truth_features differ in size");
  return out;
}

class KsysNnMethod final : public Method {
 public:
  std::string_view name() const override { return "ksys_nn"; }
  std::vector<std::string> tasks() const override {
    return {"skeleton_correction", "human_joints"};
  }
  std::string_view summary() const override {
    return "K-SYS pose correction: the nearest training estimate's ground-truth bone directions "
           "along the estimate's bone lengths";
  }
  core::Json ResolveParams(const core::ConfigNode& /*params*/) const override {
    return core::Json::object();
  }
  std::vector<MethodInput> inputs() const override {
    return {internal::CorrectionEstimatesInput()};
  }

  TrainSummary Train(const std::filesystem::path& dataset_dir, const core::Json& /*params*/,
                     const std::filesystem::path& model_path,
                     const InputFiles& inputs) const override {
    RequireInputs(*this, inputs, true, model_path.string());
    const auto start = core::SteadyClock::now();
    const internal::CorrectionTrainingPairs pairs =
        internal::ReadNonEmptyTrainingPairs(dataset_dir, inputs.at("estimates"));
    std::vector<fitting::BoneDirections> es, gs;
    for (size_t n = 0; n < pairs.estimates.size(); ++n) {
      es.push_back(fitting::SkeletonFeature(pairs.estimates[n]));
      gs.push_back(fitting::SkeletonFeature(pairs.ground_truth[n]));
    }
    core::WriteJsonFile(model_path, {{"format", kFormatName},
                                     {"version", kKsysNnModelVersion},
                                     {"estimate_features", FeaturesToJson(es)},
                                     {"ground_truth_features", FeaturesToJson(gs)}});
    TrainSummary summary;
    summary.elapsed_s = core::SecondsSince(start);
    summary.train_frames = static_cast<int64_t>(es.size());
    summary.details = {{"train_pairs", es.size()},
                       {"skipped_missing_estimate", pairs.skipped_missing},
                       {"skipped_nonfinite_estimate", pairs.skipped_nonfinite}};
    return summary;
  }

  PredictSummary Predict(const std::filesystem::path& model_path,
                         const std::filesystem::path& dataset_dir,
                         const std::filesystem::path& predictions_path, std::string_view task,
                         const InputFiles& inputs) const override {
    RequireTask(*this, task);
    RequireInputs(*this, inputs, false, predictions_path.string());
    const auto start = core::SteadyClock::now();
    const KsysModel model = LoadModel(model_path);
    const int64_t frames = internal::CorrectionDatasetFrames(dataset_dir);
    const std::map<int64_t, fitting::JointPositions> estimates =
        internal::ReadEstimateSkeletons(inputs.at("estimates"), frames, dataset_dir);
    // A null or non-finite joint: the ES passes through unchanged.
    internal::WriteCorrectedPredictions(
        estimates,
        [&](const fitting::JointPositions& es) {
          return MergeBoneDirections(es, model.ground_truth[NearestSkeletonFeature(
                                             model.estimates, fitting::SkeletonFeature(es))]);
        },
        predictions_path);
    return {core::SecondsSince(start), frames};
  }
};

}  // namespace

fitting::JointPositions MergeBoneDirections(const fitting::JointPositions& estimate,
                                            const fitting::BoneDirections& directions) {
  fitting::JointPositions c = estimate;
  for (int b = 0; b < fitting::kNumBones; ++b) {
    const int j = fitting::BoneChild(b);
    const int parent = bodymodels::JointParent(j);
    const double length = (estimate.row(j) - estimate.row(parent)).norm();
    c.row(j) = c.row(parent) + length * directions.row(b);
  }
  return c;
}

// Brute force: exact, with deterministic ties, and over the training sets of the paper's size
// (3,720 pairs) a k-d tree in 57 dimensions would visit most of its leaves anyway.
size_t NearestSkeletonFeature(std::span<const fitting::BoneDirections> features,
                              const fitting::BoneDirections& query) {
  size_t best = 0;
  double best_similarity = -std::numeric_limits<double>::infinity();
  for (size_t n = 0; n < features.size(); ++n) {
    const double s = fitting::CosineSimilarity(features[n], query);
    if (s > best_similarity) {
      best_similarity = s;
      best = n;
    }
  }
  return best;
}

std::unique_ptr<Method> MakeKsysNnMethod() {
  return std::make_unique<KsysNnMethod>();
}

}  // namespace posebench::methods
