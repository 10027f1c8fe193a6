#include "methods/stereo_grid.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/error.h"
#include "core/log.h"
#include "core/strings.h"
#include "core/thread_pool.h"
#include "core/timing.h"
#include "forest/leaves.h"
#include "forest/model_file.h"
#include "forest/objectives.h"
#include "methods/internal/stereo_model_file.h"
#include "methods/internal/stereo_pipeline.h"
#include "metrics/prediction_files.h"
#include "scenes/human_dataset.h"

namespace posebench::methods {
namespace {

using internal::GridForest;
using internal::GridSize;
using Params = forest::AxisAlignedFeature::Params;
constexpr std::string_view kFormatName = "posebench.stereo_grid";

class StereoGridMethod final : public Method {
 public:
  std::string_view name() const override { return "stereo_grid"; }
  std::vector<std::string> tasks() const override { return {"human_joints", "human_orientation"}; }
  std::string_view summary() const override {
    return "Lallemand et al. stereo: grid feature, orientation-cluster forest (reweighted Shannon) "
           "then per-cluster offset forests (Gaussian entropy), per-joint mean shift";
  }
  core::Json ResolveParams(const core::ConfigNode& params) const override {
    return StereoGridOptionsToJson(StereoGridOptionsFromConfig(params));
  }
  TrainSummary Train(const std::filesystem::path& dataset_dir, const core::Json& params,
                     const std::filesystem::path& model_path,
                     const InputFiles& inputs) const override;
  PredictSummary Predict(const std::filesystem::path& model_path,
                         const std::filesystem::path& dataset_dir,
                         const std::filesystem::path& predictions_path, std::string_view task,
                         const InputFiles& inputs) const override;
};

// The grid sizes tried: the given one, or every odd rows, cols in [3, grid_search_max] (§4.2).
std::vector<GridSize> CandidateGrids(const StereoGridOptions& options) {
  if (options.grid_search_max == 0) return {{options.grid_rows, options.grid_cols}};
  std::vector<GridSize> grids;
  for (int rows = 3; rows <= options.grid_search_max; rows += 2)
    for (int cols = 3; cols <= options.grid_search_max; cols += 2) grids.push_back({rows, cols});
  return grids;
}

// Orientation accuracy on the validation frames of a stage-1 forest trained on the others, per
// candidate grid; returns the index of the most accurate (ties: the earlier, fewer cells first).
int SelectGrid(const internal::StereoTrainingSet& set, std::span<const GridSize> grids,
               std::span<const int> frame_clusters, int64_t num_train,
               const StereoGridOptions& options, core::Json* table) {
  std::vector<int64_t> train_ids;
  for (int64_t s = 0; s < set.size(); ++s)
    if (set.frame[static_cast<size_t>(s)] < num_train) train_ids.push_back(s);
  const int k = options.num_clusters;
  int best = 0;
  double best_accuracy = -1.0;
  for (size_t g = 0; g < grids.size(); ++g) {
    const GridForest forest = internal::TrainOrientationForest(set, static_cast<int>(g), train_ids,
                                                               frame_clusters, k, options, nullptr);
    const int dims = grids[g].dims();
    int64_t correct = 0, frames = 0;
    for (int64_t s = 0; s < set.size();) {
      const int32_t f = set.frame[static_cast<size_t>(s)];
      int64_t e = s;
      while (e < set.size() && set.frame[static_cast<size_t>(e)] == f) ++e;
      if (f >= num_train) {
        const std::span<const float> rows(set.features[g].data() + s * dims,
                                          static_cast<size_t>((e - s) * dims));
        const std::vector<double> p = internal::ClusterProbabilities(forest, rows, e - s, dims, k);
        const auto predicted = std::max_element(p.begin(), p.end()) - p.begin();
        correct += predicted == frame_clusters[static_cast<size_t>(f)];
        ++frames;
      }
      s = e;
    }
    const double accuracy = frames > 0 ? static_cast<double>(correct) / frames : 0.0;
    table->push_back({{"grid_rows", grids[g].rows},
                      {"grid_cols", grids[g].cols},
                      {"validation_orientation_acc", accuracy}});
    if (accuracy > best_accuracy) {
      best_accuracy = accuracy;
      best = static_cast<int>(g);
    }
  }
  return best;
}

TrainSummary StereoGridMethod::Train(const std::filesystem::path& dataset_dir,
                                     const core::Json& params,
                                     const std::filesystem::path& model_path,
                                     const InputFiles& inputs) const {
  RequireInputs(*this, inputs, true, model_path.string());
  const auto start = core::SteadyClock::now();
  const StereoGridOptions options = StereoGridOptionsFromJson(params, "stereo_grid params");
  RequireStereoDataset(dataset_dir);
  const scenes::HumanDataset data = scenes::HumanDataset::Open(dataset_dir);
  const int64_t frames = data.frames();
  internal::RequireClustersFit(options.num_clusters, frames, "stereo_grid", dataset_dir);

  // §3.3: orientation clusters of the training poses.
  std::vector<int> frame_clusters;
  const OrientationClusters clusters =
      internal::TrainOrientationClusters(data, options, &frame_clusters);
  core::LogInfo("stereo_grid: ", clusters.num_clusters,
                " orientation clusters, partition reached by ", clusters.modal_count, " of ",
                clusters.restarts, " k-means runs");

  const std::vector<GridSize> grids = CandidateGrids(options);
  const internal::StereoTrainingSet set =
      internal::ReadStereoTrainingSet(data, frames, options.pixels_per_image, grids);
  if (set.size() == 0)
    throw core::Error::BadInput(dataset_dir.string(), "no foreground pixels to train on");
  int chosen = 0;
  core::Json selection = core::Json::array();
  int64_t validation_frames = 0;
  if (grids.size() > 1) {
    validation_frames = std::clamp<int64_t>(
        std::llround(static_cast<double>(frames) * options.validation_fraction), 1, frames - 1);
    chosen =
        SelectGrid(set, grids, frame_clusters, frames - validation_frames, options, &selection);
    core::LogInfo("stereo_grid: grid ", grids[static_cast<size_t>(chosen)].rows, "x",
                  grids[static_cast<size_t>(chosen)].cols, " chosen on ", validation_frames,
                  " validation frames");
  }
  const GridSize grid = grids[static_cast<size_t>(chosen)];

  std::vector<int64_t> all(static_cast<size_t>(set.size()));
  for (int64_t s = 0; s < set.size(); ++s) all[static_cast<size_t>(s)] = s;
  forest::TrainSummary stage1;
  const GridForest orientation = internal::TrainOrientationForest(
      set, chosen, all, frame_clusters, options.num_clusters, options, &stage1);
  std::vector<GridForest> pose;
  int64_t stage2_nodes = 0;
  double stage2_s = 0.0;
  for (int c = 0; c < options.num_clusters; ++c) {
    forest::TrainSummary s;
    pose.push_back(internal::TrainPoseForest(set, chosen, frame_clusters, c, options, &s));
    stage2_nodes += s.num_nodes;
    stage2_s += s.elapsed_s;
  }
  core::LogInfo("stereo_grid: orientation forest ", stage1.num_nodes, " nodes, ",
                options.num_clusters, " pose forests ", stage2_nodes, " nodes, on ", set.size(),
                " pixels of ", frames, " frames");

  internal::ModelBundle bundle;
  bundle.header = {{"format", kFormatName},
                   {"version", kStereoGridModelVersion},
                   {"options", StereoGridOptionsToJson(options)},
                   {"grid", {{"rows", grid.rows}, {"cols", grid.cols}}},
                   {"grid_selection", selection},
                   {"clusters", OrientationClustersToJson(clusters)},
                   {"train_frames", frames},
                   {"train_pixels", set.size()}};
  bundle.forests.push_back(forest::ToRawModel(orientation));
  for (const GridForest& f : pose) bundle.forests.push_back(forest::ToRawModel(f));
  internal::WriteModelBundle(model_path, bundle);

  TrainSummary summary;
  summary.elapsed_s = core::SecondsSince(start);
  summary.train_frames = frames;
  summary.validation_frames = validation_frames;
  summary.details = {
      {"grid_rows", grid.rows},           {"grid_cols", grid.cols},
      {"grid_selection", selection},      {"kmeans_modal_count", clusters.modal_count},
      {"stage1_nodes", stage1.num_nodes}, {"stage1_train_s", stage1.elapsed_s},
      {"stage2_nodes", stage2_nodes},     {"stage2_train_s", stage2_s},
      {"train_pixels", set.size()}};
  return summary;
}

internal::StereoGridModelView ViewOf(const StereoGridModel& model) {
  return {&model.options,
          {model.grid_rows, model.grid_cols},
          &model.clusters,
          &model.orientation,
          model.pose};
}

// Every frame's prediction, in parallel over frames.
std::vector<internal::StereoFramePrediction> PredictFrames(const StereoGridModel& model,
                                                           const scenes::HumanDataset& data,
                                                           bool joints) {
  const internal::StereoGridModelView view = ViewOf(model);
  const uint64_t seed = data.dataset().manifest().seed;
  std::vector<internal::StereoFramePrediction> out(static_cast<size_t>(data.frames()));
  core::ParallelFor(0, data.frames(), 1, [&](int64_t b, int64_t e) {
    for (int64_t f = b; f < e; ++f) {
      const scenes::HumanFrame frame = data.Read(f, {.depth = true, .parts = false, .mask = true});
      out[static_cast<size_t>(f)] = internal::PredictStereoFrame(
          view, internal::ExtractStereoForeground(frame, seed, model.options.predict_pixels),
          joints);
    }
  });
  return out;
}

PredictSummary StereoGridMethod::Predict(const std::filesystem::path& model_path,
                                         const std::filesystem::path& dataset_dir,
                                         const std::filesystem::path& predictions_path,
                                         std::string_view task, const InputFiles& inputs) const {
  RequireTask(*this, task);
  RequireInputs(*this, inputs, false, predictions_path.string());
  if (task == "human_orientation")
    return PredictStereoGridOrientation(model_path, dataset_dir, predictions_path);
  const auto start = core::SteadyClock::now();
  const StereoGridModel model = LoadStereoGridModel(model_path);
  RequireStereoDataset(dataset_dir);
  const scenes::HumanDataset data = scenes::HumanDataset::Open(dataset_dir);
  internal::WriteJointFile(predictions_path, PredictFrames(model, data, true));
  return {core::SecondsSince(start), data.frames()};
}

}  // namespace

void RequireStereoDataset(const std::filesystem::path& dataset_dir) {
  const scenes::HumanDataset data = scenes::HumanDataset::Open(dataset_dir);
  const std::map<std::string, std::string>& files = data.dataset().manifest().files;
  for (const std::string_view file : {"disparity.exr", "mask.png"}) {
    const std::string relative = scenes::HumanFramePath(0, file);
    if (data.frames() > 0 && !files.contains(relative))
      throw core::Error::BadInput(
          (dataset_dir / relative).string(),
          core::StrCat("not in the dataset: the stereo methods need a human_stereo dataset with "
                       "SGBM disparity and stereo masks (this one is ",
                       data.dataset().kind(), ")"));
  }
}

StereoGridModel LoadStereoGridModel(const std::filesystem::path& path) {
  const std::string where = path.string();
  const internal::ModelBundle bundle =
      internal::ReadModelBundle(path, kFormatName, "stereo_grid", kStereoGridModelVersion);
  StereoGridModel model;
  try {
    model.options =
        StereoGridOptionsFromJson(bundle.header.at("options"), core::StrCat(where, ": options"));
    model.grid_rows = bundle.header.at("grid").at("rows").get<int>();
    model.grid_cols = bundle.header.at("grid").at("cols").get<int>();
    model.clusters = OrientationClustersFromJson(bundle.header.at("clusters"), where);
  } catch (const core::Json::exception& e) {
    throw core::Error::BadInput(where, core::StrCat("header: ", e.what()));
  }
  if (model.grid_rows < 1 || model.grid_cols < 1 || model.grid_rows > 31 || model.grid_cols > 31)
    throw core::Error::BadInput(where, "header: grid out of range");
  const int k = model.clusters.num_clusters;
  if (bundle.forests.size() != static_cast<size_t>(k) + 1)
    throw core::Error::BadInput(where, core::StrCat("holds ", bundle.forests.size(),
                                                    " forests, expected 1 + ", k, " clusters"));
  const auto dims = static_cast<uint32_t>(3 * model.grid_rows * model.grid_cols);
  const auto valid = [dims](const Params& p) { return p.index < dims; };
  model.orientation = internal::OrientationForestFromRaw<Params>(
      bundle.forests[0], forest::AxisAlignedFeature::kTag, k, valid,
      core::StrCat(where, ": orientation forest"));
  model.pose = internal::PoseForestsFromRaw<Params>(std::span(bundle.forests).subspan(1),
                                                    forest::AxisAlignedFeature::kTag, valid, where);
  return model;
}

PredictSummary PredictStereoGridOrientation(const std::filesystem::path& model_path,
                                            const std::filesystem::path& dataset_dir,
                                            const std::filesystem::path& predictions_path) {
  const auto start = core::SteadyClock::now();
  const StereoGridModel model = LoadStereoGridModel(model_path);
  RequireStereoDataset(dataset_dir);
  const scenes::HumanDataset data = scenes::HumanDataset::Open(dataset_dir);
  internal::WriteOrientationFile(predictions_path, model.clusters,
                                 PredictFrames(model, data, false));
  return {core::SecondsSince(start), data.frames()};
}

StereoGridFrame PredictStereoGridFrame(const StereoGridModel& model,
                                       const scenes::HumanFrame& frame, uint64_t dataset_seed,
                                       bool joints) {
  internal::StereoFramePrediction p = internal::PredictStereoFrame(
      ViewOf(model),
      internal::ExtractStereoForeground(frame, dataset_seed, model.options.predict_pixels), joints);
  return {std::move(p.cluster_probabilities), p.cluster, p.joints_m};
}

std::unique_ptr<Method> MakeStereoGridMethod() {
  return std::make_unique<StereoGridMethod>();
}

}  // namespace posebench::methods
