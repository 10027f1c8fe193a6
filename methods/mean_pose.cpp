#include "methods/mean_pose.h"

#include <limits>

#include "core/error.h"
#include "core/file.h"
#include "core/json.h"
#include "core/strings.h"
#include "core/thread_pool.h"
#include "core/timing.h"
#include "methods/internal/human_frames.h"
#include "metrics/prediction_files.h"
#include "scenes/human_dataset.h"

namespace posebench::methods {
namespace {

constexpr std::string_view kFormatName = "posebench.mean_pose";
constexpr int kJoints = 20;

// Centroid of the foreground points; false when the frame has no foreground.
bool Centroid(const scenes::HumanFrame& frame, Eigen::Vector3d* centroid) {
  return internal::ForegroundCentroid(internal::ExtractForeground(frame), centroid);
}

class MeanPoseMethod final : public Method {
 public:
  std::string_view name() const override { return "mean_pose"; }
  std::vector<std::string> tasks() const override { return {"human_joints"}; }
  std::string_view summary() const override {
    return "Baseline: the training set's mean joint offsets from the foreground centroid";
  }
  core::Json ResolveParams(const core::ConfigNode& /*params*/) const override {
    return core::Json::object();
  }

  TrainSummary Train(const std::filesystem::path& dataset_dir, const core::Json& /*params*/,
                     const std::filesystem::path& model_path,
                     const InputFiles& inputs) const override {
    RequireInputs(*this, inputs, true, model_path.string());
    const auto start = core::SteadyClock::now();
    const MeanJointOffsets mean = TrainMeanJointOffsets(dataset_dir);
    const int64_t count = mean.frames;
    core::Json rows = core::Json::array();
    for (const Eigen::Vector3d& v : mean.offsets_m) rows.push_back({v.x(), v.y(), v.z()});
    core::WriteJsonFile(model_path, {{"format", kFormatName},
                                     {"version", kMeanPoseModelVersion},
                                     {"offsets_m", rows},
                                     {"train_frames", count}});
    TrainSummary summary;
    summary.elapsed_s = core::SecondsSince(start);
    summary.train_frames = count;
    return summary;
  }

  PredictSummary Predict(const std::filesystem::path& model_path,
                         const std::filesystem::path& dataset_dir,
                         const std::filesystem::path& predictions_path, std::string_view task,
                         const InputFiles& inputs) const override {
    RequireTask(*this, task);
    RequireInputs(*this, inputs, false, predictions_path.string());
    const auto start = core::SteadyClock::now();
    const std::array<Eigen::Vector3d, kJoints> offsets = LoadMeanPoseModel(model_path);
    const scenes::HumanDataset data = scenes::HumanDataset::Open(dataset_dir);
    const int64_t frames = data.frames();
    std::vector<metrics::JointPredictionFrame> predicted(static_cast<size_t>(frames));
    core::ParallelFor(0, frames, 1, [&](int64_t b, int64_t e) {
      for (int64_t f = b; f < e; ++f) {
        const scenes::HumanFrame frame =
            data.Read(f, {.depth = true, .parts = false, .mask = true});
        metrics::JointSet& joints = predicted[static_cast<size_t>(f)].joints;
        joints = metrics::JointSet::Constant(kJoints, 3, std::numeric_limits<double>::quiet_NaN());
        Eigen::Vector3d c;
        if (!Centroid(frame, &c)) continue;  // Nothing seen: nothing predicted.
        for (int j = 0; j < kJoints; ++j)
          joints.row(j) = (c + offsets[static_cast<size_t>(j)]).transpose();
      }
    });
    std::map<int64_t, metrics::JointPredictionFrame> file;
    for (int64_t f = 0; f < frames; ++f) file[f] = std::move(predicted[static_cast<size_t>(f)]);
    metrics::WriteJointPredictions(predictions_path, file);
    return {core::SecondsSince(start), frames};
  }
};

}  // namespace

MeanJointOffsets TrainMeanJointOffsets(const std::filesystem::path& dataset_dir) {
  const scenes::HumanDataset data = scenes::HumanDataset::Open(dataset_dir);
  const int64_t frames = data.frames();
  std::vector<std::array<Eigen::Vector3d, kJoints>> offsets(static_cast<size_t>(frames));
  std::vector<uint8_t> used(static_cast<size_t>(frames), 0);
  core::ParallelFor(0, frames, 1, [&](int64_t b, int64_t e) {
    for (int64_t f = b; f < e; ++f) {
      const scenes::HumanFrame frame = data.Read(f, {.depth = true, .parts = false, .mask = true});
      Eigen::Vector3d c;
      if (!Centroid(frame, &c)) continue;
      for (int j = 0; j < kJoints; ++j)
        offsets[static_cast<size_t>(f)][static_cast<size_t>(j)] =
            frame.joints_camera_m[static_cast<size_t>(j)] - c;
      used[static_cast<size_t>(f)] = 1;
    }
  });
  // Summed in frame order, so the model is identical for any thread count.
  std::array<Eigen::Vector3d, kJoints> mean;
  mean.fill(Eigen::Vector3d::Zero());
  int64_t count = 0;
  for (int64_t f = 0; f < frames; ++f) {
    if (!used[static_cast<size_t>(f)]) continue;
    ++count;
    for (int j = 0; j < kJoints; ++j)
      mean[static_cast<size_t>(j)] += offsets[static_cast<size_t>(f)][static_cast<size_t>(j)];
  }
  if (count == 0)
    throw core::Error::BadInput(dataset_dir.string(), "no frame has a foreground to train on");
  MeanJointOffsets result;
  result.frames = count;
  for (int j = 0; j < kJoints; ++j)
    result.offsets_m[static_cast<size_t>(j)] =
        mean[static_cast<size_t>(j)] / static_cast<double>(count);
  return result;
}

std::array<Eigen::Vector3d, 20> LoadMeanPoseModel(const std::filesystem::path& path) {
  const std::string where = path.string();
  const std::string text = core::ReadFileToString(path);
  // A forest model (another method's, e.g. shotton_parts) is binary: say so instead of a JSON
  // parse error at line 1.
  if (text.starts_with("PBFOREST"))
    throw core::Error::BadInput(
        where, "is a posebench forest model (e.g. shotton_parts), not a mean_pose model");
  const core::Json model = core::ParseJson(text, where);
  if (!model.is_object() || model.value("format", "") != kFormatName)
    throw core::Error::BadInput(where, "not a mean_pose model (format)");
  if (model.value("version", 0) != kMeanPoseModelVersion)
    throw core::Error::BadInput(
        where, core::StrCat("mean_pose model version ", model.value("version", 0), ", expected ",
                            kMeanPoseModelVersion));
  const core::Json rows = model.value("offsets_m", core::Json());
  if (!rows.is_array() || rows.size() != kJoints)
    throw core::Error::BadInput(where, "offsets_m must list 20 joints");
  std::array<Eigen::Vector3d, kJoints> offsets;
  int j = 0;
  for (const core::Json& row : rows) {
    if (!row.is_array() || row.size() != 3 || !row[0].is_number() || !row[1].is_number() ||
        !row[2].is_number())
      throw core::Error::BadInput(where, core::StrCat("offsets_m[", j, "] must be [x, y, z]"));
    offsets[static_cast<size_t>(j++)] = {row[0].get<double>(), row[1].get<double>(),
                                         row[2].get<double>()};
  }
  return offsets;
}

std::unique_ptr<Method> MakeMeanPoseMethod() {
  return std::make_unique<MeanPoseMethod>();
}

}  // namespace posebench::methods
