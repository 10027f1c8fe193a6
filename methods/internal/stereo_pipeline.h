// The two-stage pipeline of the stereo paper ("Human Pose Estimation in Stereo Images", §3.3-3.5)
// on the grid feature (Eq. 1): the training pixels of a human_stereo dataset, the orientation
// forest (stage 1, class-reweighted Shannon gain of Eq. 3), the per-cluster pose forests (stage 2,
// Gaussian entropy of Eq. 4 with per-joint mean-shift leaves) and the prediction of one frame.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "core/image.h"
#include "forest/features.h"
#include "forest/forest.h"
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
// Layout per joint: weight, dx, dy, dz.
class JointModesLeaf {
 public:
  static constexpr uint32_t kTag = 101;  // Not a forest-engine leaf: known to this pipeline only.
  JointModesLeaf(std::span<const float> offsets, double bandwidth_m, int reservoir)
      : offsets_(offsets), bandwidth_m_(bandwidth_m), reservoir_(reservoir) {}
  int leaf_size() const { return 4 * kNumJoints; }
  void Fit(std::span<const uint32_t> samples, core::Rng& rng, float* out) const;

 private:
  std::span<const float> offsets_;
  double bandwidth_m_;
  int reservoir_;
};

// A frame's foreground as the grid feature reads it: mask && valid SGBM depth, each pixel's
// camera-frame point (metres; the paper's x, y, z, back-projected so that the feature does not
// depend on the distance), and the deterministic subset of up to `count` pixels (the dataset's
// pixel sampler on that foreground).
struct StereoForeground {
  core::Image<float> points_m;  // 3 channels.
  core::Image<uint8_t> mask;
  std::vector<forest::PixelSample> pixels;  // image = 0
};
StereoForeground ExtractStereoForeground(const scenes::HumanFrame& frame, uint64_t dataset_seed,
                                         int count);

// Training pixels of frames [0, num_frames): grid features for each of `grids` (row-major,
// samples x dims), offsets to the joints and each sample's frame. Identical for any thread count.
struct StereoTrainingSet {
  std::vector<std::vector<float>> features;  // One per grid size.
  std::vector<float> offsets;                // samples x kOffsetSize.
  std::vector<int32_t> frame;
  int64_t size() const { return static_cast<int64_t>(frame.size()); }
};
StereoTrainingSet ReadStereoTrainingSet(const scenes::HumanDataset& data, int64_t num_frames,
                                        int pixels_per_image, std::span<const GridSize> grids);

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

// One frame's prediction (§3.5).
struct StereoFramePrediction {
  std::vector<double> cluster_probabilities;
  int cluster = 0;
  Eigen::Matrix<double, kNumJoints, 3, Eigen::RowMajor> joints_m;  // NaN rows: not predicted.
};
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
