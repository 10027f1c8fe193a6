// The two-stage pipeline of the stereo paper ("Human Pose Estimation in Stereo Images", §3.3-3.5)
// on the grid feature (Eq. 1): the training pixels of a human_stereo dataset, the orientation
// forest (stage 1, class-reweighted Shannon gain of Eq. 3), the per-cluster pose forests (stage 2,
// Gaussian entropy of Eq. 4 with per-joint mean-shift leaves) and the prediction of one frame.
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "core/error.h"
#include "core/image.h"
#include "core/strings.h"
#include "forest/features.h"
#include "forest/forest.h"
#include "forest/leaves.h"
#include "forest/model_file.h"
#include "forest/objectives.h"
#include "forest/train.h"
#include "forest/train_options.h"
#include "methods/joint_proposals.h"
#include "methods/stereo_grid_options.h"
#include "methods/stereo_orientation.h"
#include "scenes/human_dataset.h"

namespace posebench::methods::internal {

using GridForest = forest::Forest<forest::AxisAlignedFeature::Params>;

// Offsets to every joint: kNumJoints x 3 floats per pixel (§3.4: psi_k = j_k - p_i, metres).
inline constexpr int kOffsetSize = 3 * kNumJoints;
// The grid cells' value when no foreground pixel falls in them (§3.1: "a very high value").
inline constexpr float kEmptyCellValue = 1000.0f;

struct GridSize {
  int rows = 5;
  int cols = 3;
  int dims() const { return 3 * rows * cols; }
};

// Stage-2 leaf (§3.4): per joint the main mode of mean shift (Gaussian kernel of
// bandwidth) over a reservoir of the leaf's offsets, and its weight, the number of the leaf's
// samples voting for it (reservoir points within one bandwidth, scaled to the leaf's count).
// With max_modes > 1 (Girshick et al. 2011's leaves) up to that many modes per joint, strongest
// first, each weighed by the reservoir points within one bandwidth that lie nearest to it; absent
// modes weigh 0. Layout per joint and mode: weight, dx, dy, dz.
class JointModesLeaf {
 public:
  static constexpr uint32_t kTag = 101;  // Not a forest-engine leaf: known to this pipeline only.
  JointModesLeaf(std::span<const float> offsets, double bandwidth_m, int reservoir,
                 int max_modes = 1)
      : offsets_(offsets),
        bandwidth_m_(bandwidth_m),
        reservoir_(reservoir),
        max_modes_(max_modes) {}
  int leaf_size() const { return 4 * kNumJoints * max_modes_; }
  void Fit(std::span<const uint32_t> samples, core::Rng& rng, float* out) const;

 private:
  std::span<const float> offsets_;
  double bandwidth_m_;
  int reservoir_;
  int max_modes_;
};

// Stage 2 with any feature over samples with `offsets` (samples x kOffsetSize): Eq. 4's Gaussian
// entropy with the joints independent (a diagonal covariance), JointModesLeaf leaves.
template <typename Feature>
forest::Forest<typename Feature::Params> TrainPoseStage(const Feature& feature,
                                                        std::span<const float> offsets,
                                                        const StereoGridOptions& options,
                                                        const forest::TrainOptions& train,
                                                        forest::TrainSummary* summary) {
  const forest::GaussianEntropyObjective objective(
      offsets, kOffsetSize, {forest::Covariance::kDiagonal, {}, 1e-6, false});
  const JointModesLeaf leaf(offsets, options.leaf_bandwidth_m, options.leaf_reservoir);
  return forest::Train(feature, objective, leaf, static_cast<int64_t>(offsets.size() / kOffsetSize),
                       train, summary);
}
// A forest without trees, the tags and leaf size of a pose forest: a cluster without pixels.
template <typename Params>
forest::Forest<Params> EmptyPoseForest(uint32_t feature_tag) {
  forest::Forest<Params> empty;
  empty.tags = {feature_tag, forest::GaussianEntropyObjective::kTag, JointModesLeaf::kTag};
  empty.leaf_size = 4 * kNumJoints;
  return empty;
}

// A stored orientation forest (feature `feature_tag`, Eq. 3 objective, histograms of
// `num_clusters`) and the stored pose forests (one per cluster) of a model bundle; bad input
// naming `where` when a tag, leaf size or split parameter (`valid`) is wrong.
template <typename Params>
forest::Forest<Params> OrientationForestFromRaw(const forest::RawModel& raw, uint32_t feature_tag,
                                                int num_clusters,
                                                const std::function<bool(const Params&)>& valid,
                                                const std::string& where) {
  forest::Forest<Params> f = forest::FromRawModel<Params>(
      raw,
      {feature_tag, forest::ReweightedShannonObjective::kTag, forest::ClassHistogramLeaf::kTag},
      valid, where);
  if (f.leaf_size != num_clusters)
    throw core::Error::BadInput(where, "leaves do not hold one value a cluster");
  return f;
}
template <typename Params>
std::vector<forest::Forest<Params>> PoseForestsFromRaw(
    std::span<const forest::RawModel> raw, uint32_t feature_tag,
    const std::function<bool(const Params&)>& valid, const std::string& where) {
  std::vector<forest::Forest<Params>> forests;
  for (size_t c = 0; c < raw.size(); ++c) {
    const std::string source = core::StrCat(where, ": pose forest ", c);
    forests.push_back(forest::FromRawModel<Params>(
        raw[c], {feature_tag, forest::GaussianEntropyObjective::kTag, JointModesLeaf::kTag}, valid,
        source));
    if (forests.back().leaf_size != 4 * kNumJoints)
      throw core::Error::BadInput(source, "leaves do not hold 20 joint modes");
  }
  return forests;
}

// A frame's foreground as the grid feature reads it: mask && valid SGBM depth, each pixel's
// camera-frame point (metres; the paper's x, y, z, back-projected so that the feature does not
// depend on the distance), and the deterministic subset of up to `count` pixels (the dataset's
// pixel sampler on that foreground).
struct StereoForeground {
  core::Image<float> points_m;  // 3 channels.
  core::Image<uint8_t> mask;
  core::Image<float> depth_m;  // SGBM depth on the foreground, 0 elsewhere (depth comparisons).
  std::vector<forest::PixelSample> pixels;  // image = 0
};
StereoForeground ExtractStereoForeground(const scenes::HumanFrame& frame, uint64_t dataset_seed,
                                         int count);

// Training pixels of frames [0, num_frames): grid features for each of `grids` (row-major,
// samples x dims), offsets to the joints and each sample's frame; with `keep_depth` also each
// frame's foreground depth and the samples as pixels of those images (depth comparisons).
// Identical for any thread count.
struct StereoTrainingSet {
  std::vector<std::vector<float>> features;  // One per grid size.
  std::vector<float> offsets;                // samples x kOffsetSize.
  std::vector<int32_t> frame;
  std::vector<core::Image<float>> depth_m;  // Per frame, with keep_depth.
  std::vector<forest::PixelSample> pixels;  // Per sample (image = frame), with keep_depth.
  int64_t size() const { return static_cast<int64_t>(frame.size()); }
};
StereoTrainingSet ReadStereoTrainingSet(const scenes::HumanDataset& data, int64_t num_frames,
                                        int pixels_per_image, std::span<const GridSize> grids,
                                        bool keep_depth = false);

// A bad-input Error naming num_clusters when it exceeds the training frames of `dataset_dir`.
void RequireClustersFit(int num_clusters, int64_t frames, std::string_view method,
                        const std::filesystem::path& dataset_dir);

// The orientation clusters of frames [0, num_frames) of `data` (§3.3) and each frame's cluster.
OrientationClusters TrainOrientationClusters(const scenes::HumanDataset& data,
                                             const StereoGridOptions& options,
                                             std::vector<int>* frame_clusters);

// Forest settings of one stage: `trees` of depth `depth`, each on a bootstrap of the pixels
// (§3.4), candidates and leaf size from `options`.
forest::TrainOptions StageOptions(const StereoGridOptions& options, int trees, int depth,
                                  uint64_t seed);
// The samples of `set` whose frame is in `cluster`.
std::vector<int64_t> ClusterSamples(const StereoTrainingSet& set,
                                    std::span<const int> frame_clusters, int cluster);

// The offsets of the samples `ids` of `set`, ids.size() x kOffsetSize.
std::vector<float> ClusterOffsets(const StereoTrainingSet& set, std::span<const int64_t> ids);
// The seed of `cluster`'s pose forest.
uint64_t PoseSeed(const StereoGridOptions& options, int cluster);

// Stage 1 with any feature over samples labelled `labels` (their frames' clusters): Eq. 3's
// class-reweighted Shannon gain, weights from these labels' counts, class-histogram leaves.
template <typename Feature>
forest::Forest<typename Feature::Params> TrainOrientationStage(const Feature& feature,
                                                               std::span<const int32_t> labels,
                                                               int num_clusters,
                                                               const forest::TrainOptions& train,
                                                               forest::TrainSummary* summary) {
  const forest::ReweightedShannonObjective objective(labels, num_clusters);
  const forest::ClassHistogramLeaf leaf(labels, num_clusters);
  return forest::Train(feature, objective, leaf, static_cast<int64_t>(labels.size()), train,
                       summary);
}

// Stage 1 on the samples `ids` of `set` (grid `grid_index`), labelled with their frame's cluster.
GridForest TrainOrientationForest(const StereoTrainingSet& set, int grid_index,
                                  std::span<const int64_t> ids, std::span<const int> frame_clusters,
                                  int num_clusters, const StereoGridOptions& options,
                                  forest::TrainSummary* summary);
// Stage 2 for `cluster` on the samples of its frames; a forest without trees when none.
GridForest TrainPoseForest(const StereoTrainingSet& set, int grid_index,
                           std::span<const int> frame_clusters, int cluster,
                           const StereoGridOptions& options, forest::TrainSummary* summary);

// P(cluster) averaged over the pixels and trees (§3.5) from row-major features (n x dims).
std::vector<double> ClusterProbabilities(const GridForest& forest, std::span<const float> features,
                                         int64_t n, int dims, int num_clusters);

// Per joint, the votes of the pixels (§3.5) and their weights.
struct JointVotes {
  std::array<std::vector<Eigen::Vector3d>, kNumJoints> points_m;
  std::array<std::vector<double>, kNumJoints> weights;
};
// The `top` most probable clusters, most probable first (ties: the lower index).
std::vector<int> TopClusters(std::span<const double> probabilities, int top);
// Adds the votes of every pixel of `fg` through a pose forest (`feature` built over fg.pixels):
// per tree, joint and leaf mode (JointModesLeaf's layout, the mode count read from the leaf
// size), the pixel's point plus the mode, weighted by the mode's weight times
// `cluster_probability`. With `max_offset_m` (one per joint), a mode longer than its joint's
// limit casts no vote (Girshick et al. 2011's vote length threshold lambda_j).
template <typename Params, typename Feature>
void AddPoseVotes(const forest::Forest<Params>& forest, const Feature& feature,
                  const StereoForeground& fg, double cluster_probability, JointVotes* votes,
                  std::span<const double> max_offset_m = {}) {
  const auto n = static_cast<int64_t>(fg.pixels.size());
  const auto trees = static_cast<int64_t>(forest.trees.size());
  if (n == 0 || trees == 0 || !(cluster_probability > 0.0)) return;
  const int modes = forest.leaf_size / (4 * kNumJoints);
  const auto size = static_cast<size_t>(forest.leaf_size);
  std::vector<float> leaves(static_cast<size_t>(n * trees) * size);
  forest::PredictPooled(forest, feature, n, leaves);
  for (int64_t s = 0; s < n; ++s) {
    const forest::PixelSample& px = fg.pixels[static_cast<size_t>(s)];
    const Eigen::Vector3d point(fg.points_m(px.x, px.y, 0), fg.points_m(px.x, px.y, 1),
                                fg.points_m(px.x, px.y, 2));
    for (int64_t t = 0; t < trees; ++t) {
      const float* leaf = leaves.data() + static_cast<size_t>(s * trees + t) * size;
      for (int j = 0; j < kNumJoints; ++j)
        for (int k = 0; k < modes; ++k) {
          const float* m = leaf + 4 * (j * modes + k);
          if (!(m[0] > 0.0f)) continue;
          const Eigen::Vector3d offset(m[1], m[2], m[3]);
          if (!max_offset_m.empty() && offset.norm() > max_offset_m[static_cast<size_t>(j)])
            continue;
          votes->points_m[static_cast<size_t>(j)].push_back(point + offset);
          votes->weights[static_cast<size_t>(j)].push_back(cluster_probability * m[0]);
        }
    }
  }
}
// Per joint the main mode of weighted mean shift over its votes; NaN rows without votes. A joint
// with more than max_votes votes keeps the max_votes of highest weight (ties: the earlier), in
// their order: the cost of mean shift grows with the votes, and the lightest ones (weak modes of
// unlikely clusters) hardly move the main mode.
Eigen::Matrix<double, kNumJoints, 3, Eigen::RowMajor> JointsFromVotes(const JointVotes& votes,
                                                                      double bandwidth_m,
                                                                      int max_votes);

// One frame's prediction (§3.5).
struct StereoFramePrediction {
  std::vector<double> cluster_probabilities;
  int cluster = 0;
  Eigen::Matrix<double, kNumJoints, 3, Eigen::RowMajor> joints_m;  // NaN rows: not predicted.
};
// Every frame's joints as a joint prediction file (docs/formats.md), frame f at index f.
void WriteJointFile(const std::filesystem::path& path,
                    std::span<const StereoFramePrediction> frames);
// Every frame's cluster, its direction under `clusters` and the probabilities as an orientation
// file (stereo_orientation.h).
void WriteOrientationFile(const std::filesystem::path& path, const OrientationClusters& clusters,
                          std::span<const StereoFramePrediction> frames);

struct StereoGridModelView {
  const StereoGridOptions* options;
  GridSize grid;
  const OrientationClusters* clusters;
  const GridForest* orientation;
  std::span<const GridForest> pose;  // One per cluster.
};
// Without `joints`, stage 1 only (joints_m stays NaN).
StereoFramePrediction PredictStereoFrame(const StereoGridModelView& model,
                                         const StereoForeground& fg, bool joints = true);

}  // namespace posebench::methods::internal
