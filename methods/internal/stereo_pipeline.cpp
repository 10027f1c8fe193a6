#include "methods/internal/stereo_pipeline.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "core/error.h"
#include "core/strings.h"
#include "core/thread_pool.h"
#include "forest/leaves.h"
#include "forest/objectives.h"
#include "forest/train.h"
#include "metrics/prediction_files.h"
#include "scenes/pixel_sampling.h"

namespace posebench::methods::internal {
namespace {

// Column-major features of the samples `ids` of a row-major matrix (what AxisAlignedFeature reads).
std::vector<float> Columns(std::span<const float> rows, int dims, std::span<const int64_t> ids) {
  std::vector<float> columns(ids.size() * static_cast<size_t>(dims));
  for (size_t i = 0; i < ids.size(); ++i) {
    const float* row = rows.data() + static_cast<size_t>(ids[i]) * static_cast<size_t>(dims);
    for (int d = 0; d < dims; ++d) columns[static_cast<size_t>(d) * ids.size() + i] = row[d];
  }
  return columns;
}

}  // namespace

forest::TrainOptions StageOptions(const StereoGridOptions& options, int trees, int depth,
                                  uint64_t seed) {
  forest::TrainOptions train;
  train.num_trees = trees;
  train.max_depth = depth;
  train.candidate_features = options.candidate_features;
  train.candidate_thresholds = options.candidate_thresholds;
  train.min_samples_leaf = options.min_samples_leaf;
  // §3.4: each tree sees a bootstrap of the training data (here of the pixels).
  train.bootstrap = true;
  train.seed = seed;
  return train;
}

std::vector<int64_t> ClusterSamples(const StereoTrainingSet& set,
                                    std::span<const int> frame_clusters, int cluster) {
  std::vector<int64_t> ids;
  for (int64_t s = 0; s < set.size(); ++s)
    if (frame_clusters[static_cast<size_t>(set.frame[static_cast<size_t>(s)])] == cluster)
      ids.push_back(s);
  return ids;
}

std::vector<float> ClusterOffsets(const StereoTrainingSet& set, std::span<const int64_t> ids) {
  std::vector<float> offsets(ids.size() * kOffsetSize);
  for (size_t i = 0; i < ids.size(); ++i)
    std::copy_n(set.offsets.begin() + static_cast<std::ptrdiff_t>(ids[i]) * kOffsetSize,
                kOffsetSize, offsets.begin() + static_cast<std::ptrdiff_t>(i) * kOffsetSize);
  return offsets;
}

uint64_t PoseSeed(const StereoGridOptions& options, int cluster) {
  return core::HashCombine(options.seed, static_cast<uint64_t>(cluster) + 1);
}

void RequireClustersFit(int num_clusters, int64_t frames, std::string_view method,
                        const std::filesystem::path& dataset_dir) {
  if (num_clusters > frames)
    throw core::Error::BadInput(
        core::StrCat(method, " params: num_clusters"),
        core::StrCat(num_clusters, " clusters asked of ", frames, " training frames in ",
                     dataset_dir.string(), " (at most one cluster per frame)"));
}

OrientationClusters TrainOrientationClusters(const scenes::HumanDataset& data,
                                             const StereoGridOptions& options,
                                             std::vector<int>* frame_clusters) {
  const PoseAngles angles = ReadPoseAngles(data, data.frames());
  return ClusterOrientations(angles.features, angles.yaw_deg,
                             {options.num_clusters, options.kmeans_restarts, 100, options.seed},
                             frame_clusters);
}

std::vector<int> TopClusters(std::span<const double> probabilities, int top) {
  std::vector<int> order(probabilities.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    return probabilities[static_cast<size_t>(a)] > probabilities[static_cast<size_t>(b)];
  });
  order.resize(std::min(order.size(), static_cast<size_t>(std::max(top, 1))));
  return order;
}

Eigen::Matrix<double, kNumJoints, 3, Eigen::RowMajor> JointsFromVotes(const JointVotes& votes,
                                                                      double bandwidth_m,
                                                                      int max_votes) {
  Eigen::Matrix<double, kNumJoints, 3, Eigen::RowMajor> joints;
  joints.setConstant(std::numeric_limits<double>::quiet_NaN());
  const auto cap = static_cast<size_t>(std::max(max_votes, 1));
  std::vector<size_t> order;
  std::vector<Eigen::Vector3d> kept_points;
  std::vector<double> kept_weights;
  for (int j = 0; j < kNumJoints; ++j) {
    std::span<const Eigen::Vector3d> points = votes.points_m[static_cast<size_t>(j)];
    std::span<const double> weights = votes.weights[static_cast<size_t>(j)];
    if (points.size() > cap) {
      order.resize(points.size());
      std::iota(order.begin(), order.end(), size_t{0});
      std::stable_sort(order.begin(), order.end(),
                       [&](size_t a, size_t b) { return weights[a] > weights[b]; });
      order.resize(cap);
      std::sort(order.begin(), order.end());
      kept_points.clear();
      kept_weights.clear();
      for (const size_t i : order) {
        kept_points.push_back(points[i]);
        kept_weights.push_back(weights[i]);
      }
      points = kept_points;
      weights = kept_weights;
    }
    const std::vector<Mode> modes = MeanShiftModes(points, weights, bandwidth_m, {.max_modes = 1});
    if (!modes.empty()) joints.row(j) = modes.front().position_m.transpose();
  }
  return joints;
}

void JointModesLeaf::Fit(std::span<const uint32_t> samples, core::Rng& rng, float* out) const {
  std::fill(out, out + leaf_size(), 0.0f);
  if (samples.empty()) return;
  const std::vector<uint32_t> kept = forest::ReservoirSample(samples, reservoir_, rng);
  const double scale = static_cast<double>(samples.size()) / static_cast<double>(kept.size());
  const std::vector<double> ones(kept.size(), 1.0);
  std::vector<Eigen::Vector3d> points(kept.size());
  MeanShiftOptions mean_shift;
  mean_shift.max_modes = max_modes_;
  mean_shift.max_points = reservoir_;
  for (int j = 0; j < kNumJoints; ++j) {
    for (size_t i = 0; i < kept.size(); ++i) {
      const float* o = offsets_.data() + static_cast<size_t>(kept[i]) * kOffsetSize + 3 * j;
      points[i] = Eigen::Vector3d(o[0], o[1], o[2]);
    }
    const std::vector<Mode> modes = MeanShiftModes(points, ones, bandwidth_m_, mean_shift);
    // Each point within one bandwidth of a mode votes for the nearest (ties: the stronger).
    std::vector<int64_t> votes(modes.size(), 0);
    for (const Eigen::Vector3d& p : points) {
      size_t best = modes.size();
      double best_distance = bandwidth_m_;
      for (size_t k = 0; k < modes.size(); ++k) {
        const double d = (p - modes[k].position_m).norm();
        if (d <= best_distance && (best == modes.size() || d < best_distance)) {
          best = k;
          best_distance = d;
        }
      }
      if (best < modes.size()) ++votes[best];
    }
    for (size_t k = 0; k < modes.size(); ++k) {
      const Eigen::Vector3d& m = modes[k].position_m;
      float* leaf = out + 4 * (static_cast<size_t>(j * max_modes_) + k);
      leaf[0] = static_cast<float>(static_cast<double>(votes[k]) * scale);
      for (int c = 0; c < 3; ++c) leaf[1 + c] = static_cast<float>(m[c]);
    }
  }
}

StereoForeground ExtractStereoForeground(const scenes::HumanFrame& frame, uint64_t dataset_seed,
                                         int count) {
  const int w = frame.depth_m.width(), h = frame.depth_m.height();
  StereoForeground fg;
  fg.points_m = core::Image<float>(w, h, 3, 0.0f);
  fg.mask = core::Image<uint8_t>(w, h, 1, 0);
  fg.depth_m = core::Image<float>(w, h, 1, 0.0f);
  const bool has_mask = frame.mask.width() == w && frame.mask.height() == h;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const float d = frame.depth_m(x, y);
      if (!has_mask || frame.mask(x, y) == 0 || !(d > 0.0f) || !std::isfinite(d)) continue;
      fg.mask(x, y) = 1;
      fg.depth_m(x, y) = d;
      const Eigen::Vector3d p = frame.camera.intrinsics.Unproject(Eigen::Vector2d(x, y), d);
      for (int c = 0; c < 3; ++c) fg.points_m(x, y, c) = static_cast<float>(p[c]);
    }
  for (const scenes::PixelCoord& p :
       scenes::SampleForegroundPixels(fg.mask.view(), count, dataset_seed, frame.frame))
    fg.pixels.push_back({0, static_cast<uint16_t>(p.x), static_cast<uint16_t>(p.y)});
  return fg;
}

StereoTrainingSet ReadStereoTrainingSet(const scenes::HumanDataset& data, int64_t num_frames,
                                        int pixels_per_image, std::span<const GridSize> grids,
                                        bool keep_depth) {
  struct FrameSamples {
    std::vector<std::vector<float>> features;
    std::vector<float> offsets;
    std::vector<forest::PixelSample> pixels;
    core::Image<float> depth_m;
  };
  const uint64_t seed = data.dataset().manifest().seed;
  std::vector<FrameSamples> frames(static_cast<size_t>(num_frames));
  core::ParallelFor(0, num_frames, 1, [&](int64_t b, int64_t e) {
    for (int64_t f = b; f < e; ++f) {
      const scenes::HumanFrame frame = data.Read(f, {.depth = true, .parts = false, .mask = true});
      StereoForeground fg = ExtractStereoForeground(frame, seed, pixels_per_image);
      FrameSamples& out = frames[static_cast<size_t>(f)];
      for (const GridSize& g : grids)
        out.features.push_back(forest::ComputeGridFeatures(
            fg.points_m.view(), fg.mask.view(), fg.pixels, g.rows, g.cols, kEmptyCellValue));
      for (const forest::PixelSample& px : fg.pixels)
        for (int j = 0; j < kNumJoints; ++j)
          for (int c = 0; c < 3; ++c)
            out.offsets.push_back(static_cast<float>(
                frame.joints_camera_m[static_cast<size_t>(j)][c] - fg.points_m(px.x, px.y, c)));
      if (keep_depth) {
        for (const forest::PixelSample& px : fg.pixels)
          out.pixels.push_back({static_cast<uint32_t>(f), px.x, px.y});
        out.depth_m = std::move(fg.depth_m);
      }
    }
  });
  StereoTrainingSet set;
  set.features.resize(grids.size());
  for (int64_t f = 0; f < num_frames; ++f) {
    FrameSamples& s = frames[static_cast<size_t>(f)];
    for (size_t g = 0; g < grids.size(); ++g)
      set.features[g].insert(set.features[g].end(), s.features[g].begin(), s.features[g].end());
    set.offsets.insert(set.offsets.end(), s.offsets.begin(), s.offsets.end());
    set.frame.insert(set.frame.end(), s.offsets.size() / kOffsetSize, static_cast<int32_t>(f));
    if (keep_depth) {
      set.pixels.insert(set.pixels.end(), s.pixels.begin(), s.pixels.end());
      set.depth_m.push_back(std::move(s.depth_m));
    }
    s = {};
  }
  return set;
}

GridForest TrainOrientationForest(const StereoTrainingSet& set, int grid_index,
                                  std::span<const int64_t> ids, std::span<const int> frame_clusters,
                                  int num_clusters, const StereoGridOptions& options,
                                  forest::TrainSummary* summary) {
  const std::vector<float>& rows = set.features[static_cast<size_t>(grid_index)];
  const int dims = static_cast<int>(rows.size() / static_cast<size_t>(set.size()));
  const std::vector<float> columns = Columns(rows, dims, ids);
  std::vector<int32_t> labels(ids.size());
  for (size_t i = 0; i < ids.size(); ++i)
    labels[i] = frame_clusters[static_cast<size_t>(set.frame[static_cast<size_t>(ids[i])])];
  const forest::AxisAlignedFeature feature(columns, static_cast<int64_t>(ids.size()), dims);
  // Eq. 3: class weights from the whole training set's cluster frequencies.
  return TrainOrientationStage(
      feature, labels, num_clusters,
      StageOptions(options, options.stage1_trees, options.stage1_depth, options.seed), summary);
}

GridForest TrainPoseForest(const StereoTrainingSet& set, int grid_index,
                           std::span<const int> frame_clusters, int cluster,
                           const StereoGridOptions& options, forest::TrainSummary* summary) {
  const std::vector<int64_t> ids = ClusterSamples(set, frame_clusters, cluster);
  if (ids.size() < 2) {
    if (summary != nullptr) *summary = {};
    return EmptyPoseForest<forest::AxisAlignedFeature::Params>(forest::AxisAlignedFeature::kTag);
  }
  const std::vector<float>& rows = set.features[static_cast<size_t>(grid_index)];
  const int dims = static_cast<int>(rows.size() / static_cast<size_t>(set.size()));
  const std::vector<float> columns = Columns(rows, dims, ids);
  const forest::AxisAlignedFeature feature(columns, static_cast<int64_t>(ids.size()), dims);
  return TrainPoseStage(
      feature, ClusterOffsets(set, ids), options,
      StageOptions(options, options.stage2_trees, options.stage2_depth, PoseSeed(options, cluster)),
      summary);
}

std::vector<double> ClusterProbabilities(const GridForest& forest, std::span<const float> features,
                                         int64_t n, int dims, int num_clusters) {
  std::vector<double> p(static_cast<size_t>(num_clusters), 0.0);
  if (n == 0 || forest.trees.empty()) return p;
  const std::vector<float> columns = forest::ToColumnMajor(features, n, dims);
  const forest::AxisAlignedFeature feature(columns, n, dims);
  std::vector<float> histograms(static_cast<size_t>(n) * static_cast<size_t>(num_clusters));
  forest::PredictAverage(forest, feature, n, histograms);
  for (int64_t s = 0; s < n; ++s)
    for (int c = 0; c < num_clusters; ++c)
      p[static_cast<size_t>(c)] += histograms[static_cast<size_t>(s * num_clusters + c)];
  for (double& v : p) v /= static_cast<double>(n);
  return p;
}

StereoFramePrediction PredictStereoFrame(const StereoGridModelView& model,
                                         const StereoForeground& fg, bool joints) {
  const int k = model.clusters->num_clusters;
  const int dims = model.grid.dims();
  StereoFramePrediction out;
  out.joints_m.setConstant(std::numeric_limits<double>::quiet_NaN());
  const auto n = static_cast<int64_t>(fg.pixels.size());
  const std::vector<float> rows =
      forest::ComputeGridFeatures(fg.points_m.view(), fg.mask.view(), fg.pixels, model.grid.rows,
                                  model.grid.cols, kEmptyCellValue);
  out.cluster_probabilities = ClusterProbabilities(*model.orientation, rows, n, dims, k);
  const std::vector<int> top = TopClusters(out.cluster_probabilities, model.options->top_clusters);
  out.cluster = top.front();
  if (n == 0 || !joints) return out;
  const std::vector<float> columns = forest::ToColumnMajor(rows, n, dims);
  const forest::AxisAlignedFeature feature(columns, n, dims);
  JointVotes votes;
  for (const int c : top)
    AddPoseVotes(model.pose[static_cast<size_t>(c)], feature, fg,
                 out.cluster_probabilities[static_cast<size_t>(c)], &votes);
  out.joints_m =
      JointsFromVotes(votes, model.options->vote_bandwidth_m, model.options->vote_max_votes);
  return out;
}

void WriteJointFile(const std::filesystem::path& path,
                    std::span<const StereoFramePrediction> frames) {
  std::map<int64_t, metrics::JointPredictionFrame> file;
  for (size_t f = 0; f < frames.size(); ++f)
    file[static_cast<int64_t>(f)].joints = frames[f].joints_m;
  metrics::WriteJointPredictions(path, file);
}

void WriteOrientationFile(const std::filesystem::path& path, const OrientationClusters& clusters,
                          std::span<const StereoFramePrediction> frames) {
  std::map<int64_t, OrientationPrediction> file;
  for (size_t f = 0; f < frames.size(); ++f) {
    const StereoFramePrediction& p = frames[f];
    file[static_cast<int64_t>(f)] = {p.cluster, clusters.direction[static_cast<size_t>(p.cluster)],
                                     p.cluster_probabilities};
  }
  WriteOrientationPredictions(path, file, &clusters);
}

}  // namespace posebench::methods::internal
