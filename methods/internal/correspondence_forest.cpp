#include "methods/internal/correspondence_forest.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>

#include "core/error.h"
#include "core/log.h"
#include "core/strings.h"
#include "core/thread_pool.h"
#include "core/timing.h"
#include "forest/leaves.h"
#include "forest/model_file.h"
#include "forest/msig.h"
#include "forest/objectives.h"
#include "forest/train.h"
#include "methods/internal/correspondence_forest_tags.h"
#include "methods/internal/correspondence_training_set.h"
#include "methods/internal/part_forest.h"
#include "methods/joint_proposals.h"
#include "metrics/image_predictions.h"

namespace posebench::methods::internal {
namespace {

using Forest = forest::Forest<forest::DepthComparisonFeature::Params>;

// Vertex indices are stored as floats, exact below 2^24.
constexpr uint32_t kMaxExactVertex = 1u << 24;

forest::DepthImageSamples Samples(const CorrespondenceTrainingSet& set,
                                  const CorrespondencePixels& pixels) {
  forest::DepthImageSamples samples;
  for (const core::Image<float>& image : set.depth_m) samples.depth_m.push_back(image.view());
  samples.pixels = pixels.pixels;
  return samples;
}

// Grows the structure with `objective`; the leaves it fits (the mean Vitruvian point) are
// replaced by the repopulation.
template <typename Objective>
Forest GrowStructure(const forest::DepthComparisonFeature& feature, const Objective& objective,
                     const CorrespondencePixels& pixels, const CorrespondenceForestOptions& options,
                     forest::TrainSummary* summary) {
  const forest::MeanVectorLeaf leaf(pixels.canonical_m, 3);
  forest::TrainOptions train;
  train.num_trees = options.num_trees;
  train.max_depth = options.max_depth;
  train.candidate_features = options.candidate_features;
  train.candidate_thresholds = options.candidate_thresholds;
  train.min_samples_leaf = options.min_samples_leaf;
  train.seed = options.seed;
  return forest::Train(feature, objective, leaf, static_cast<int64_t>(pixels.size()), train,
                       summary);
}

// Rewrites every mode leaf (weight, x, y, z) as (weight, vertex, the vertex's x, y, z): the MSIG
// paper §4.3 projects the strongest mode to the model in advance.
void ProjectModesToVertices(const CanonicalBody& body, Forest& forest) {
  for (auto& tree : forest.trees) {
    const size_t leaves = tree.leaf_data.size() / 4;
    std::vector<float> projected(leaves * kCorrespondenceLeafSize, 0.0f);
    core::ParallelFor(0, static_cast<int64_t>(leaves), 256, [&](int64_t b, int64_t e) {
      for (int64_t k = b; k < e; ++k) {
        const float* mode = tree.leaf_data.data() + k * 4;
        float* out = projected.data() + k * kCorrespondenceLeafSize;
        if (!(mode[0] > 0.0f)) continue;
        const uint32_t vertex = body.NearestVertex(Eigen::Vector3f(mode[1], mode[2], mode[3]));
        const Eigen::Vector3f& p = body.rest_mesh().positions[vertex];
        out[0] = mode[0];
        out[1] = static_cast<float>(vertex);
        out[2] = p.x();
        out[3] = p.y();
        out[4] = p.z();
      }
    });
    tree.leaf_data = std::move(projected);
  }
  forest.leaf_size = kCorrespondenceLeafSize;
}

class CorrespondenceForestMethod final : public Method {
 public:
  CorrespondenceForestMethod(CorrespondenceObjective objective, std::string_view summary)
      : objective_(objective), summary_(summary) {}
  std::string_view name() const override { return CorrespondenceMethodName(objective_); }
  std::vector<std::string> tasks() const override {
    return {"human_correspondences", "human_parts"};
  }
  std::string_view summary() const override { return summary_; }
  core::Json ResolveParams(const core::ConfigNode& params) const override {
    return CorrespondenceForestOptionsToJson(CorrespondenceForestOptionsFromConfig(params));
  }
  TrainSummary Train(const std::filesystem::path& dataset_dir, const core::Json& params,
                     const std::filesystem::path& model_path,
                     const InputFiles& inputs) const override;
  PredictSummary Predict(const std::filesystem::path& model_path,
                         const std::filesystem::path& dataset_dir,
                         const std::filesystem::path& predictions_path, std::string_view task,
                         const InputFiles& inputs) const override;

 private:
  CorrespondenceObjective objective_;
  std::string_view summary_;
};

TrainSummary CorrespondenceForestMethod::Train(const std::filesystem::path& dataset_dir,
                                               const core::Json& params,
                                               const std::filesystem::path& model_path,
                                               const InputFiles& inputs) const {
  RequireInputs(*this, inputs, true, model_path.string());
  const auto start = core::SteadyClock::now();
  const CorrespondenceForestOptions options =
      CorrespondenceForestOptionsFromJson(params, core::StrCat(name(), " params"));
  const scenes::HumanDataset data = scenes::HumanDataset::Open(dataset_dir);
  // A bad-input Error naming dataset.json when the dataset has no correspondences.
  const auto body = CanonicalBody::ForDataset(dataset_dir);
  CorrespondenceTrainReport report;
  const CorrespondenceForestModel model =
      TrainCorrespondenceForest(data, *body, objective_, options, &report);
  forest::SaveForest(model_path, model.forest);
  core::LogInfo(name(), ": ", options.num_trees, " tree(s), ", report.structure.num_nodes,
                " nodes grown on ", report.structure_pixels, " pixels of ", report.structure_frames,
                " frames in ", report.structure.elapsed_s, " s; leaves repopulated from ",
                report.repopulation_pixels, " pixels of ", data.frames(), " frames in ",
                report.repopulate_s, " s");

  TrainSummary summary;
  summary.elapsed_s = core::SecondsSince(start);
  summary.train_frames = data.frames();
  summary.details = {{"forest_nodes", report.structure.num_nodes},
                     {"forest_leaves", report.structure.num_leaves},
                     {"forest_depth", report.structure.max_depth_reached},
                     {"forest_train_s", report.structure.elapsed_s},
                     {"structure_frames", report.structure_frames},
                     {"structure_pixels", report.structure_pixels},
                     {"repopulation_pixels", report.repopulation_pixels},
                     {"empty_leaves", report.repopulate.empty_leaves},
                     {"repopulate_s", report.repopulate_s}};
  return summary;
}

PredictSummary CorrespondenceForestMethod::Predict(const std::filesystem::path& model_path,
                                                   const std::filesystem::path& dataset_dir,
                                                   const std::filesystem::path& predictions_path,
                                                   std::string_view task,
                                                   const InputFiles& inputs) const {
  RequireTask(*this, task);
  RequireInputs(*this, inputs, false, predictions_path.string());
  const auto start = core::SteadyClock::now();
  const CorrespondenceForestModel model = LoadCorrespondenceForestModel(model_path, objective_);
  const scenes::HumanDataset data = scenes::HumanDataset::Open(dataset_dir);
  const int64_t frames = data.frames();
  const int width = data.width(), height = data.height();
  // human_parts: the part of each pixel's predicted vertex (the body the model was trained on).
  const bool parts = task == "human_parts";
  std::shared_ptr<const CanonicalBody> body;
  if (parts) {
    body = CanonicalBody::Load(model.body, model.discretisation_points);
    if (body->num_vertices() != model.body_vertices)
      throw core::Error::BadInput(
          model_path.string(),
          core::StrCat("trained on a ", model.body, " body of ", model.body_vertices,
                       " vertices, this one has ", body->num_vertices()));
  }
  metrics::PredictionFolderWriter writer(
      predictions_path, parts ? metrics::kPartsFormat : metrics::kCorrespondencesFormat,
      parts ? metrics::kPartsFormatVersion : metrics::kCorrespondencesFormatVersion);
  core::ParallelFor(0, frames, 1, [&](int64_t b, int64_t e) {
    for (int64_t f = b; f < e; ++f) {
      const scenes::HumanFrame frame = data.Read(f, {.depth = true, .parts = false, .mask = true});
      const std::vector<PixelCorrespondence> predicted = PredictFrameCorrespondences(model, frame);
      if (parts) {
        core::Image<uint8_t> labels(width, height, 1, metrics::kNoPartPredicted);
        for (const PixelCorrespondence& c : predicted) {
          const int32_t part = body->vertex_parts()[c.vertex];
          if (part >= 0 && part < kNumParts) labels(c.x, c.y) = static_cast<uint8_t>(part);
        }
        writer.WriteParts(f, labels);
        continue;
      }
      metrics::CorrespondenceImage image;
      image.canonical_m =
          core::Image<float>(width, height, 3, std::numeric_limits<float>::quiet_NaN());
      image.vertex_index = core::Image<uint32_t>(width, height, 1, metrics::kNoVertexPredicted);
      for (const PixelCorrespondence& c : predicted) {
        for (int k = 0; k < 3; ++k) image.canonical_m(c.x, c.y, k) = c.canonical_m[k];
        image.vertex_index(c.x, c.y) = c.vertex;
      }
      writer.WriteCorrespondences(f, image);
    }
  });
  writer.Commit();
  return {core::SecondsSince(start), frames};
}

}  // namespace

forest::ForestTags CorrespondenceForestTags(CorrespondenceObjective objective) {
  return {forest::DepthComparisonFeature::kTag,
          objective == CorrespondenceObjective::kMsig ? forest::MsigObjective::kTag
                                                      : forest::ShannonObjective::kTag,
          forest::ModesLeaf::kTag};
}

std::string_view CorrespondenceFormatName(CorrespondenceObjective objective) {
  return objective == CorrespondenceObjective::kMsig ? "posebench.msig_corr"
                                                     : "posebench.vitruvian_parts";
}

CorrespondenceForestModel TrainCorrespondenceForest(const scenes::HumanDataset& data,
                                                    const CanonicalBody& body,
                                                    CorrespondenceObjective objective,
                                                    const CorrespondenceForestOptions& options,
                                                    CorrespondenceTrainReport* report) {
  const std::string where = data.dataset().dir().string();
  const std::string_view name = CorrespondenceMethodName(objective);
  const int64_t frames = data.frames();
  if (frames < 1) throw core::Error::BadInput(where, core::StrCat(name, " needs at least 1 frame"));
  if (body.num_vertices() >= kMaxExactVertex)
    throw core::Error::BadInput(where,
                                core::StrCat("the ", body.name(), " body has too many vertices"));
  CorrespondenceTrainReport r;
  r.structure_frames = std::clamp<int64_t>(
      std::llround(static_cast<double>(frames) * options.structure_fraction), 1, frames);
  const CorrespondenceTrainingSet set =
      ReadCorrespondenceTrainingSet(data, body, frames, r.structure_frames,
                                    options.pixels_per_image, options.repopulate_pixels_per_image);
  r.structure_pixels = static_cast<int64_t>(set.structure.size());
  r.repopulation_pixels = static_cast<int64_t>(set.repopulation.size());
  if (set.structure.size() == 0)
    throw core::Error::BadInput(
        where, core::StrCat("no foreground pixels with correspondences in the first ",
                            r.structure_frames, " frame(s) to grow the trees on"));

  CorrespondenceForestModel model;
  model.objective = objective;
  model.options = options;
  model.max_offset_px_m = static_cast<float>(options.max_offset_m * set.fx_px);
  model.body = body.name();
  model.body_vertices = static_cast<uint32_t>(body.num_vertices());
  model.discretisation_points = static_cast<int>(body.kernel().num_points());
  const forest::DepthImageSamples structure_samples = Samples(set, set.structure);
  const forest::DepthComparisonFeature structure_feature(structure_samples,
                                                         PartFeatureOptions(model.max_offset_px_m));
  if (objective == CorrespondenceObjective::kMsig) {
    const forest::MsigObjective msig(set.structure.bins, body.kernel().matrix);
    model.forest = GrowStructure(structure_feature, msig, set.structure, options, &r.structure);
  } else {
    const forest::ShannonObjective parts(set.structure.parts, kNumParts);
    model.forest = GrowStructure(structure_feature, parts, set.structure, options, &r.structure);
  }

  const auto repopulate_start = core::SteadyClock::now();
  const forest::DepthImageSamples repopulation_samples = Samples(set, set.repopulation);
  const forest::DepthComparisonFeature repopulation_feature(
      repopulation_samples, PartFeatureOptions(model.max_offset_px_m));
  forest::ModesLeaf::Options modes;
  modes.top_k = 1;
  modes.bandwidth = options.mode_bandwidth_m;
  modes.reservoir_capacity = options.mode_reservoir;
  modes.max_iterations = options.mode_max_iterations;
  const forest::ModesLeaf leaf(set.repopulation.canonical_m, 3, modes);
  r.repopulate =
      forest::RepopulateLeaves(model.forest, repopulation_feature,
                               static_cast<int64_t>(set.repopulation.size()), leaf, options.seed);
  ProjectModesToVertices(body, model.forest);
  r.repopulate_s = core::SecondsSince(repopulate_start);

  core::Json meta = {{"format", CorrespondenceFormatName(objective)},
                     {"version", kCorrespondenceForestModelVersion},
                     {"options", CorrespondenceForestOptionsToJson(options)},
                     {"max_offset_px_m", model.max_offset_px_m},
                     {"body", model.body},
                     {"body_vertices", model.body_vertices},
                     {"discretisation_points", model.discretisation_points},
                     {"train_frames", frames},
                     {"structure_frames", r.structure_frames},
                     {"structure_pixels", r.structure_pixels},
                     {"repopulation_pixels", r.repopulation_pixels},
                     {"empty_leaves", r.repopulate.empty_leaves}};
  if (objective == CorrespondenceObjective::kMsig)
    meta["kernel"] = {{"points", body.kernel().num_points()},
                      {"sigma_m", body.kernel().options.sigma_m},
                      {"nonzeros", body.kernel().num_nonzeros()}};
  model.forest.metadata = meta.dump();
  if (report != nullptr) *report = r;
  return model;
}

std::unique_ptr<Method> MakeCorrespondenceForestMethod(CorrespondenceObjective objective,
                                                       std::string_view summary) {
  return std::make_unique<CorrespondenceForestMethod>(objective, summary);
}

}  // namespace posebench::methods::internal
