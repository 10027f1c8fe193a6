#include "methods/stereo_depthcmp.h"

#include <cmath>
#include <limits>

#include "core/error.h"
#include "core/log.h"
#include "core/strings.h"
#include "core/thread_pool.h"
#include "core/timing.h"
#include "forest/model_file.h"
#include "methods/internal/part_forest.h"
#include "methods/internal/stereo_model_file.h"
#include "methods/internal/stereo_pipeline.h"
#include "methods/stereo_grid.h"
#include "metrics/prediction_files.h"
#include "scenes/human_dataset.h"

namespace posebench::methods {
namespace {

using DepthParams = forest::DepthComparisonFeature::Params;
using DepthForest = forest::Forest<DepthParams>;
using GridParams = forest::AxisAlignedFeature::Params;
constexpr std::string_view kFormatName = "posebench.stereo_depthcmp";

class StereoDepthCmpMethod final : public Method {
 public:
  std::string_view name() const override { return "stereo_depthcmp"; }
  std::vector<std::string> tasks() const override { return {"human_joints", "human_orientation"}; }
  std::string_view summary() const override {
    return "stereo paper baseline: stereo_grid's two stages on Shotton's depth comparisons (pose "
           "stage fed by the grid feature's orientation forest)";
  }
  core::Json ResolveParams(const core::ConfigNode& params) const override {
    return StereoDepthCmpOptionsToJson(StereoDepthCmpOptionsFromConfig(params));
  }
  TrainSummary Train(const std::filesystem::path& dataset_dir, const core::Json& params,
                     const std::filesystem::path& model_path,
                     const InputFiles& inputs) const override;
  PredictSummary Predict(const std::filesystem::path& model_path,
                         const std::filesystem::path& dataset_dir,
                         const std::filesystem::path& predictions_path, std::string_view task,
                         const InputFiles& inputs) const override;
};

// The pipeline's settings with the depth comparisons' candidates (§4.2).
StereoGridOptions DepthStageOptions(const StereoDepthCmpOptions& options) {
  StereoGridOptions o = options.pipeline;
  o.candidate_features = options.depth_candidate_features;
  o.candidate_thresholds = options.depth_candidate_thresholds;
  return o;
}

TrainSummary StereoDepthCmpMethod::Train(const std::filesystem::path& dataset_dir,
                                         const core::Json& params,
                                         const std::filesystem::path& model_path,
                                         const InputFiles& inputs) const {
  RequireInputs(*this, inputs, true, model_path.string());
  const auto start = core::SteadyClock::now();
  const StereoDepthCmpOptions options =
      StereoDepthCmpOptionsFromJson(params, "stereo_depthcmp params");
  const StereoGridOptions& pipeline = options.pipeline;
  RequireStereoDataset(dataset_dir);
  const scenes::HumanDataset data = scenes::HumanDataset::Open(dataset_dir);
  const int64_t frames = data.frames();
  internal::RequireClustersFit(pipeline.num_clusters, frames, "stereo_depthcmp", dataset_dir);
  std::vector<int> frame_clusters;
  const OrientationClusters clusters =
      internal::TrainOrientationClusters(data, pipeline, &frame_clusters);
  const internal::GridSize grid{pipeline.grid_rows, pipeline.grid_cols};
  const internal::StereoTrainingSet set = internal::ReadStereoTrainingSet(
      data, frames, pipeline.pixels_per_image, std::span(&grid, 1), true);
  if (set.size() == 0)
    throw core::Error::BadInput(dataset_dir.string(), "no foreground pixels to train on");
  const double fx =
      data.Read(0, {.depth = false, .parts = false, .mask = false}).camera.intrinsics.fx;
  const auto max_offset_px_m = static_cast<float>(options.max_offset_m * fx);

  std::vector<int64_t> all(static_cast<size_t>(set.size()));
  std::vector<int32_t> labels(all.size());
  for (int64_t s = 0; s < set.size(); ++s) {
    all[static_cast<size_t>(s)] = s;
    labels[static_cast<size_t>(s)] =
        frame_clusters[static_cast<size_t>(set.frame[static_cast<size_t>(s)])];
  }
  const int k = pipeline.num_clusters;
  const internal::GridForest grid_orientation =
      internal::TrainOrientationForest(set, 0, all, frame_clusters, k, pipeline, nullptr);

  forest::DepthImageSamples samples;
  for (const core::Image<float>& image : set.depth_m) samples.depth_m.push_back(image.view());
  samples.pixels = set.pixels;
  const forest::DepthComparisonFeature::Options feature_options =
      internal::PartFeatureOptions(max_offset_px_m);
  const StereoGridOptions depth_stage = DepthStageOptions(options);
  forest::TrainSummary stage1;
  const DepthForest orientation = internal::TrainOrientationStage(
      forest::DepthComparisonFeature(samples, feature_options), labels, k,
      internal::StageOptions(depth_stage, pipeline.stage1_trees, pipeline.stage1_depth,
                             pipeline.seed),
      &stage1);
  std::vector<DepthForest> pose;
  int64_t stage2_nodes = 0;
  for (int c = 0; c < k; ++c) {
    const std::vector<int64_t> ids = internal::ClusterSamples(set, frame_clusters, c);
    if (ids.size() < 2) {
      pose.push_back(internal::EmptyPoseForest<DepthParams>(forest::DepthComparisonFeature::kTag));
      continue;
    }
    forest::DepthImageSamples cluster_samples;
    cluster_samples.depth_m = samples.depth_m;
    for (const int64_t s : ids)
      cluster_samples.pixels.push_back(set.pixels[static_cast<size_t>(s)]);
    forest::TrainSummary s;
    pose.push_back(internal::TrainPoseStage(
        forest::DepthComparisonFeature(cluster_samples, feature_options),
        internal::ClusterOffsets(set, ids), pipeline,
        internal::StageOptions(depth_stage, pipeline.stage2_trees, pipeline.stage2_depth,
                               internal::PoseSeed(pipeline, c)),
        &s));
    stage2_nodes += s.num_nodes;
  }
  core::LogInfo("stereo_depthcmp: orientation forest ", stage1.num_nodes, " nodes, ", k,
                " pose forests ", stage2_nodes, " nodes, on ", set.size(), " pixels of ", frames,
                " frames");

  internal::ModelBundle bundle;
  bundle.header = {{"format", kFormatName},
                   {"version", kStereoDepthCmpModelVersion},
                   {"options", StereoDepthCmpOptionsToJson(options)},
                   {"max_offset_px_m", max_offset_px_m},
                   {"clusters", OrientationClustersToJson(clusters)},
                   {"train_frames", frames},
                   {"train_pixels", set.size()}};
  bundle.forests.push_back(forest::ToRawModel(grid_orientation));
  bundle.forests.push_back(forest::ToRawModel(orientation));
  for (const DepthForest& f : pose) bundle.forests.push_back(forest::ToRawModel(f));
  internal::WriteModelBundle(model_path, bundle);

  TrainSummary summary;
  summary.elapsed_s = core::SecondsSince(start);
  summary.train_frames = frames;
  summary.details = {{"kmeans_modal_count", clusters.modal_count},
                     {"stage1_nodes", stage1.num_nodes},
                     {"stage2_nodes", stage2_nodes},
                     {"train_pixels", set.size()}};
  return summary;
}

// cluster_probabilities are the depth-comparison orientation forest's.
using FramePrediction = internal::StereoFramePrediction;

FramePrediction PredictFrame(const StereoDepthCmpModel& model, const internal::StereoForeground& fg,
                             bool joints) {
  const StereoGridOptions& pipeline = model.options.pipeline;
  const int k = model.clusters.num_clusters;
  const auto n = static_cast<int64_t>(fg.pixels.size());
  FramePrediction out;
  out.joints_m.setConstant(std::numeric_limits<double>::quiet_NaN());
  forest::DepthImageSamples samples;
  samples.depth_m.push_back(fg.depth_m.view());
  samples.pixels = fg.pixels;
  const forest::DepthComparisonFeature feature(samples,
                                               internal::PartFeatureOptions(model.max_offset_px_m));
  out.cluster_probabilities.assign(static_cast<size_t>(k), 0.0);
  if (n > 0 && !model.orientation.trees.empty()) {
    std::vector<float> histograms(static_cast<size_t>(n * k));
    forest::PredictAverage(model.orientation, feature, n, histograms);
    for (int64_t s = 0; s < n; ++s)
      for (int c = 0; c < k; ++c)
        out.cluster_probabilities[static_cast<size_t>(c)] +=
            histograms[static_cast<size_t>(s * k + c)];
    for (double& p : out.cluster_probabilities) p /= static_cast<double>(n);
  }
  out.cluster = internal::TopClusters(out.cluster_probabilities, 1).front();
  if (n == 0 || !joints) return out;
  std::vector<double> feed = out.cluster_probabilities;
  if (!model.options.own_orientation) {
    const internal::GridSize grid{pipeline.grid_rows, pipeline.grid_cols};
    const std::vector<float> rows =
        forest::ComputeGridFeatures(fg.points_m.view(), fg.mask.view(), fg.pixels, grid.rows,
                                    grid.cols, internal::kEmptyCellValue);
    feed = internal::ClusterProbabilities(model.grid_orientation, rows, n, grid.dims(), k);
  }
  internal::JointVotes votes;
  for (const int c : internal::TopClusters(feed, pipeline.top_clusters))
    internal::AddPoseVotes(model.pose[static_cast<size_t>(c)], feature, fg,
                           feed[static_cast<size_t>(c)], &votes);
  out.joints_m =
      internal::JointsFromVotes(votes, pipeline.vote_bandwidth_m, pipeline.vote_max_votes);
  return out;
}

std::vector<FramePrediction> PredictFrames(const StereoDepthCmpModel& model,
                                           const scenes::HumanDataset& data, bool joints) {
  const uint64_t seed = data.dataset().manifest().seed;
  std::vector<FramePrediction> out(static_cast<size_t>(data.frames()));
  core::ParallelFor(0, data.frames(), 1, [&](int64_t b, int64_t e) {
    for (int64_t f = b; f < e; ++f) {
      const scenes::HumanFrame frame = data.Read(f, {.depth = true, .parts = false, .mask = true});
      out[static_cast<size_t>(f)] = PredictFrame(
          model,
          internal::ExtractStereoForeground(frame, seed, model.options.pipeline.predict_pixels),
          joints);
    }
  });
  return out;
}

PredictSummary StereoDepthCmpMethod::Predict(const std::filesystem::path& model_path,
                                             const std::filesystem::path& dataset_dir,
                                             const std::filesystem::path& predictions_path,
                                             std::string_view task,
                                             const InputFiles& inputs) const {
  RequireTask(*this, task);
  RequireInputs(*this, inputs, false, predictions_path.string());
  if (task == "human_orientation")
    return PredictStereoDepthCmpOrientation(model_path, dataset_dir, predictions_path);
  const auto start = core::SteadyClock::now();
  const StereoDepthCmpModel model = LoadStereoDepthCmpModel(model_path);
  RequireStereoDataset(dataset_dir);
  const scenes::HumanDataset data = scenes::HumanDataset::Open(dataset_dir);
  internal::WriteJointFile(predictions_path, PredictFrames(model, data, true));
  return {core::SecondsSince(start), data.frames()};
}

}  // namespace

StereoDepthCmpModel LoadStereoDepthCmpModel(const std::filesystem::path& path) {
  const std::string where = path.string();
  const internal::ModelBundle bundle =
      internal::ReadModelBundle(path, kFormatName, "stereo_depthcmp", kStereoDepthCmpModelVersion);
  StereoDepthCmpModel model;
  try {
    model.options = StereoDepthCmpOptionsFromJson(bundle.header.at("options"),
                                                  core::StrCat(where, ": options"));
    model.max_offset_px_m = bundle.header.at("max_offset_px_m").get<float>();
    model.clusters = OrientationClustersFromJson(bundle.header.at("clusters"), where);
  } catch (const core::Json::exception& e) {
    throw core::Error::BadInput(where, core::StrCat("header: ", e.what()));
  }
  if (!std::isfinite(model.max_offset_px_m))
    throw core::Error::BadInput(where, "header: max_offset_px_m not finite");
  const int k = model.clusters.num_clusters;
  if (bundle.forests.size() != static_cast<size_t>(k) + 2)
    throw core::Error::BadInput(where, core::StrCat("holds ", bundle.forests.size(),
                                                    " forests, expected 2 + ", k, " clusters"));
  const auto dims = static_cast<uint32_t>(3 * model.options.pipeline.grid_rows *
                                          model.options.pipeline.grid_cols);
  model.grid_orientation = internal::OrientationForestFromRaw<GridParams>(
      bundle.forests[0], forest::AxisAlignedFeature::kTag, k,
      [dims](const GridParams& p) { return p.index < dims; },
      core::StrCat(where, ": grid orientation forest"));
  const auto finite = [](const DepthParams& p) {
    return std::isfinite(p.u_x) && std::isfinite(p.u_y) && std::isfinite(p.v_x) &&
           std::isfinite(p.v_y);
  };
  model.orientation = internal::OrientationForestFromRaw<DepthParams>(
      bundle.forests[1], forest::DepthComparisonFeature::kTag, k, finite,
      core::StrCat(where, ": orientation forest"));
  model.pose = internal::PoseForestsFromRaw<DepthParams>(
      std::span(bundle.forests).subspan(2), forest::DepthComparisonFeature::kTag, finite, where);
  return model;
}

PredictSummary PredictStereoDepthCmpOrientation(const std::filesystem::path& model_path,
                                                const std::filesystem::path& dataset_dir,
                                                const std::filesystem::path& predictions_path) {
  const auto start = core::SteadyClock::now();
  const StereoDepthCmpModel model = LoadStereoDepthCmpModel(model_path);
  RequireStereoDataset(dataset_dir);
  const scenes::HumanDataset data = scenes::HumanDataset::Open(dataset_dir);
  internal::WriteOrientationFile(predictions_path, model.clusters,
                                 PredictFrames(model, data, false));
  return {core::SecondsSince(start), data.frames()};
}

std::unique_ptr<Method> MakeStereoDepthCmpMethod() {
  return std::make_unique<StereoDepthCmpMethod>();
}

}  // namespace posebench::methods
