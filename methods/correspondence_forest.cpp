#include "methods/correspondence_forest.h"

#include <cmath>

#include "core/error.h"
#include "core/json.h"
#include "core/strings.h"
#include "forest/leaves.h"
#include "forest/model_file.h"
#include "forest/objectives.h"
#include "methods/internal/correspondence_forest_tags.h"
#include "methods/internal/human_frames.h"
#include "methods/internal/part_forest.h"

namespace posebench::methods {
namespace {

using Params = forest::DepthComparisonFeature::Params;

// Every leaf empty (weight 0) or a finite weight in (0, 1] with an existing vertex and a finite
// position.
void CheckLeaves(const CorrespondenceForestModel& model, const std::string& where) {
  for (const auto& tree : model.forest.trees)
    for (size_t k = 0; k + kCorrespondenceLeafSize <= tree.leaf_data.size();
         k += kCorrespondenceLeafSize) {
      const float* leaf = tree.leaf_data.data() + k;
      if (leaf[0] == 0.0f) continue;
      const float vertex = leaf[1];
      if (!(leaf[0] > 0.0f && leaf[0] <= 1.0f) || !(vertex >= 0.0f) ||
          vertex >= static_cast<float>(model.body_vertices) || vertex != std::floor(vertex) ||
          !std::isfinite(leaf[2]) || !std::isfinite(leaf[3]) || !std::isfinite(leaf[4]))
        throw core::Error::BadInput(where, "leaf modes out of range for the body");
    }
}

}  // namespace

std::string_view CorrespondenceMethodName(CorrespondenceObjective objective) {
  return objective == CorrespondenceObjective::kMsig ? "msig_corr" : "vitruvian_parts";
}

forest::Forest<Params> LoadCorrespondenceForest(const std::filesystem::path& path,
                                                CorrespondenceObjective objective) {
  return forest::LoadForest<Params>(path, internal::CorrespondenceForestTags(objective),
                                    [](const Params& p) {
                                      return std::isfinite(p.u_x) && std::isfinite(p.u_y) &&
                                             std::isfinite(p.v_x) && std::isfinite(p.v_y);
                                    });
}

CorrespondenceForestModel LoadCorrespondenceForestModel(const std::filesystem::path& path,
                                                        CorrespondenceObjective objective) {
  forest::Forest<Params> forest = LoadCorrespondenceForest(path, objective);
  const core::Json meta = core::ParseJson(forest.metadata, path.string());
  return CorrespondenceForestModelFromForest(std::move(forest), objective, meta, path.string());
}

CorrespondenceForestModel CorrespondenceForestModelFromForest(forest::Forest<Params> forest,
                                                              CorrespondenceObjective objective,
                                                              const core::Json& meta,
                                                              std::string_view where_view) {
  const std::string where(where_view);
  const std::string_view name = CorrespondenceMethodName(objective);
  CorrespondenceForestModel model;
  model.objective = objective;
  model.forest = std::move(forest);
  if (model.forest.leaf_size != kCorrespondenceLeafSize)
    throw core::Error::BadInput(where, "leaves do not hold a projected correspondence mode");
  if (!meta.is_object() ||
      meta.value("format", "") != internal::CorrespondenceFormatName(objective))
    throw core::Error::BadInput(where, core::StrCat("not a ", name, " model (metadata format)"));
  if (meta.value("version", 0) != kCorrespondenceForestModelVersion)
    throw core::Error::BadInput(
        where, core::StrCat(name, " model version ", meta.value("version", 0), ", expected ",
                            kCorrespondenceForestModelVersion));
  try {
    model.options = CorrespondenceForestOptionsFromJson(meta.at("options"),
                                                        core::StrCat(where, ": metadata options"));
    model.max_offset_px_m = meta.at("max_offset_px_m").get<float>();
    model.body = meta.at("body").get<std::string>();
    model.body_vertices = meta.at("body_vertices").get<uint32_t>();
    model.discretisation_points = meta.at("discretisation_points").get<int>();
  } catch (const core::Json::exception& e) {
    throw core::Error::BadInput(where, core::StrCat("metadata: ", e.what()));
  }
  if (!(model.max_offset_px_m > 0.0f) || !std::isfinite(model.max_offset_px_m))
    throw core::Error::BadInput(where, "metadata: max_offset_px_m out of range");
  if (model.discretisation_points < 1)
    throw core::Error::BadInput(where, "metadata: discretisation_points out of range");
  CheckLeaves(model, where);
  return model;
}

std::vector<PixelCorrespondence> PredictFrameCorrespondences(const CorrespondenceForestModel& model,
                                                             const scenes::HumanFrame& frame) {
  const internal::Foreground fg = internal::ExtractForeground(frame);
  forest::DepthImageSamples samples;
  samples.depth_m.push_back(fg.depth_m.view());
  samples.pixels = fg.pixels;
  const forest::DepthComparisonFeature feature(samples,
                                               internal::PartFeatureOptions(model.max_offset_px_m));
  const auto num_trees = static_cast<int64_t>(model.forest.trees.size());
  const auto n = static_cast<int64_t>(fg.pixels.size());
  std::vector<float> leaves(static_cast<size_t>(n * num_trees * kCorrespondenceLeafSize));
  forest::PredictPooled(model.forest, feature, n, leaves);
  std::vector<PixelCorrespondence> out;
  for (int64_t i = 0; i < n; ++i) {
    const float* best = nullptr;
    for (int64_t t = 0; t < num_trees; ++t) {
      const float* leaf = leaves.data() + (i * num_trees + t) * kCorrespondenceLeafSize;
      if (leaf[0] > 0.0f && (best == nullptr || leaf[0] > best[0])) best = leaf;
    }
    if (best == nullptr) continue;
    PixelCorrespondence& c = out.emplace_back();
    c.x = fg.pixels[static_cast<size_t>(i)].x;
    c.y = fg.pixels[static_cast<size_t>(i)].y;
    c.confidence = best[0];
    c.vertex = static_cast<uint32_t>(best[1]);
    c.canonical_m = Eigen::Vector3f(best[2], best[3], best[4]);
    c.point_m = fg.points_m[static_cast<size_t>(i)];
  }
  return out;
}

}  // namespace posebench::methods
