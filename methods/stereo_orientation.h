// Orientation clusters of the stereo paper ("Human Pose Estimation in Stereo Images", §3.3):
// k-means on the joint angles of the training poses, restarted with different seeds and keeping
// the clustering reached most often, each cluster named by the dominant torso direction of its
// members among the paper's 8 (§4.2). Also the per-frame orientation prediction file
// (docs/methods_stereo.md) that the `stereo_grid` method writes and a task scores.
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <map>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "core/camera.h"
#include "core/json.h"
#include "scenes/human_dataset.h"

namespace posebench::methods {

// The paper's 8 directions (§4.2), in order of increasing torso yaw: index i covers yaw
// 45 i +- 22.5 degrees. A direction names where the body faces as seen in the image: "right" is
// towards the image's right (the camera's +x), so a body turned by +90 degrees of
// HumanFrame::torso_yaw_deg faces "right".
inline constexpr int kNumDirections = 8;
inline constexpr std::array<std::string_view, kNumDirections> kDirectionNames = {
    "front", "front-right", "right", "back-right", "back", "back-left", "left", "front-left"};
// Direction index of a torso yaw in degrees (any value; wrapped to [-180, 180)).
int DirectionFromYaw(double torso_yaw_deg);
// Index of a name of kDirectionNames; -1 if it is none.
int DirectionIndex(std::string_view name);

// The joint-angle vector one pose is clustered on: the unit direction of every bone (each joint
// to its parent in the canonical skeleton, 19 bones) in the viewing frame (z: horizontal from the
// camera towards the hip, y: world up, x = y cross z). Unit directions carry exactly the bones'
// angles, so limb lengths do not matter, and comparing unit vectors avoids the wrap-around of
// raw angles. The viewing frame keeps the orientation relative to the camera (what the clusters
// are for) but not where the body stands in the image.
inline constexpr int kNumBones = 19;
inline constexpr int kAngleFeatureSize = 3 * kNumBones;
std::array<float, kAngleFeatureSize> JointAngleFeature(
    std::span<const Eigen::Vector3d> joints_camera_m, const core::Camera& camera);

struct OrientationClusterOptions {
  int num_clusters = 30;  // K (the paper: 10 and 30).
  int restarts = 100;     // k-means runs, each from its own seed (§3.3: 100).
  int max_iterations = 100;
  uint64_t seed = 1;  // Run r draws its seed from Rng::ForItem(seed, kOrientationKMeans, r).
};

// The clustering: centres in the angle-feature space and each cluster's direction.
struct OrientationClusters {
  int num_clusters = 0;
  // num_clusters x kAngleFeatureSize, row-major. Clusters are numbered in order of the first
  // training frame that belongs to each, so that equal partitions get equal numbers.
  std::vector<float> centres;
  std::vector<int> direction;  // Per cluster, its dominant direction (index of kDirectionNames).
  std::vector<int64_t> sizes;  // Training frames per cluster.
  int restarts = 0;
  int modal_count = 0;       // Restarts that reached the chosen partition.
  double compactness = 0.0;  // Sum of squared distances of the frames to their centres.
};

// k-means (OpenCV, k-means++ seeding, one attempt per run) on `features` (num_frames x
// kAngleFeatureSize, row-major) `restarts` times; the partition reached by the most runs wins
// (ties: lower compactness, then the earlier run). `yaw_deg` (one per frame) names the clusters:
// the most frequent direction of the members (ties: the lower index). Bad input (naming
// `num_clusters`) when K exceeds the frames. Deterministic for any thread count.
OrientationClusters ClusterOrientations(std::span<const float> features,
                                        std::span<const double> yaw_deg,
                                        const OrientationClusterOptions& options,
                                        std::vector<int>* labels = nullptr);
// The cluster of one angle feature: its nearest centre (ties: the lower cluster). For the
// training frames this is the k-means label.
int NearestCluster(const OrientationClusters& clusters, std::span<const float> feature);

core::Json OrientationClustersToJson(const OrientationClusters& clusters);
// Errors name `where`.
OrientationClusters OrientationClustersFromJson(const core::Json& json, std::string_view where);

// The angle features and yaws of frames [0, num_frames) of a human dataset (frame.json only).
struct PoseAngles {
  std::vector<float> features;  // num_frames x kAngleFeatureSize.
  std::vector<double> yaw_deg;
};
PoseAngles ReadPoseAngles(const scenes::HumanDataset& data, int64_t num_frames);
// The cluster of every frame of `data` under `clusters` (nearest centre of its joint angles): the
// ground-truth cluster of training and test frames alike.
std::vector<int> DatasetClusters(const OrientationClusters& clusters,
                                 const scenes::HumanDataset& data);

// Orientation predictions, JSON lines (docs/methods_stereo.md): a first line
//   {"format": "posebench.orientation", "version": 1, "clusters": {...}}
// carrying the clusters (OrientationClustersToJson), so that a scorer can derive each test frame's
// true cluster from its joints, then one frame per line:
//   {"frame": F, "cluster": k, "direction8": "front-left", "cluster_probabilities": [p_0, ...]}
inline constexpr std::string_view kOrientationFormat = "posebench.orientation";
inline constexpr int kOrientationFormatVersion = 1;
struct OrientationPrediction {
  int cluster = 0;
  int direction = 0;  // Index of kDirectionNames.
  std::vector<double> cluster_probabilities;
};
// Writes the header (with `clusters` unless null) and the frames in increasing order, atomically.
void WriteOrientationPredictions(const std::filesystem::path& path,
                                 const std::map<int64_t, OrientationPrediction>& frames,
                                 const OrientationClusters* clusters = nullptr);
// Reads what WriteOrientationPredictions writes; the header line is optional (an external
// method's file may have only frame lines). `clusters`, unless null, receives the header's
// clusters (num_clusters 0 when it has none). Errors name "<file>:<line>".
std::map<int64_t, OrientationPrediction> ReadOrientationPredictions(
    const std::filesystem::path& path, OrientationClusters* clusters = nullptr);

}  // namespace posebench::methods
