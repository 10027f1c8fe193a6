#include "methods/stereo_orientation.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>

#include <opencv2/core.hpp>

#include "bodymodels/skeleton.h"
#include "core/error.h"
#include "core/file.h"
#include "core/rng.h"
#include "core/strings.h"
#include "core/thread_pool.h"

namespace posebench::methods {
namespace {

// One k-means run's partition with labels renumbered by first appearance, so that runs reaching
// the same partition under permuted labels compare equal.
struct Run {
  std::vector<int> labels;
  std::vector<float> centres;
  double compactness = 0.0;
};

Run CanonicalRun(const cv::Mat& labels, const cv::Mat& centres, double compactness, int k) {
  Run run;
  run.compactness = compactness;
  std::vector<int> map(static_cast<size_t>(k), -1);
  int next = 0;
  run.labels.resize(static_cast<size_t>(labels.rows));
  for (int i = 0; i < labels.rows; ++i) {
    int& to = map[static_cast<size_t>(labels.at<int>(i))];
    if (to < 0) to = next++;
    run.labels[static_cast<size_t>(i)] = to;
  }
  run.centres.assign(static_cast<size_t>(k) * kAngleFeatureSize, 0.0f);
  for (int c = 0; c < k; ++c) {
    // A cluster k-means left empty keeps no frame: numbered after the others.
    int to = map[static_cast<size_t>(c)];
    if (to < 0) to = map[static_cast<size_t>(c)] = next++;
    for (int d = 0; d < kAngleFeatureSize; ++d)
      run.centres[static_cast<size_t>(to) * kAngleFeatureSize + static_cast<size_t>(d)] =
          centres.at<float>(c, d);
  }
  return run;
}

double SquaredDistance(const float* a, const float* b) {
  double s = 0.0;
  for (int d = 0; d < kAngleFeatureSize; ++d) {
    const double e = static_cast<double>(a[d]) - b[d];
    s += e * e;
  }
  return s;
}

}  // namespace

int DirectionFromYaw(double torso_yaw_deg) {
  if (!std::isfinite(torso_yaw_deg)) return 0;
  const double sector = std::floor(torso_yaw_deg / 45.0 + 0.5);
  const auto i = static_cast<int64_t>(std::fmod(sector, 8.0));
  return static_cast<int>((i % kNumDirections + kNumDirections) % kNumDirections);
}

int DirectionIndex(std::string_view name) {
  for (int i = 0; i < kNumDirections; ++i)
    if (kDirectionNames[static_cast<size_t>(i)] == name) return i;
  return -1;
}

std::array<float, kAngleFeatureSize> JointAngleFeature(
    std::span<const Eigen::Vector3d> joints_camera_m, const core::Camera& camera) {
  std::array<float, kAngleFeatureSize> out{};
  if (joints_camera_m.size() != static_cast<size_t>(bodymodels::kNumJoints)) return out;
  std::array<Eigen::Vector3d, bodymodels::kNumJoints> world;
  for (int j = 0; j < bodymodels::kNumJoints; ++j)
    world[static_cast<size_t>(j)] = camera.WorldFromCamera(joints_camera_m[static_cast<size_t>(j)]);
  const Eigen::Vector3d up(0.0, 1.0, 0.0);
  Eigen::Vector3d forward = world[0] - camera.T_world_from_camera.translation();
  forward.y() = 0.0;
  if (forward.norm() < 1e-9) forward = Eigen::Vector3d(0.0, 0.0, 1.0);
  forward.normalize();
  const Eigen::Vector3d side = up.cross(forward);
  int b = 0;
  for (int j = 0; j < bodymodels::kNumJoints; ++j) {
    const int parent = bodymodels::JointParent(j);
    if (parent < 0) continue;
    Eigen::Vector3d bone = world[static_cast<size_t>(j)] - world[static_cast<size_t>(parent)];
    const double length = bone.norm();
    if (length > 1e-9) bone /= length;
    out[static_cast<size_t>(3 * b)] = static_cast<float>(bone.dot(side));
    out[static_cast<size_t>(3 * b + 1)] = static_cast<float>(bone.dot(up));
    out[static_cast<size_t>(3 * b + 2)] = static_cast<float>(bone.dot(forward));
    ++b;
  }
  return out;
}

OrientationClusters ClusterOrientations(std::span<const float> features,
                                        std::span<const double> yaw_deg,
                                        const OrientationClusterOptions& options,
                                        std::vector<int>* labels) {
  const auto n = static_cast<int64_t>(features.size() / kAngleFeatureSize);
  const int k = options.num_clusters;
  if (features.size() != static_cast<size_t>(n) * kAngleFeatureSize ||
      yaw_deg.size() != static_cast<size_t>(n))
    throw core::Error::Internal("ClusterOrientations: features and yaws disagree");
  if (k < 1 || k > n)
    throw core::Error::BadInput(
        "num_clusters", core::StrCat(k, " clusters asked of ", n, " training frames (1..", n, ")"));
  if (options.restarts < 1) throw core::Error::BadInput("restarts", "must be >= 1");
  const cv::Mat data(static_cast<int>(n), kAngleFeatureSize, CV_32F,
                     const_cast<float*>(features.data()));
  std::vector<Run> runs(static_cast<size_t>(options.restarts));
  // Runs are independent; each sets its own thread's OpenCV generator right before it starts.
  core::ParallelFor(0, options.restarts, 1, [&](int64_t b, int64_t e) {
    for (int64_t r = b; r < e; ++r) {
      core::Rng rng = core::Rng::ForItem(options.seed, core::RngStream::kOrientationKMeans,
                                         static_cast<uint64_t>(r));
      cv::theRNG().state = rng.NextU64() | 1u;
      cv::Mat run_labels, centres;
      const double compactness =
          cv::kmeans(data, k, run_labels,
                     cv::TermCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS,
                                      options.max_iterations, 1e-6),
                     1, cv::KMEANS_PP_CENTERS, centres);
      runs[static_cast<size_t>(r)] = CanonicalRun(run_labels, centres, compactness, k);
    }
  });
  // The modal partition (§3.3: "the cluster combination which is most often reached").
  std::map<std::vector<int>, std::pair<int, size_t>> counts;  // labels -> (count, first run)
  for (size_t r = 0; r < runs.size(); ++r) {
    auto [it, inserted] = counts.try_emplace(runs[r].labels, 0, r);
    ++it->second.first;
  }
  size_t best = 0;
  int best_count = 0;
  for (const auto& [partition, entry] : counts) {
    const auto& [count, first] = entry;
    const bool better = count > best_count ||
                        (count == best_count &&
                         (runs[first].compactness < runs[best].compactness ||
                          (runs[first].compactness == runs[best].compactness && first < best)));
    if (better) {
      best = first;
      best_count = count;
    }
  }
  const Run& chosen = runs[best];
  OrientationClusters out;
  out.num_clusters = k;
  out.centres = chosen.centres;
  out.restarts = options.restarts;
  out.modal_count = best_count;
  out.compactness = chosen.compactness;
  out.sizes.assign(static_cast<size_t>(k), 0);
  std::vector<std::array<int64_t, kNumDirections>> votes(static_cast<size_t>(k));
  for (auto& v : votes) v.fill(0);
  for (int64_t i = 0; i < n; ++i) {
    const int c = chosen.labels[static_cast<size_t>(i)];
    ++out.sizes[static_cast<size_t>(c)];
    ++votes[static_cast<size_t>(c)]
           [static_cast<size_t>(DirectionFromYaw(yaw_deg[static_cast<size_t>(i)]))];
  }
  for (int c = 0; c < k; ++c) {
    const auto& v = votes[static_cast<size_t>(c)];
    out.direction.push_back(static_cast<int>(std::max_element(v.begin(), v.end()) - v.begin()));
  }
  if (labels != nullptr) *labels = chosen.labels;
  return out;
}

int NearestCluster(const OrientationClusters& clusters, std::span<const float> feature) {
  int best = 0;
  double best_d = std::numeric_limits<double>::infinity();
  for (int c = 0; c < clusters.num_clusters; ++c) {
    const double d = SquaredDistance(
        feature.data(), clusters.centres.data() + static_cast<size_t>(c) * kAngleFeatureSize);
    if (d < best_d) {
      best_d = d;
      best = c;
    }
  }
  return best;
}

core::Json OrientationClustersToJson(const OrientationClusters& clusters) {
  core::Json centres = core::Json::array();
  core::Json directions = core::Json::array();
  for (int c = 0; c < clusters.num_clusters; ++c) {
    const auto begin =
        clusters.centres.begin() + static_cast<std::ptrdiff_t>(c) * kAngleFeatureSize;
    centres.push_back(std::vector<float>(begin, begin + kAngleFeatureSize));
    directions.push_back(
        kDirectionNames[static_cast<size_t>(clusters.direction[static_cast<size_t>(c)])]);
  }
  return {{"num_clusters", clusters.num_clusters},
          {"feature", "unit bone directions in the viewing frame"},
          {"centres", centres},
          {"direction8", directions},
          {"sizes", clusters.sizes},
          {"restarts", clusters.restarts},
          {"modal_count", clusters.modal_count},
          {"compactness", clusters.compactness}};
}

OrientationClusters OrientationClustersFromJson(const core::Json& json, std::string_view where) {
  OrientationClusters out;
  try {
    out.num_clusters = json.at("num_clusters").get<int>();
    const core::Json& centres = json.at("centres");
    const core::Json& directions = json.at("direction8");
    if (out.num_clusters < 1 || !centres.is_array() || !directions.is_array() ||
        centres.size() != static_cast<size_t>(out.num_clusters) ||
        directions.size() != centres.size())
      throw core::Error::BadInput(where, "clusters: centres and direction8 must list num_clusters");
    for (const core::Json& row : centres) {
      if (!row.is_array() || row.size() != kAngleFeatureSize)
        throw core::Error::BadInput(
            where, core::StrCat("clusters: a centre must hold ", kAngleFeatureSize, " numbers"));
      for (const core::Json& v : row) {
        const auto x = v.get<float>();
        if (!std::isfinite(x)) throw core::Error::BadInput(where, "clusters: centre not finite");
        out.centres.push_back(x);
      }
    }
    for (const core::Json& d : directions) {
      const int i = DirectionIndex(d.get<std::string>());
      if (i < 0) throw core::Error::BadInput(where, "clusters: unknown direction8 name");
      out.direction.push_back(i);
    }
    out.sizes = json.at("sizes").get<std::vector<int64_t>>();
    out.restarts = json.at("restarts").get<int>();
    out.modal_count = json.at("modal_count").get<int>();
    out.compactness = json.at("compactness").get<double>();
  } catch (const core::Json::exception& e) {
    throw core::Error::BadInput(where, core::StrCat("clusters: ", e.what()));
  }
  return out;
}

PoseAngles ReadPoseAngles(const scenes::HumanDataset& data, int64_t num_frames) {
  PoseAngles out;
  out.features.resize(static_cast<size_t>(num_frames) * kAngleFeatureSize);
  out.yaw_deg.resize(static_cast<size_t>(num_frames));
  core::ParallelFor(0, num_frames, 16, [&](int64_t b, int64_t e) {
    for (int64_t f = b; f < e; ++f) {
      const scenes::HumanFrame frame =
          data.Read(f, {.depth = false, .parts = false, .mask = false});
      const auto feature = JointAngleFeature(frame.joints_camera_m, frame.camera);
      std::copy(feature.begin(), feature.end(),
                out.features.begin() + static_cast<std::ptrdiff_t>(f) * kAngleFeatureSize);
      out.yaw_deg[static_cast<size_t>(f)] = frame.torso_yaw_deg;
    }
  });
  return out;
}

std::vector<int> DatasetClusters(const OrientationClusters& clusters,
                                 const scenes::HumanDataset& data) {
  const PoseAngles angles = ReadPoseAngles(data, data.frames());
  std::vector<int> out(static_cast<size_t>(data.frames()));
  for (size_t f = 0; f < out.size(); ++f)
    out[f] = NearestCluster(
        clusters,
        std::span<const float>(angles.features).subspan(f * kAngleFeatureSize, kAngleFeatureSize));
  return out;
}

void WriteOrientationPredictions(const std::filesystem::path& path,
                                 const std::map<int64_t, OrientationPrediction>& frames,
                                 const OrientationClusters* clusters) {
  core::Json header = {{"format", kOrientationFormat}, {"version", kOrientationFormatVersion}};
  if (clusters != nullptr) header["clusters"] = OrientationClustersToJson(*clusters);
  std::string text = header.dump() + '\n';
  for (const auto& [frame, p] : frames) {
    const core::Json line = {{"frame", frame},
                             {"cluster", p.cluster},
                             {"direction8", kDirectionNames[static_cast<size_t>(p.direction)]},
                             {"cluster_probabilities", p.cluster_probabilities}};
    text += line.dump();
    text += '\n';
  }
  core::WriteFileAtomically(path, text);
}

std::map<int64_t, OrientationPrediction> ReadOrientationPredictions(
    const std::filesystem::path& path, OrientationClusters* clusters) {
  std::istringstream in(core::ReadFileToString(path));
  std::map<int64_t, OrientationPrediction> out;
  if (clusters != nullptr) *clusters = {};
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    const std::string where = core::StrCat(path.string(), ":", number);
    if (line.empty()) continue;
    const core::Json json = core::ParseJson(line, where);
    try {
      if (number == 1 && json.is_object() && json.contains("format")) {
        if (json.at("format").get<std::string>() != kOrientationFormat ||
            json.at("version").get<int>() != kOrientationFormatVersion)
          throw core::Error::BadInput(where, "not a posebench.orientation version 1 file");
        if (clusters != nullptr && json.contains("clusters"))
          *clusters = OrientationClustersFromJson(json.at("clusters"), where);
        continue;
      }
      OrientationPrediction p;
      const auto frame = json.at("frame").get<int64_t>();
      p.cluster = json.at("cluster").get<int>();
      p.direction = DirectionIndex(json.at("direction8").get<std::string>());
      if (p.direction < 0) throw core::Error::BadInput(where, "direction8: not one of the 8 names");
      if (json.contains("cluster_probabilities"))
        p.cluster_probabilities = json.at("cluster_probabilities").get<std::vector<double>>();
      if (p.cluster < 0) throw core::Error::BadInput(where, "cluster: must be >= 0");
      if (!out.emplace(frame, std::move(p)).second)
        throw core::Error::BadInput(where, core::StrCat("frame ", frame, " listed twice"));
    } catch (const core::Json::exception& e) {
      throw core::Error::BadInput(where, e.what());
    }
  }
  return out;
}

}  // namespace posebench::methods
