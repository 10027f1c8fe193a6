#include "methods/skeleton_simulator.h"

#include <limits>

#include "core/error.h"
#include "core/file.h"
#include "core/json.h"
#include "core/strings.h"
#include "core/thread_pool.h"
#include "core/timing.h"
#include "methods/internal/correction_io.h"
#include "metrics/prediction_files.h"
#include "scenes/dataset.h"
#include "scenes/skeleton_pairs.h"

namespace posebench::methods {
namespace {

constexpr std::string_view kFormatName = "posebench.skeleton_simulator";

// The skeleton_pairs reader, or a one-line bad-input Error naming the folder for another kind.
scenes::SkeletonPairsDataset OpenPairs(const std::filesystem::path& dataset_dir) {
  const scenes::Dataset dataset = scenes::Dataset::Open(dataset_dir);
  if (dataset.kind() != "skeleton_pairs")
    throw core::Error::BadInput(
        dataset_dir.string(),
        core::StrCat("skeleton_simulator reads skeleton_pairs datasets, not ", dataset.kind()));
  return scenes::SkeletonPairsDataset::Open(dataset_dir);
}

class SkeletonSimulatorMethod final : public Method {
 public:
  std::string_view name() const override { return "skeleton_simulator"; }
  std::vector<std::string> tasks() const override {
    return {"human_joints", "skeleton_correction"};
  }
  std::string_view summary() const override {
    return "The skeleton_pairs dataset's stored estimated skeletons (its error simulator) as "
           "joint predictions";
  }
  core::Json ResolveParams(const core::ConfigNode& /*params*/) const override {
    return core::Json::object();
  }

  TrainSummary Train(const std::filesystem::path& dataset_dir, const core::Json& /*params*/,
                     const std::filesystem::path& model_path,
                     const InputFiles& inputs) const override {
    RequireInputs(*this, inputs, true, model_path.string());
    const auto start = core::SteadyClock::now();
    const scenes::SkeletonPairsDataset pairs = OpenPairs(dataset_dir);
    core::WriteJsonFile(model_path,
                        {{"format", kFormatName}, {"version", kSkeletonSimulatorModelVersion}});
    TrainSummary summary;
    summary.elapsed_s = core::SecondsSince(start);
    summary.train_frames = pairs.frames();
    summary.details = {{"estimator", pairs.estimator()}};
    return summary;
  }

  PredictSummary Predict(const std::filesystem::path& model_path,
                         const std::filesystem::path& dataset_dir,
                         const std::filesystem::path& predictions_path, std::string_view task,
                         const InputFiles& inputs) const override {
    RequireTask(*this, task);
    RequireInputs(*this, inputs, false, predictions_path.string());
    const auto start = core::SteadyClock::now();
    internal::ReadJsonModel(model_path, kFormatName, name(), kSkeletonSimulatorModelVersion);
    const scenes::SkeletonPairsDataset pairs = OpenPairs(dataset_dir);
    const int64_t frames = pairs.frames();
    std::vector<metrics::JointPredictionFrame> predicted(static_cast<size_t>(frames));
    core::ParallelFor(0, frames, 16, [&](int64_t b, int64_t e) {
      for (int64_t f = b; f < e; ++f) {
        const scenes::SkeletonPair pair = pairs.Read(f);
        metrics::JointSet& joints = predicted[static_cast<size_t>(f)].joints;
        joints.resize(bodymodels::kNumJoints, 3);
        for (int j = 0; j < bodymodels::kNumJoints; ++j)
          joints.row(j) = pair.estimate_camera_m[static_cast<size_t>(j)].transpose();
      }
    });
    std::map<int64_t, metrics::JointPredictionFrame> file;
    for (int64_t f = 0; f < frames; ++f) file[f] = std::move(predicted[static_cast<size_t>(f)]);
    metrics::WriteJointPredictions(predictions_path, file);
    return {core::SecondsSince(start), frames};
  }
};

}  // namespace

std::unique_ptr<Method> MakeSkeletonSimulatorMethod() {
  return std::make_unique<SkeletonSimulatorMethod>();
}

}  // namespace posebench::methods
