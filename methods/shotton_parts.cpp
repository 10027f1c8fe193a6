#include "methods/shotton_parts.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/error.h"
#include "core/log.h"
#include "core/strings.h"
#include "core/thread_pool.h"
#include "core/timing.h"
#include "methods/internal/human_frames.h"
#include "methods/internal/part_forest.h"
#include "methods/internal/parts_training_set.h"
#include "methods/internal/proposal_tuning.h"
#include "metrics/image_predictions.h"
#include "metrics/joint_metrics.h"
#include "metrics/prediction_files.h"
#include "scenes/human_dataset.h"

namespace posebench::methods {
namespace {

using Params = forest::DepthComparisonFeature::Params;
constexpr std::string_view kFormatName = "posebench.shotton_parts";
constexpr double kDisconnectedDistanceM = 10.0;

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
                     const std::filesystem::path& model_path,
                     const InputFiles& inputs) const override;
  PredictSummary Predict(const std::filesystem::path& model_path,
                         const std::filesystem::path& dataset_dir,
                         const std::filesystem::path& predictions_path, std::string_view task,
                         const InputFiles& inputs) const override;
};

// The validation frames: the last options.validation_fraction of the frames, at least one, and
// at least one frame left to train on.
int64_t ValidationFrames(int64_t frames, const ShottonPartsOptions& options) {
  return std::clamp<int64_t>(
      std::llround(static_cast<double>(frames) * options.validation_fraction), 1, frames - 1);
}

core::Json OffsetsToJson(const internal::JointOffsets& offsets_m) {
  core::Json json = core::Json::array();
  for (const Eigen::Vector3d& o : offsets_m) json.push_back({o.x(), o.y(), o.z()});
  return json;
}

TrainSummary ShottonPartsMethod::Train(const std::filesystem::path& dataset_dir,
                                       const core::Json& params,
                                       const std::filesystem::path& model_path,
                                       const InputFiles& inputs) const {
  RequireInputs(*this, inputs, true, model_path.string());
  const auto start = core::SteadyClock::now();
  const ShottonPartsOptions options = ShottonPartsOptionsFromJson(params, "shotton_parts params");
  const scenes::HumanDataset data = scenes::HumanDataset::Open(dataset_dir);
  const int64_t frames = data.frames();
  if (frames < 2)
    throw core::Error::BadInput(dataset_dir.string(),
                                "shotton_parts needs at least 2 frames (training + validation)");
  const int64_t num_validation = ValidationFrames(frames, options);
  const int64_t num_train = frames - num_validation;

  // Training pixels and the mean joint offsets of the missing-joint fallback, in one pass.
  const internal::PartsTrainingSet training =
      internal::ReadPartsTrainingSet(data, num_train, options.pixels_per_image);
  if (training.pixels.empty())
    throw core::Error::BadInput(dataset_dir.string(), "no labelled foreground pixels to train on");
  const auto max_offset_px_m = static_cast<float>(options.max_offset_m * training.fx_px);

  forest::TrainSummary forest_summary;
  internal::PartForest forest =
      internal::TrainPartForest(training.depth_m, training.pixels, training.labels, options,
                                max_offset_px_m, &forest_summary);
  const size_t train_pixels = training.labels.size();
  core::LogInfo("shotton_parts: forest of ", options.num_trees, " tree(s), ",
                forest_summary.num_nodes, " nodes, on ", train_pixels, " pixels of ", num_train,
                " frames in ", forest_summary.elapsed_s, " s");

  const internal::ProposalTuning tuning = internal::TuneProposals(
      internal::ReadValidationSet(data, num_train, num_validation, forest, max_offset_px_m),
      options);
  core::LogInfo("shotton_parts: proposal grid of ", tuning.grid_settings, " settings on ",
                num_validation, " validation frames, mAP@0.10 ", tuning.validation_map);

  forest.metadata = core::Json{{"format", kFormatName},
                               {"version", kShottonPartsModelVersion},
                               {"options", ShottonPartsOptionsToJson(options)},
                               {"max_offset_px_m", max_offset_px_m},
                               {"proposals", internal::ProposalTuningToJson(tuning)},
                               {"mean_offsets_m", OffsetsToJson(training.mean_joint_offsets_m)},
                               {"train_frames", num_train},
                               {"validation_frames", num_validation},
                               {"train_pixels", train_pixels},
                               {"validation_mAP@0.10", tuning.validation_map}}
                        .dump();
  forest::SaveForest(model_path, forest);

  TrainSummary summary;
  summary.elapsed_s = core::SecondsSince(start);
  summary.train_frames = num_train;
  summary.validation_frames = num_validation;
  summary.details = {{"forest_nodes", forest_summary.num_nodes},
                     {"forest_leaves", forest_summary.num_leaves},
                     {"forest_depth", forest_summary.max_depth_reached},
                     {"forest_train_s", forest_summary.elapsed_s},
                     {"train_pixels", train_pixels},
                     {"validation_mAP@0.10", tuning.validation_map}};
  return summary;
}

PredictSummary ShottonPartsMethod::Predict(const std::filesystem::path& model_path,
                                           const std::filesystem::path& dataset_dir,
                                           const std::filesystem::path& predictions_path,
                                           std::string_view task, const InputFiles& inputs) const {
  RequireTask(*this, task);
  RequireInputs(*this, inputs, false, predictions_path.string());
  const auto start = core::SteadyClock::now();
  const ShottonPartsModel model = LoadShottonPartsModel(model_path);
  const scenes::HumanDataset data = scenes::HumanDataset::Open(dataset_dir);
  const int64_t frames = data.frames();
  const int width = data.width(), height = data.height();
  const auto frame_probabilities = [&](int64_t f, internal::Foreground* fg) {
    const scenes::HumanFrame frame = data.Read(f, {.depth = true, .parts = false, .mask = true});
    *fg = internal::ExtractForeground(frame);
    return internal::PartProbabilities(model.forest, model.max_offset_px_m, *fg);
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
    return {core::SecondsSince(start), frames};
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
      if (model.options.fill_missing_joints && internal::ForegroundCentroid(fg, &centroid)) {
        Eigen::MatrixXd joints = out.joints;
        FillMissingJoints(model.mean_offsets_m, centroid, joints);
        out.joints = joints;
      }
    }
  });
  std::map<int64_t, metrics::JointPredictionFrame> file;
  for (int64_t f = 0; f < frames; ++f) file[f] = std::move(predicted[static_cast<size_t>(f)]);
  metrics::WriteJointPredictions(predictions_path, file);
  return {core::SecondsSince(start), frames};
}

}  // namespace

ShottonPartsModel LoadShottonPartsModel(const std::filesystem::path& path) {
  ShottonPartsModel model;
  model.forest = forest::LoadForest<Params>(path, internal::PartForestTags(), [](const Params& p) {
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
    model.options =
        ShottonPartsOptionsFromJson(meta.at("options"), core::StrCat(where, ": metadata options"));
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
