#include "methods/girshick_offsets.h"

#include <cmath>
#include <limits>

#include "core/error.h"
#include "core/json_params.h"
#include "core/log.h"
#include "core/strings.h"
#include "core/thread_pool.h"
#include "core/timing.h"
#include "forest/model_file.h"
#include "forest/objectives.h"
#include "forest/train.h"
#include "methods/internal/part_forest.h"
#include "methods/internal/parts_training_set.h"
#include "methods/internal/stereo_model_file.h"
#include "methods/internal/stereo_pipeline.h"
#include "methods/shotton_parts.h"
#include "scenes/human_dataset.h"

namespace posebench::methods {
namespace {

using Params = forest::DepthComparisonFeature::Params;
using OffsetForest = forest::Forest<Params>;
constexpr std::string_view kFormatName = "posebench.girshick_offsets";

// The one list of keys, defaults and ranges, for either source.
template <typename Node>
GirshickOffsetsOptions ReadOptions(const Node& node) {
  GirshickOffsetsOptions o;
  o.num_trees = node.template GetInRange<int>("num_trees", o.num_trees, 1, 64);
  o.max_depth = node.template GetInRange<int>("max_depth", o.max_depth, 1, 30);
  o.pixels_per_image =
      node.template GetInRange<int>("pixels_per_image", o.pixels_per_image, 1, 1 << 20);
  o.candidate_features =
      node.template GetInRange<int>("candidate_features", o.candidate_features, 1, 100000);
  o.candidate_thresholds =
      node.template GetInRange<int>("candidate_thresholds", o.candidate_thresholds, 1, 10000);
  o.min_samples_leaf =
      node.template GetInRange<int>("min_samples_leaf", o.min_samples_leaf, 1, 1 << 20);
  o.max_offset_m = node.template GetInRange<double>("max_offset_m", o.max_offset_m, 1e-3, 10.0);
  o.gaussian_entropy = node.template Get<bool>("gaussian_entropy", o.gaussian_entropy);
  o.leaf_modes = node.template GetInRange<int>("leaf_modes", o.leaf_modes, 1, 2);
  o.leaf_reservoir = node.template GetInRange<int>("leaf_reservoir", o.leaf_reservoir, 1, 100000);
  o.leaf_bandwidth_m =
      node.template GetInRange<double>("leaf_bandwidth_m", o.leaf_bandwidth_m, 1e-4, 10.0);
  o.predict_pixels = node.template GetInRange<int>("predict_pixels", o.predict_pixels, 1, 1 << 20);
  o.vote_max_offset_m =
      node.template GetInRange<double>("vote_max_offset_m", o.vote_max_offset_m, 1e-3, 100.0);
  o.vote_max_offsets_m =
      node.template Get<std::vector<double>>("vote_max_offsets_m", o.vote_max_offsets_m);
  if (!o.vote_max_offsets_m.empty() && o.vote_max_offsets_m.size() != kNumJoints)
    throw core::Error::BadInput(node.Where("vote_max_offsets_m"),
                                "must list 20 values (one per joint) or none");
  for (const double v : o.vote_max_offsets_m)
    if (!std::isfinite(v) || v < 1e-3 || v > 100.0)
      throw core::Error::BadInput(node.Where("vote_max_offsets_m"),
                                  "values must be in [0.001, 100]");
  o.vote_bandwidth_m =
      node.template GetInRange<double>("vote_bandwidth_m", o.vote_bandwidth_m, 1e-4, 10.0);
  o.vote_max_votes = node.template GetInRange<int>("vote_max_votes", o.vote_max_votes, 1, 1 << 24);
  o.fill_missing_joints = node.template Get<bool>("fill_missing_joints", o.fill_missing_joints);
  o.seed = node.template Get<uint64_t>("seed", o.seed);
  return o;
}

class GirshickOffsetsMethod final : public Method {
 public:
  std::string_view name() const override { return "girshick_offsets"; }
  std::vector<std::string> tasks() const override { return {"human_joints"}; }
  std::string_view summary() const override {
    return "Girshick et al. 2011: one regression forest (depth comparisons) voting offsets to "
           "every joint, two mean-shift modes per leaf, weighted mean shift per joint";
  }
  core::Json ResolveParams(const core::ConfigNode& params) const override {
    return GirshickOffsetsOptionsToJson(GirshickOffsetsOptionsFromConfig(params));
  }
  TrainSummary Train(const std::filesystem::path& dataset_dir, const core::Json& params,
                     const std::filesystem::path& model_path,
                     const InputFiles& inputs) const override;
  PredictSummary Predict(const std::filesystem::path& model_path,
                         const std::filesystem::path& dataset_dir,
                         const std::filesystem::path& predictions_path, std::string_view task,
                         const InputFiles& inputs) const override;
};

forest::ForestTags OffsetForestTags(const GirshickOffsetsOptions& options) {
  return {forest::DepthComparisonFeature::kTag,
          options.gaussian_entropy ? forest::GaussianEntropyObjective::kTag
                                   : forest::VarianceObjective::kTag,
          internal::JointModesLeaf::kTag};
}

OffsetForest TrainOffsetForest(const internal::StereoTrainingSet& set,
                               const GirshickOffsetsOptions& options, float max_offset_px_m,
                               forest::TrainSummary* summary) {
  forest::DepthImageSamples samples;
  for (const core::Image<float>& image : set.depth_m) samples.depth_m.push_back(image.view());
  samples.pixels = set.pixels;
  const forest::DepthComparisonFeature feature(samples,
                                               internal::PartFeatureOptions(max_offset_px_m));
  forest::TrainOptions train;
  train.num_trees = options.num_trees;
  train.max_depth = options.max_depth;
  train.candidate_features = options.candidate_features;
  train.candidate_thresholds = options.candidate_thresholds;
  train.min_samples_leaf = options.min_samples_leaf;
  train.seed = options.seed;
  const internal::JointModesLeaf leaf(set.offsets, options.leaf_bandwidth_m, options.leaf_reservoir,
                                      options.leaf_modes);
  if (options.gaussian_entropy)
    return forest::Train(
        feature,
        forest::GaussianEntropyObjective(set.offsets, internal::kOffsetSize,
                                         {forest::Covariance::kDiagonal, {}, 1e-6, false}),
        leaf, set.size(), train, summary);
  return forest::Train(feature, forest::VarianceObjective(set.offsets, internal::kOffsetSize), leaf,
                       set.size(), train, summary);
}

// Per frame, each joint minus the centroid of the frame's sampled pixels (the mean of their
// offsets); averaged over frames by MeanJointOffsets.
internal::JointOffsets MeanOffsetsFromCentroid(const internal::StereoTrainingSet& set,
                                               int64_t frames) {
  std::vector<std::optional<internal::JointOffsets>> per_frame(static_cast<size_t>(frames));
  std::vector<int64_t> counts(static_cast<size_t>(frames), 0);
  for (int64_t s = 0; s < set.size(); ++s) {
    const auto f = static_cast<size_t>(set.frame[static_cast<size_t>(s)]);
    if (!per_frame[f]) per_frame[f].emplace().fill(Eigen::Vector3d::Zero());
    ++counts[f];
    const float* o = set.offsets.data() + static_cast<size_t>(s) * internal::kOffsetSize;
    for (int j = 0; j < kNumJoints; ++j)
      (*per_frame[f])[static_cast<size_t>(j)] +=
          Eigen::Vector3d(o[3 * j], o[3 * j + 1], o[3 * j + 2]);
  }
  for (size_t f = 0; f < per_frame.size(); ++f)
    if (per_frame[f])
      for (Eigen::Vector3d& o : *per_frame[f]) o /= static_cast<double>(counts[f]);
  return internal::MeanJointOffsets(per_frame);
}

core::Json OffsetsToJson(const internal::JointOffsets& offsets_m) {
  core::Json json = core::Json::array();
  for (const Eigen::Vector3d& o : offsets_m) json.push_back({o.x(), o.y(), o.z()});
  return json;
}

TrainSummary GirshickOffsetsMethod::Train(const std::filesystem::path& dataset_dir,
                                          const core::Json& params,
                                          const std::filesystem::path& model_path,
                                          const InputFiles& inputs) const {
  RequireInputs(*this, inputs, true, model_path.string());
  const auto start = core::SteadyClock::now();
  const GirshickOffsetsOptions options =
      GirshickOffsetsOptionsFromJson(params, "girshick_offsets params");
  const scenes::HumanDataset data = scenes::HumanDataset::Open(dataset_dir);
  const int64_t frames = data.frames();
  // The sensor's depth and mask: rendered for human_depth, SGBM depth and the stereo mask for
  // human_stereo (HumanFrame::depth_m, ::mask).
  const internal::StereoTrainingSet set =
      internal::ReadStereoTrainingSet(data, frames, options.pixels_per_image, {}, true);
  if (set.size() == 0)
    throw core::Error::BadInput(dataset_dir.string(), "no foreground pixels to train on");
  const double fx =
      data.Read(0, {.depth = false, .parts = false, .mask = false}).camera.intrinsics.fx;
  const auto max_offset_px_m = static_cast<float>(options.max_offset_m * fx);

  forest::TrainSummary forest_summary;
  const OffsetForest forest = TrainOffsetForest(set, options, max_offset_px_m, &forest_summary);
  core::LogInfo("girshick_offsets: forest of ", options.num_trees, " tree(s), ",
                forest_summary.num_nodes, " nodes, on ", set.size(), " pixels of ", frames,
                " frames in ", forest_summary.elapsed_s, " s");

  internal::ModelBundle bundle;
  bundle.header = {{"format", kFormatName},
                   {"version", kGirshickOffsetsModelVersion},
                   {"options", GirshickOffsetsOptionsToJson(options)},
                   {"max_offset_px_m", max_offset_px_m},
                   {"mean_offsets_m", OffsetsToJson(MeanOffsetsFromCentroid(set, frames))},
                   {"train_frames", frames},
                   {"train_pixels", set.size()}};
  bundle.forests.push_back(forest::ToRawModel(forest));
  internal::WriteModelBundle(model_path, bundle);

  TrainSummary summary;
  summary.elapsed_s = core::SecondsSince(start);
  summary.train_frames = frames;
  summary.details = {{"forest_nodes", forest_summary.num_nodes},
                     {"forest_leaves", forest_summary.num_leaves},
                     {"forest_depth", forest_summary.max_depth_reached},
                     {"forest_train_s", forest_summary.elapsed_s},
                     {"train_pixels", set.size()}};
  return summary;
}

// One frame's joints: the votes of its sampled foreground pixels, per joint the main mode of
// weighted mean shift; joints without votes NaN unless filled.
Eigen::Matrix<double, kNumJoints, 3, Eigen::RowMajor> PredictFrame(
    const GirshickOffsetsModel& model, const std::array<double, kNumJoints>& limits,
    const internal::StereoForeground& fg) {
  forest::DepthImageSamples samples;
  samples.depth_m.push_back(fg.depth_m.view());
  samples.pixels = fg.pixels;
  const forest::DepthComparisonFeature feature(samples,
                                               internal::PartFeatureOptions(model.max_offset_px_m));
  internal::JointVotes votes;
  internal::AddPoseVotes(model.forest, feature, fg, 1.0, &votes, limits);
  Eigen::Matrix<double, kNumJoints, 3, Eigen::RowMajor> joints = internal::JointsFromVotes(
      votes, model.options.vote_bandwidth_m, model.options.vote_max_votes);
  if (!model.options.fill_missing_joints || fg.pixels.empty()) return joints;
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (const forest::PixelSample& px : fg.pixels)
    for (int c = 0; c < 3; ++c) centroid[c] += fg.points_m(px.x, px.y, c);
  centroid /= static_cast<double>(fg.pixels.size());
  Eigen::MatrixXd filled = joints;
  FillMissingJoints(model.mean_offsets_m, centroid, filled);
  joints = filled;
  return joints;
}

PredictSummary GirshickOffsetsMethod::Predict(const std::filesystem::path& model_path,
                                              const std::filesystem::path& dataset_dir,
                                              const std::filesystem::path& predictions_path,
                                              std::string_view task,
                                              const InputFiles& inputs) const {
  RequireTask(*this, task);
  RequireInputs(*this, inputs, false, predictions_path.string());
  const auto start = core::SteadyClock::now();
  const GirshickOffsetsModel model = LoadGirshickOffsetsModel(model_path);
  const scenes::HumanDataset data = scenes::HumanDataset::Open(dataset_dir);
  const uint64_t seed = data.dataset().manifest().seed;
  const std::array<double, kNumJoints> limits = model.options.VoteLimits();
  std::vector<internal::StereoFramePrediction> out(static_cast<size_t>(data.frames()));
  core::ParallelFor(0, data.frames(), 1, [&](int64_t b, int64_t e) {
    for (int64_t f = b; f < e; ++f) {
      const scenes::HumanFrame frame = data.Read(f, {.depth = true, .parts = false, .mask = true});
      out[static_cast<size_t>(f)].joints_m = PredictFrame(
          model, limits,
          internal::ExtractStereoForeground(frame, seed, model.options.predict_pixels));
    }
  });
  internal::WriteJointFile(predictions_path, out);
  return {core::SecondsSince(start), data.frames()};
}

}  // namespace

std::array<double, kNumJoints> GirshickOffsetsOptions::VoteLimits() const {
  std::array<double, kNumJoints> limits;
  for (int j = 0; j < kNumJoints; ++j)
    limits[static_cast<size_t>(j)] =
        vote_max_offsets_m.empty() ? vote_max_offset_m : vote_max_offsets_m[static_cast<size_t>(j)];
  return limits;
}

GirshickOffsetsOptions GirshickOffsetsOptionsFromConfig(const core::ConfigNode& node) {
  return ReadOptions(node);
}

GirshickOffsetsOptions GirshickOffsetsOptionsFromJson(const core::Json& params,
                                                      std::string_view source_name) {
  const core::JsonParams reader(params, source_name);
  GirshickOffsetsOptions options = ReadOptions(reader);
  reader.RejectUnknownKeys();
  return options;
}

core::Json GirshickOffsetsOptionsToJson(const GirshickOffsetsOptions& o) {
  return {{"num_trees", o.num_trees},
          {"max_depth", o.max_depth},
          {"pixels_per_image", o.pixels_per_image},
          {"candidate_features", o.candidate_features},
          {"candidate_thresholds", o.candidate_thresholds},
          {"min_samples_leaf", o.min_samples_leaf},
          {"max_offset_m", o.max_offset_m},
          {"gaussian_entropy", o.gaussian_entropy},
          {"leaf_modes", o.leaf_modes},
          {"leaf_reservoir", o.leaf_reservoir},
          {"leaf_bandwidth_m", o.leaf_bandwidth_m},
          {"predict_pixels", o.predict_pixels},
          {"vote_max_offset_m", o.vote_max_offset_m},
          {"vote_max_offsets_m", o.vote_max_offsets_m},
          {"vote_bandwidth_m", o.vote_bandwidth_m},
          {"vote_max_votes", o.vote_max_votes},
          {"fill_missing_joints", o.fill_missing_joints},
          {"seed", o.seed}};
}

GirshickOffsetsModel LoadGirshickOffsetsModel(const std::filesystem::path& path) {
  const std::string where = path.string();
  const internal::ModelBundle bundle = internal::ReadModelBundle(
      path, kFormatName, "girshick_offsets", kGirshickOffsetsModelVersion);
  GirshickOffsetsModel model;
  try {
    model.options = GirshickOffsetsOptionsFromJson(bundle.header.at("options"),
                                                   core::StrCat(where, ": options"));
    model.max_offset_px_m = bundle.header.at("max_offset_px_m").get<float>();
    const core::Json& offsets = bundle.header.at("mean_offsets_m");
    if (!offsets.is_array() || offsets.size() != kNumJoints)
      throw core::Error::BadInput(where, "header: mean_offsets_m must list 20 joints");
    for (int j = 0; j < kNumJoints; ++j) {
      const core::Json& row = offsets[static_cast<size_t>(j)];
      if (!row.is_array() || row.size() != 3)
        throw core::Error::BadInput(where, "header: mean_offsets_m rows must be 3 numbers");
      Eigen::Vector3d& o = model.mean_offsets_m[static_cast<size_t>(j)];
      o = {row.at(0).get<double>(), row.at(1).get<double>(), row.at(2).get<double>()};
      if (!o.allFinite()) throw core::Error::BadInput(where, "header: mean_offsets_m not finite");
    }
  } catch (const core::Json::exception& e) {
    throw core::Error::BadInput(where, core::StrCat("header: ", e.what()));
  }
  if (!std::isfinite(model.max_offset_px_m) || !(model.max_offset_px_m > 0.0f))
    throw core::Error::BadInput(where, "header: max_offset_px_m out of range");
  if (bundle.forests.size() != 1)
    throw core::Error::BadInput(
        where, core::StrCat("holds ", bundle.forests.size(), " forests, expected 1"));
  model.forest = forest::FromRawModel<Params>(
      bundle.forests[0], OffsetForestTags(model.options),
      [](const Params& p) {
        return std::isfinite(p.u_x) && std::isfinite(p.u_y) && std::isfinite(p.v_x) &&
               std::isfinite(p.v_y);
      },
      core::StrCat(where, ": forest"));
  if (model.forest.leaf_size != 4 * kNumJoints * model.options.leaf_modes)
    throw core::Error::BadInput(where,
                                core::StrCat("forest leaves do not hold ", model.options.leaf_modes,
                                             " mode(s) of 20 joints"));
  return model;
}

std::unique_ptr<Method> MakeGirshickOffsetsMethod() {
  return std::make_unique<GirshickOffsetsMethod>();
}

}  // namespace posebench::methods
