#include "methods/shotton_parts.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "bodymodels/skeleton.h"
#include "core/error.h"
#include "core/log.h"
#include "core/strings.h"
#include "core/thread_pool.h"
#include "forest/leaves.h"
#include "forest/model_file.h"
#include "forest/objectives.h"
#include "forest/train.h"
#include "methods/internal/human_frames.h"
#include "metrics/image_predictions.h"
#include "metrics/joint_metrics.h"
#include "metrics/prediction_files.h"
#include "scenes/human_dataset.h"

namespace posebench::methods {
namespace {

using Params = forest::DepthComparisonFeature::Params;
constexpr std::string_view kFormatName = "posebench.shotton_parts";
constexpr double kBackgroundDepthM = 1000.0;
constexpr double kDisconnectedDistanceM = 10.0;

double Seconds(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

forest::ForestTags ExpectedTags() {
  return {forest::DepthComparisonFeature::kTag, forest::ShannonObjective::kTag,
          forest::ClassHistogramLeaf::kTag};
}

forest::DepthComparisonFeature::Options FeatureOptions(float max_offset_px_m) {
  forest::DepthComparisonFeature::Options o;
  o.max_offset_px_m = max_offset_px_m;
  o.background_depth_m = static_cast<float>(kBackgroundDepthM);
  return o;
}

// P(c | x) for every foreground pixel of one frame (n x kNumParts, row-major).
std::vector<float> PartProbabilities(const forest::Forest<Params>& forest, float max_offset_px_m,
                                     const internal::Foreground& fg) {
  forest::DepthImageSamples samples;
  samples.depth_m.push_back(fg.depth_m.view());
  samples.pixels = fg.pixels;
  const forest::DepthComparisonFeature feature(samples, FeatureOptions(max_offset_px_m));
  std::vector<float> probabilities(fg.pixels.size() * kNumParts);
  forest::PredictAverage(forest, feature, static_cast<int64_t>(fg.pixels.size()), probabilities);
  return probabilities;
}

metrics::JointSet ToJointSet(const std::vector<Eigen::Vector3d>& joints) {
  metrics::JointSet set(static_cast<Eigen::Index>(joints.size()), 3);
  for (size_t j = 0; j < joints.size(); ++j) set.row(static_cast<Eigen::Index>(j)) = joints[j];
  return set;
}

struct ValidationFrame {
  std::vector<Eigen::Vector3d> points;
  std::vector<float> probabilities;
};

class ShottonPartsMethod final : public Method {
 public:
  std::string_view name() const override { return "shotton_parts"; }
  std::vector<std::string> tasks() const override {
    return {"human_joints", "human_parts", "human_correspondences"};
  }
  std::string_view summary() const override {
    return "Shotton et al. 2011: body-part forest (depth comparisons, Shannon, 31 parts) + "
           "weighted mean-shift joint proposals";
  }
  core::Json ResolveParams(const core::ConfigNode& params) const override {
    return ShottonPartsOptionsToJson(ShottonPartsOptionsFromConfig(params));
  }
  TrainSummary Train(const std::filesystem::path& dataset_dir, const core::Json& params,
                     const std::filesystem::path& model_path) const override;
  PredictSummary Predict(const std::filesystem::path& model_path,
                         const std::filesystem::path& dataset_dir,
                         const std::filesystem::path& predictions_path,
                         std::string_view task) const override;
};

// Foreground centroid (metres); false without foreground.
bool Centroid(const internal::Foreground& fg, Eigen::Vector3d* centroid) {
  if (fg.points_m.empty()) return false;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& p : fg.points_m) sum += p;
  *centroid = sum / static_cast<double>(fg.points_m.size());
  return true;
}

TrainSummary ShottonPartsMethod::Train(const std::filesystem::path& dataset_dir,
                                       const core::Json& params,
                                       const std::filesystem::path& model_path) const {
  const auto start = std::chrono::steady_clock::now();
  const core::ConfigNode node = core::ParseYamlConfig(params.dump(), "shotton_parts params");
  const ShottonPartsOptions options = ShottonPartsOptionsFromConfig(node);
  node.RejectUnknownKeys();
  const scenes::HumanDataset data = scenes::HumanDataset::Open(dataset_dir);
  const int64_t frames = data.frames();
  if (frames < 2)
    throw core::Error::BadInput(dataset_dir.string(),
                                "shotton_parts needs at least 2 frames (training + validation)");
  const int64_t num_validation = std::clamp<int64_t>(
      std::llround(static_cast<double>(frames) * options.validation_fraction), 1, frames - 1);
  const int64_t num_train = frames - num_validation;

  // Training pixels (Shotton 2011 §3.3: a few thousand per image, each labelled with its part).
  const double fx =
      data.Read(0, {.depth = false, .parts = false, .mask = false}).camera.intrinsics.fx;
  const auto max_offset_px_m = static_cast<float>(options.max_offset_m * fx);
  std::vector<core::Image<float>> images(static_cast<size_t>(num_train));
  std::vector<std::vector<forest::PixelSample>> frame_pixels(static_cast<size_t>(num_train));
  std::vector<std::vector<int32_t>> frame_labels(static_cast<size_t>(num_train));
  core::ParallelFor(0, num_train, 1, [&](int64_t b, int64_t e) {
    for (int64_t f = b; f < e; ++f) {
      const scenes::HumanFrame frame = data.Read(f, {.depth = true, .parts = true, .mask = true});
      core::Image<float> depth = internal::SegmentedDepth(frame);
      const auto i = static_cast<size_t>(f);
      for (const scenes::PixelCoord& p : data.SamplePixels(f, options.pixels_per_image)) {
        const uint8_t part = frame.parts(p.x, p.y);
        if (part >= kNumParts || depth(p.x, p.y) <= 0.0f) continue;
        frame_pixels[i].push_back(
            {static_cast<uint32_t>(f), static_cast<uint16_t>(p.x), static_cast<uint16_t>(p.y)});
        frame_labels[i].push_back(part);
      }
      images[i] = std::move(depth);
    }
  });
  // Mean joint offsets from the foreground centroid over the training frames, for the
  // missing-joint fallback (summed in frame order: identical for any thread count).
  std::vector<Eigen::Vector3d> frame_offsets(static_cast<size_t>(num_train * kNumJoints));
  std::vector<uint8_t> has_offsets(static_cast<size_t>(num_train), 0);
  core::ParallelFor(0, num_train, 1, [&](int64_t b, int64_t e) {
    for (int64_t f = b; f < e; ++f) {
      const scenes::HumanFrame frame = data.Read(f, {.depth = true, .parts = false, .mask = true});
      Eigen::Vector3d c;
      if (!Centroid(internal::ExtractForeground(frame), &c)) continue;
      for (int j = 0; j < kNumJoints; ++j)
        frame_offsets[static_cast<size_t>(f * kNumJoints + j)] =
            frame.joints_camera_m[static_cast<size_t>(j)] - c;
      has_offsets[static_cast<size_t>(f)] = 1;
    }
  });
  std::array<Eigen::Vector3d, kNumJoints> mean_offsets;
  mean_offsets.fill(Eigen::Vector3d::Zero());
  int64_t offset_frames = 0;
  for (int64_t f = 0; f < num_train; ++f) {
    if (!has_offsets[static_cast<size_t>(f)]) continue;
    ++offset_frames;
    for (int j = 0; j < kNumJoints; ++j)
      mean_offsets[static_cast<size_t>(j)] +=
          frame_offsets[static_cast<size_t>(f * kNumJoints + j)];
  }
  core::Json offsets_json = core::Json::array();
  for (Eigen::Vector3d& o : mean_offsets) {
    if (offset_frames > 0) o /= static_cast<double>(offset_frames);
    offsets_json.push_back({o.x(), o.y(), o.z()});
  }

  forest::DepthImageSamples samples;
  std::vector<int32_t> labels;
  for (int64_t f = 0; f < num_train; ++f) {
    const auto i = static_cast<size_t>(f);
    samples.depth_m.push_back(images[i].view());
    samples.pixels.insert(samples.pixels.end(), frame_pixels[i].begin(), frame_pixels[i].end());
    labels.insert(labels.end(), frame_labels[i].begin(), frame_labels[i].end());
  }
  if (samples.pixels.empty())
    throw core::Error::BadInput(dataset_dir.string(), "no labelled foreground pixels to train on");

  const forest::DepthComparisonFeature feature(samples, FeatureOptions(max_offset_px_m));
  const forest::ShannonObjective objective(labels, kNumParts);
  const forest::ClassHistogramLeaf leaf(labels, kNumParts);
  forest::TrainOptions train;
  train.num_trees = options.num_trees;
  train.max_depth = options.max_depth;
  train.candidate_features = options.candidate_features;
  train.candidate_thresholds = options.candidate_thresholds;
  train.min_samples_leaf = options.min_samples_leaf;
  train.seed = options.seed;
  forest::TrainSummary forest_summary;
  forest::Forest<Params> forest = forest::Train(
      feature, objective, leaf, static_cast<int64_t>(labels.size()), train, &forest_summary);
  core::LogInfo("shotton_parts: forest of ", options.num_trees, " tree(s), ",
                forest_summary.num_nodes, " nodes, on ", labels.size(), " pixels of ", num_train,
                " frames in ", forest_summary.elapsed_s, " s");
  images.clear();

  // Validation frames: part probabilities once, then the proposal grid (Shotton 2011 §4).
  std::vector<ValidationFrame> validation(static_cast<size_t>(num_validation));
  std::vector<metrics::JointSet> ground_truth(static_cast<size_t>(num_validation));
  metrics::VisibilityMask visible(num_validation, kNumJoints);
  core::ParallelFor(0, num_validation, 1, [&](int64_t b, int64_t e) {
    for (int64_t v = b; v < e; ++v) {
      const scenes::HumanFrame frame =
          data.Read(num_train + v, {.depth = true, .parts = false, .mask = true});
      const internal::Foreground fg = internal::ExtractForeground(frame);
      const auto i = static_cast<size_t>(v);
      validation[i].probabilities = PartProbabilities(forest, max_offset_px_m, fg);
      validation[i].points = fg.points_m;
      ground_truth[i] = ToJointSet(frame.joints_camera_m);
      for (int j = 0; j < kNumJoints; ++j)
        visible(v, j) = frame.joint_visible[static_cast<size_t>(j)] != 0;
    }
  });

  struct Candidate {
    ProposalParams params;
    std::vector<double> ap;  // Per joint.
  };
  std::vector<Candidate> candidates;
  for (double lambda : options.grid_probability_thresholds) {
    for (double bandwidth : options.grid_bandwidths_m) {
      const std::vector<ProposalParams> grid(kNumJoints, {lambda, bandwidth, 0.0});
      std::vector<std::vector<std::vector<Mode>>> modes(static_cast<size_t>(num_validation));
      core::ParallelFor(0, num_validation, 1, [&](int64_t b, int64_t e) {
        for (int64_t v = b; v < e; ++v) {
          const ValidationFrame& vf = validation[static_cast<size_t>(v)];
          modes[static_cast<size_t>(v)] =
              ProposeJoints(vf.points, vf.probabilities, grid, options.mean_shift);
        }
      });
      for (double push_back : options.grid_push_backs_m) {
        std::vector<metrics::JointProposal> proposals;
        for (int64_t v = 0; v < num_validation; ++v) {
          for (int j = 0; j < kNumJoints; ++j) {
            for (const Mode& m : modes[static_cast<size_t>(v)][static_cast<size_t>(j)])
              proposals.push_back({v, j, PushBack(m.position_m, push_back), m.confidence});
          }
        }
        candidates.push_back(
            {{lambda, bandwidth, push_back},
             metrics::AveragePrecisionPerJoint(ground_truth, visible, proposals, 0.1)});
      }
    }
  }
  // Per joint the candidate with the highest validation AP (ties: first in grid order); a joint
  // never visible in validation keeps Shotton's published values.
  std::array<ProposalParams, kNumJoints> chosen;
  core::Json proposal_json = core::Json::array();
  double ap_sum = 0.0;
  int ap_count = 0;
  for (int j = 0; j < kNumJoints; ++j) {
    double best = -1.0;
    for (const Candidate& c : candidates) {
      const double ap = c.ap[static_cast<size_t>(j)];
      if (std::isfinite(ap) && ap > best) {
        best = ap;
        chosen[static_cast<size_t>(j)] = c.params;
      }
    }
    if (best >= 0.0) {
      ap_sum += best;
      ++ap_count;
    }
    const ProposalParams& p = chosen[static_cast<size_t>(j)];
    proposal_json.push_back(
        {{"joint", std::string(bodymodels::JointName(j))},
         {"parts", JointParts()[static_cast<size_t>(j)]},
         {"probability_threshold", p.probability_threshold},
         {"bandwidth_m", p.bandwidth_m},
         {"push_back_m", p.push_back_m},
         {"validation_ap", best >= 0.0 ? core::Json(best) : core::Json(nullptr)}});
  }
  const double validation_map = ap_count > 0 ? ap_sum / ap_count : 0.0;
  core::LogInfo("shotton_parts: proposal grid of ", candidates.size(), " settings on ",
                num_validation, " validation frames, mAP@0.10 ", validation_map);

  forest.metadata = core::Json{
      {"format", kFormatName},
      {"version", kShottonPartsModelVersion},
      {"options", ShottonPartsOptionsToJson(options)},
      {"max_offset_px_m", max_offset_px_m},
      {"proposals", proposal_json},
      {"mean_offsets_m", offsets_json},
      {"train_frames", num_train},
      {"validation_frames", num_validation},
      {"train_pixels", labels.size()},
      {"validation_mAP@0.10",
       validation_map}}.dump();
  forest::SaveForest(model_path, forest);

  TrainSummary summary;
  summary.elapsed_s = Seconds(start);
  summary.train_frames = num_train;
  summary.validation_frames = num_validation;
  summary.details = {{"forest_nodes", forest_summary.num_nodes},
                     {"forest_leaves", forest_summary.num_leaves},
                     {"forest_depth", forest_summary.max_depth_reached},
                     {"forest_train_s", forest_summary.elapsed_s},
                     {"train_pixels", labels.size()},
                     {"validation_mAP@0.10", validation_map}};
  return summary;
}

PredictSummary ShottonPartsMethod::Predict(const std::filesystem::path& model_path,
                                           const std::filesystem::path& dataset_dir,
                                           const std::filesystem::path& predictions_path,
                                           std::string_view task) const {
  RequireTask(*this, task);
  const auto start = std::chrono::steady_clock::now();
  const ShottonPartsModel model = LoadShottonPartsModel(model_path);
  const scenes::HumanDataset data = scenes::HumanDataset::Open(dataset_dir);
  const int64_t frames = data.frames();
  const int width = data.width(), height = data.height();
  const auto frame_probabilities = [&](int64_t f, internal::Foreground* fg) {
    const scenes::HumanFrame frame = data.Read(f, {.depth = true, .parts = false, .mask = true});
    *fg = internal::ExtractForeground(frame);
    return PartProbabilities(model.forest, model.max_offset_px_m, *fg);
  };

  if (task == "human_parts" || task == "human_correspondences") {
    const bool parts = task == "human_parts";
    std::shared_ptr<const CanonicalBody> body;
    PartMedoids medoids;
    if (!parts) {
      body = CanonicalBody::ForDataset(dataset_dir);
      medoids = ComputePartMedoids(*body);
    }
    metrics::PredictionFolderWriter writer(
        predictions_path, parts ? metrics::kPartsFormat : metrics::kCorrespondencesFormat,
        parts ? metrics::kPartsFormatVersion : metrics::kCorrespondencesFormatVersion);
    core::ParallelFor(0, frames, 1, [&](int64_t b, int64_t e) {
      for (int64_t f = b; f < e; ++f) {
        internal::Foreground fg;
        const std::vector<float> probabilities = frame_probabilities(f, &fg);
        if (parts) {
          // The most probable part of every foreground pixel (ties: the lower part index).
          core::Image<uint8_t> labels(width, height, 1, metrics::kNoPartPredicted);
          for (size_t i = 0; i < fg.pixels.size(); ++i) {
            const float* p = probabilities.data() + i * kNumParts;
            labels(fg.pixels[i].x, fg.pixels[i].y) =
                static_cast<uint8_t>(std::max_element(p, p + kNumParts) - p);
          }
          writer.WriteParts(f, labels);
          continue;
        }
        metrics::CorrespondenceImage image;
        image.canonical_m =
            core::Image<float>(width, height, 3, std::numeric_limits<float>::quiet_NaN());
        image.vertex_index = core::Image<uint32_t>(width, height, 1, metrics::kNoVertexPredicted);
        for (size_t i = 0; i < fg.pixels.size(); ++i) {
          const uint32_t point = BestCorrespondencePoint(
              medoids, std::span<const float>(probabilities.data() + i * kNumParts, kNumParts));
          if (point == metrics::kNoCorrespondencePoint) continue;
          const int x = fg.pixels[i].x, y = fg.pixels[i].y;
          for (int c = 0; c < 3; ++c)
            image.canonical_m(x, y, c) = body->kernel().embedding_m[point][c];
          image.vertex_index(x, y) = body->kernel().point_vertices[point];
        }
        writer.WriteCorrespondences(f, image);
      }
    });
    writer.Commit();
    return {Seconds(start), frames};
  }

  std::vector<metrics::JointPredictionFrame> predicted(static_cast<size_t>(frames));
  core::ParallelFor(0, frames, 1, [&](int64_t b, int64_t e) {
    for (int64_t f = b; f < e; ++f) {
      internal::Foreground fg;
      const std::vector<float> probabilities = frame_probabilities(f, &fg);
      const auto modes =
          ProposeJoints(fg.points_m, probabilities, model.proposals, model.options.mean_shift);
      metrics::JointPredictionFrame& out = predicted[static_cast<size_t>(f)];
      out.joints =
          metrics::JointSet::Constant(kNumJoints, 3, std::numeric_limits<double>::quiet_NaN());
      for (int j = 0; j < kNumJoints; ++j) {
        const std::vector<Mode>& m = modes[static_cast<size_t>(j)];
        if (m.empty()) continue;  // No pixel passed the threshold: no proposal for the joint.
        out.joints.row(j) = m.front().position_m.transpose();
        for (const Mode& mode : m)
          out.proposals.push_back({f, j, mode.position_m, mode.confidence});
      }
      Eigen::Vector3d centroid;
      if (model.options.fill_missing_joints && Centroid(fg, &centroid)) {
        Eigen::MatrixXd joints = out.joints;
        FillMissingJoints(model.mean_offsets_m, centroid, joints);
        out.joints = joints;
      }
    }
  });
  std::map<int64_t, metrics::JointPredictionFrame> file;
  for (int64_t f = 0; f < frames; ++f) file[f] = std::move(predicted[static_cast<size_t>(f)]);
  metrics::WriteJointPredictions(predictions_path, file);
  return {Seconds(start), frames};
}

std::vector<double> SortedPositive(const core::ConfigNode& node, std::string_view key,
                                   const std::vector<double>& defaults, bool allow_zero) {
  std::vector<double> values = node.Get<std::vector<double>>(key, defaults);
  if (values.empty()) throw core::Error::BadInput(node.Where(key), "must not be empty");
  for (double v : values) {
    if (!std::isfinite(v) || v < 0.0 || (!allow_zero && v == 0.0))
      throw core::Error::BadInput(node.Where(key),
                                  allow_zero ? "values must be >= 0" : "values must be > 0");
  }
  return values;
}

}  // namespace

ShottonPartsOptions ShottonPartsOptionsFromConfig(const core::ConfigNode& node) {
  ShottonPartsOptions o;
  o.num_trees = node.GetInRange<int>("num_trees", o.num_trees, 1, 64);
  o.max_depth = node.GetInRange<int>("max_depth", o.max_depth, 1, 30);
  o.pixels_per_image = node.GetInRange<int>("pixels_per_image", o.pixels_per_image, 1, 1 << 20);
  o.candidate_features =
      node.GetInRange<int>("candidate_features", o.candidate_features, 1, 100000);
  o.candidate_thresholds =
      node.GetInRange<int>("candidate_thresholds", o.candidate_thresholds, 1, 10000);
  o.min_samples_leaf = node.GetInRange<int>("min_samples_leaf", o.min_samples_leaf, 1, 1 << 20);
  o.max_offset_m = node.GetInRange<double>("max_offset_m", o.max_offset_m, 1e-3, 10.0);
  o.validation_fraction =
      node.GetInRange<double>("validation_fraction", o.validation_fraction, 0.01, 0.9);
  o.seed = node.Get<uint64_t>("seed", o.seed);
  o.grid_probability_thresholds =
      SortedPositive(node, "grid.probability_thresholds", o.grid_probability_thresholds, true);
  o.grid_bandwidths_m = SortedPositive(node, "grid.bandwidths_m", o.grid_bandwidths_m, false);
  o.grid_push_backs_m = SortedPositive(node, "grid.push_backs_m", o.grid_push_backs_m, true);
  MeanShiftOptions& m = o.mean_shift;
  m.max_seeds = node.GetInRange<int>("mean_shift.max_seeds", m.max_seeds, 1, 10000);
  m.max_points = node.GetInRange<int>("mean_shift.max_points", m.max_points, 1, 1 << 24);
  m.max_iterations = node.GetInRange<int>("mean_shift.max_iterations", m.max_iterations, 1, 1000);
  m.tolerance = node.GetInRange<double>("mean_shift.tolerance", m.tolerance, 1e-9, 1.0);
  m.max_modes = node.GetInRange<int>("mean_shift.max_modes", m.max_modes, 1, 100);
  o.fill_missing_joints = node.Get<bool>("fill_missing_joints", o.fill_missing_joints);
  return o;
}

core::Json ShottonPartsOptionsToJson(const ShottonPartsOptions& o) {
  return {{"num_trees", o.num_trees},
          {"max_depth", o.max_depth},
          {"pixels_per_image", o.pixels_per_image},
          {"candidate_features", o.candidate_features},
          {"candidate_thresholds", o.candidate_thresholds},
          {"min_samples_leaf", o.min_samples_leaf},
          {"max_offset_m", o.max_offset_m},
          {"validation_fraction", o.validation_fraction},
          {"seed", o.seed},
          {"grid",
           {{"probability_thresholds", o.grid_probability_thresholds},
            {"bandwidths_m", o.grid_bandwidths_m},
            {"push_backs_m", o.grid_push_backs_m}}},
          {"mean_shift",
           {{"max_seeds", o.mean_shift.max_seeds},
            {"max_points", o.mean_shift.max_points},
            {"max_iterations", o.mean_shift.max_iterations},
            {"tolerance", o.mean_shift.tolerance},
            {"max_modes", o.mean_shift.max_modes}}},
          {"fill_missing_joints", o.fill_missing_joints}};
}

ShottonPartsModel LoadShottonPartsModel(const std::filesystem::path& path) {
  ShottonPartsModel model;
  model.forest = forest::LoadForest<Params>(path, ExpectedTags(), [](const Params& p) {
    return std::isfinite(p.u_x) && std::isfinite(p.u_y) && std::isfinite(p.v_x) &&
           std::isfinite(p.v_y);
  });
  const std::string where = path.string();
  if (model.forest.leaf_size != kNumParts)
    throw core::Error::BadInput(where, "leaves do not hold 31 part probabilities");
  const core::Json meta = core::ParseJson(model.forest.metadata, where);
  if (!meta.is_object() || meta.value("format", "") != kFormatName)
    throw core::Error::BadInput(where, "not a shotton_parts model (metadata format)");
  if (meta.value("version", 0) != kShottonPartsModelVersion)
    throw core::Error::BadInput(
        where, core::StrCat("shotton_parts model version ", meta.value("version", 0), ", expected ",
                            kShottonPartsModelVersion));
  try {
    const core::ConfigNode node = core::ParseYamlConfig(meta.at("options").dump(), where);
    model.options = ShottonPartsOptionsFromConfig(node);
    model.max_offset_px_m = meta.at("max_offset_px_m").get<float>();
    const core::Json& proposals = meta.at("proposals");
    if (!proposals.is_array() || proposals.size() != kNumJoints)
      throw core::Error::BadInput(where, "metadata: proposals must list 20 joints");
    for (int j = 0; j < kNumJoints; ++j) {
      const core::Json& p = proposals[static_cast<size_t>(j)];
      ProposalParams& q = model.proposals[static_cast<size_t>(j)];
      q.probability_threshold = p.at("probability_threshold").get<double>();
      q.bandwidth_m = p.at("bandwidth_m").get<double>();
      q.push_back_m = p.at("push_back_m").get<double>();
      if (!(q.bandwidth_m > 0.0) || !std::isfinite(q.push_back_m) ||
          !std::isfinite(q.probability_threshold))
        throw core::Error::BadInput(where, "metadata: proposal parameters out of range");
    }
    const core::Json& offsets = meta.at("mean_offsets_m");
    if (!offsets.is_array() || offsets.size() != kNumJoints)
      throw core::Error::BadInput(where, "metadata: mean_offsets_m must list 20 joints");
    for (int j = 0; j < kNumJoints; ++j) {
      const core::Json& row = offsets[static_cast<size_t>(j)];
      Eigen::Vector3d& o = model.mean_offsets_m[static_cast<size_t>(j)];
      o = {row.at(0).get<double>(), row.at(1).get<double>(), row.at(2).get<double>()};
      if (row.size() != 3 || !o.allFinite())
        throw core::Error::BadInput(where, "metadata: mean_offsets_m rows must be 3 numbers");
    }
  } catch (const core::Json::exception& e) {
    throw core::Error::BadInput(where, core::StrCat("metadata: ", e.what()));
  }
  return model;
}

void FillMissingJoints(const std::array<Eigen::Vector3d, kNumJoints>& mean_offsets_m,
                       const Eigen::Vector3d& centroid_m, Eigen::Ref<Eigen::MatrixXd> joints) {
  // The translation t minimising sum over found joints j of ||o_j + t - p_j||^2 is the mean of
  // p_j - o_j; without found joints the skeleton sits on the foreground centroid (as mean_pose).
  Eigen::Vector3d residual = Eigen::Vector3d::Zero();
  int found = 0;
  for (int j = 0; j < kNumJoints; ++j) {
    const Eigen::Vector3d p = joints.row(j).transpose();
    if (!p.allFinite()) continue;
    residual += p - mean_offsets_m[static_cast<size_t>(j)];
    ++found;
  }
  const Eigen::Vector3d t = found > 0 ? Eigen::Vector3d(residual / found) : centroid_m;
  for (int j = 0; j < kNumJoints; ++j) {
    if (joints.row(j).allFinite()) continue;
    joints.row(j) = (mean_offsets_m[static_cast<size_t>(j)] + t).transpose();
  }
}

PartMedoids ComputePartMedoids(const CanonicalBody& body) {
  const metrics::GeodesicTable& table = body.table();
  const auto n = static_cast<size_t>(table.num_points);
  // w[c][i]: vertices of part c whose discretisation point is i (an area weight).
  std::vector<std::vector<double>> w(kNumParts, std::vector<double>(n, 0.0));
  const std::vector<int32_t>& parts = body.vertex_parts();
  for (size_t v = 0; v < body.num_vertices(); ++v) {
    if (parts[v] < 0 || parts[v] >= kNumParts) continue;
    w[static_cast<size_t>(parts[v])][body.PointOfVertex(static_cast<uint32_t>(v))] += 1.0;
  }
  std::array<double, kNumParts> total{};
  for (int c = 0; c < kNumParts; ++c)
    for (double x : w[static_cast<size_t>(c)]) total[static_cast<size_t>(c)] += x;
  // Mean geodesic distance from point k to the surface of part c.
  const auto mean_distance = [&](size_t k, int c) {
    double sum = 0.0;
    const std::vector<double>& wc = w[static_cast<size_t>(c)];
    for (size_t i = 0; i < n; ++i)
      if (wc[i] > 0.0) {
        const double d = table.Distance_m(static_cast<uint32_t>(k), static_cast<uint32_t>(i));
        // Between disconnected components of the mesh (the capsule body's capsules) the geodesic
        // distance is infinite; count it as a large finite one so that means stay comparable.
        sum += wc[i] * (std::isfinite(d) ? d : kDisconnectedDistanceM);
      }
    return sum / total[static_cast<size_t>(c)];
  };
  PartMedoids medoids;
  for (int c = 0; c < kNumParts; ++c) {
    medoids.point[static_cast<size_t>(c)] = metrics::kNoCorrespondencePoint;
    if (total[static_cast<size_t>(c)] <= 0.0) continue;
    double best = std::numeric_limits<double>::max();
    for (size_t k = 0; k < n; ++k) {
      if (w[static_cast<size_t>(c)][k] <= 0.0) continue;
      const double d = mean_distance(k, c);
      if (d < best) {
        best = d;
        medoids.point[static_cast<size_t>(c)] = static_cast<uint32_t>(k);
      }
    }
  }
  for (int k = 0; k < kNumParts; ++k)
    for (int c = 0; c < kNumParts; ++c)
      medoids.mean_distance_m[static_cast<size_t>(k)][static_cast<size_t>(c)] =
          medoids.point[static_cast<size_t>(k)] == metrics::kNoCorrespondencePoint ||
                  total[static_cast<size_t>(c)] <= 0.0
              ? std::numeric_limits<double>::infinity()
              : mean_distance(medoids.point[static_cast<size_t>(k)], c);
  return medoids;
}

uint32_t BestCorrespondencePoint(const PartMedoids& medoids, std::span<const float> probabilities) {
  uint32_t best_point = metrics::kNoCorrespondencePoint;
  double best = std::numeric_limits<double>::max();
  for (int k = 0; k < kNumParts; ++k) {
    if (medoids.point[static_cast<size_t>(k)] == metrics::kNoCorrespondencePoint) continue;
    double expected = 0.0;
    for (int c = 0; c < kNumParts; ++c) {
      const double p = probabilities[static_cast<size_t>(c)];
      if (p > 0.0)
        expected += p * medoids.mean_distance_m[static_cast<size_t>(k)][static_cast<size_t>(c)];
    }
    if (expected < best) {
      best = expected;
      best_point = medoids.point[static_cast<size_t>(k)];
    }
  }
  return best_point;
}

std::unique_ptr<Method> MakeShottonPartsMethod() {
  return std::make_unique<ShottonPartsMethod>();
}

}  // namespace posebench::methods
