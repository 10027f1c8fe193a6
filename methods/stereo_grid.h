// The `stereo_grid` method ("Human Pose Estimation in Stereo Images", Lallemand et al.): on the
// SGBM depth and stereo foreground mask of a human_stereo dataset, the grid feature (Eq. 1) of a
// random subset of foreground pixels feeds an orientation forest over k-means pose clusters
// (§3.3, class-reweighted gain of Eq. 3); the three most probable clusters' pose forests (§3.4,
// Gaussian entropy of Eq. 4, per-joint mean-shift leaves) vote offsets to all joints, and per-joint
// mean shift gives the pose (§3.5). docs/methods_stereo.md describes parameters and files.
// Model file: a model bundle (the orientation forest, one pose forest per cluster, and a JSON
// header with the format name, version, parameters, chosen grid and the clusters).
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <vector>

#include <Eigen/Core>

#include "forest/features.h"
#include "forest/forest.h"
#include "methods/method.h"
#include "methods/stereo_grid_options.h"
#include "methods/stereo_orientation.h"
#include "scenes/human_dataset.h"

namespace posebench::methods {

inline constexpr int kStereoGridModelVersion = 1;

// A loaded model.
struct StereoGridModel {
  StereoGridOptions options;
  // The grid the forests were trained on (grid_rows x grid_cols, or chosen on validation).
  int grid_rows = 0, grid_cols = 0;
  OrientationClusters clusters;
  forest::Forest<forest::AxisAlignedFeature::Params> orientation;
  // One per cluster (without trees when the cluster had no pixels).
  std::vector<forest::Forest<forest::AxisAlignedFeature::Params>> pose;
};
// Bad input naming the file for another method's model, another version or a damaged file.
StereoGridModel LoadStereoGridModel(const std::filesystem::path& path);

// Bad input naming the file unless `dataset_dir` is a human_stereo dataset with SGBM disparity and
// stereo masks (checked on its first frame's files in the manifest).
void RequireStereoDataset(const std::filesystem::path& dataset_dir);

// Predicts the orientation of every frame of `dataset_dir` and writes the orientation JSON lines
// (stereo_orientation.h) to `predictions_path`: the most probable cluster, its direction and
// every cluster's probability averaged over the pixels and trees.
PredictSummary PredictStereoGridOrientation(const std::filesystem::path& model_path,
                                            const std::filesystem::path& dataset_dir,
                                            const std::filesystem::path& predictions_path);

// One frame through the whole prediction pipeline (§3.5), as Predict runs it per frame: the
// foreground and its `predict_pixels` sampled pixels (keyed by the dataset's seed and the frame),
// the grid feature, P(cluster) from the orientation forest and, with `joints`, the top clusters'
// pose votes and the per-joint mean shift. `frame` needs depth and mask. For benchmarks and tools.
struct StereoGridFrame {
  std::vector<double> cluster_probabilities;
  int cluster = 0;                                         // The most probable.
  Eigen::Matrix<double, 20, 3, Eigen::RowMajor> joints_m;  // NaN rows: not predicted.
};
StereoGridFrame PredictStereoGridFrame(const StereoGridModel& model,
                                       const scenes::HumanFrame& frame, uint64_t dataset_seed,
                                       bool joints = true);

std::unique_ptr<Method> MakeStereoGridMethod();

}  // namespace posebench::methods
