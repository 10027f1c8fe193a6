#include "methods/identity.h"

#include "core/error.h"
#include "core/file.h"
#include "core/json.h"
#include "core/strings.h"
#include "core/timing.h"
#include "methods/internal/correction_pairs.h"
#include "metrics/prediction_files.h"

namespace posebench::methods {
namespace {

constexpr std::string_view kFormatName = "posebench.identity";
constexpr int kJoints = 20;

void CheckModel(const std::filesystem::path& path) {
  const std::string where = path.string();
  const std::string text = core::ReadFileToString(path);
  if (text.starts_with("PBFOREST"))
    throw core::Error::BadInput(
        where, "is a posebench forest model (e.g. shotton_parts), not an identity model");
  const core::Json model = core::ParseJson(text, where);
  if (!model.is_object() || model.value("format", "") != kFormatName)
    throw core::Error::BadInput(where, "not an identity model (format)");
  if (model.value("version", 0) != kIdentityModelVersion)
    throw core::Error::BadInput(
        where, core::StrCat("identity model version ", model.value("version", 0), ", expected ",
                            kIdentityModelVersion));
}

class IdentityMethod final : public Method {
 public:
  std::string_view name() const override { return "identity"; }
  std::vector<std::string> tasks() const override {
    return {"human_joints", "skeleton_correction"};
  }
  std::string_view summary() const override {
    return "Baseline: the input joint estimates unchanged (the uncorrected skeletons)";
  }
  core::Json ResolveParams(const core::ConfigNode& /*params*/) const override {
    return core::Json::object();
  }
  std::vector<MethodInput> inputs() const override {
    return {{.name = "estimates",
             .task = "human_joints",
             .training = false,
             .summary = "joint predictions of the dataset (20 joints a frame)"}};
  }

  TrainSummary Train(const std::filesystem::path& dataset_dir, const core::Json& /*params*/,
                     const std::filesystem::path& model_path,
                     const InputFiles& inputs) const override {
    RequireInputs(*this, inputs, true, model_path.string());
    const auto start = core::SteadyClock::now();
    const int64_t frames = internal::CorrectionDatasetFrames(dataset_dir);
    core::WriteJsonFile(model_path, {{"format", kFormatName}, {"version", kIdentityModelVersion}});
    TrainSummary summary;
    summary.elapsed_s = core::SecondsSince(start);
    summary.train_frames = frames;
    return summary;
  }

  PredictSummary Predict(const std::filesystem::path& model_path,
                         const std::filesystem::path& dataset_dir,
                         const std::filesystem::path& predictions_path, std::string_view task,
                         const InputFiles& inputs) const override {
    RequireTask(*this, task);
    RequireInputs(*this, inputs, false, predictions_path.string());
    const auto start = core::SteadyClock::now();
    CheckModel(model_path);
    const int64_t frames = internal::CorrectionDatasetFrames(dataset_dir);
    const std::filesystem::path& estimates_path = inputs.at("estimates");
    std::map<int64_t, metrics::JointPredictionFrame> estimates =
        metrics::ReadJointPredictions(estimates_path, kJoints);
    // The estimates must be of this dataset: every frame, and no frame beyond it.
    for (int64_t f = 0; f < frames; ++f)
      if (!estimates.contains(f))
        throw core::Error::BadInput(
            estimates_path.string(),
            core::StrCat("no frame ", f, " (the dataset ", dataset_dir.string(), " has ", frames,
                         "); estimates of another dataset?"));
    if (!estimates.empty() && estimates.rbegin()->first >= frames)
      throw core::Error::BadInput(
          estimates_path.string(),
          core::StrCat("frame ", estimates.rbegin()->first, " is beyond the dataset ",
                       dataset_dir.string(), " (", frames,
                       " frames); estimates of another dataset?"));
    metrics::WriteJointPredictions(predictions_path, estimates);
    return {core::SecondsSince(start), frames};
  }
};

}  // namespace

std::unique_ptr<Method> MakeIdentityMethod() {
  return std::make_unique<IdentityMethod>();
}

}  // namespace posebench::methods
