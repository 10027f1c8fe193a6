// The correspondence forests of the MSIG paper §5.1.1 (after Taylor et al. 2012, "The Vitruvian
// manifold"): depth-comparison trees whose structure is grown with the PARTS objective (Shannon
// entropy of the 31 body parts, `vitruvian_parts`) or the MSIG objective (Eq. 11-14 on the
// canonical body's V'-point discretisation with the geodesic kernel of Eq. 9-10, `msig_corr`),
// then repopulated from a larger set of pixels with mean-shift modes of their Vitruvian-embedding
// points, the strongest mode of each leaf projected in advance to its nearest base-mesh vertex
// (§4.3). A pixel's correspondence is the most confident leaf mode over the trees (§4.3).
// Model file: a forest model file (forest/model_file.h) whose metadata holds the method's format
// name ("posebench.vitruvian_parts" or "posebench.msig_corr"), version, options and body.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "core/json.h"
#include "forest/features.h"
#include "forest/forest.h"
#include "methods/correspondence_forest_options.h"
#include "scenes/human_dataset.h"

namespace posebench::methods {

inline constexpr int kCorrespondenceForestModelVersion = 1;

// What grows the tree structure.
enum class CorrespondenceObjective {
  kParts,  // Shannon entropy of the body-part distribution (Shotton 2011): `vitruvian_parts`.
  kMsig,   // MSIG entropy on the body surface (MSIG paper Eq. 14): `msig_corr`.
};
// "vitruvian_parts" or "msig_corr".
std::string_view CorrespondenceMethodName(CorrespondenceObjective objective);

// Floats per leaf: the weight of the leaf's strongest mode (the fraction of the leaf's reservoir
// in it; 0: no pixel reached the leaf), its base-mesh vertex, and that vertex's rest-pose
// (Vitruvian) position x, y, z in metres. This is forest::ModesLeaf's layout for one mode of
// dimension 4 (vertex, x, y, z).
inline constexpr int kCorrespondenceLeafSize = 5;

// A loaded model.
struct CorrespondenceForestModel {
  forest::Forest<forest::DepthComparisonFeature::Params> forest;
  CorrespondenceObjective objective = CorrespondenceObjective::kParts;
  CorrespondenceForestOptions options;
  float max_offset_px_m = 0.0f;  // The feature's probe range (options.max_offset_m * fx).
  std::string body;              // The canonical body the vertices index ("makehuman", "capsule").
  uint32_t body_vertices = 0;
  int discretisation_points = 0;  // V' of the training set's body (CanonicalBody::Load).
};

// Loads a model of the method training with `objective`; a bad-input Error naming the file for
// any other file (another method's model included) or a damaged one.
CorrespondenceForestModel LoadCorrespondenceForestModel(const std::filesystem::path& path,
                                                        CorrespondenceObjective objective);
// The two halves of LoadCorrespondenceForestModel, for a method whose model file wraps the
// forest's metadata in its own (the fitting methods): the forest of a model file with the
// objective's tags, its metadata not read; and the model of such a forest with `meta`, the
// metadata object the correspondence methods write. Bad-input Errors name `where`.
forest::Forest<forest::DepthComparisonFeature::Params> LoadCorrespondenceForest(
    const std::filesystem::path& path, CorrespondenceObjective objective);
CorrespondenceForestModel CorrespondenceForestModelFromForest(
    forest::Forest<forest::DepthComparisonFeature::Params> forest,
    CorrespondenceObjective objective, const core::Json& meta, std::string_view where);

// One foreground pixel's predicted correspondence.
struct PixelCorrespondence {
  uint16_t x = 0, y = 0;        // Image coordinates.
  uint32_t vertex = 0;          // Base-mesh vertex of the model's canonical body.
  float confidence = 0.0f;      // Weight of the chosen leaf mode, in (0, 1].
  Eigen::Vector3f canonical_m;  // The vertex's rest-pose (Vitruvian) position, body frame.
  Eigen::Vector3d point_m;      // The pixel back-projected with its depth, camera frame.
};

// The correspondences of one frame (read with at least depth and mask): every foreground pixel
// (mask != 0 with a valid depth) goes down every tree and takes the mode of largest weight over
// the trees (ties: the first tree), in raster order; pixels whose every leaf is empty are left
// out. Deterministic; runs on the thread pool.
std::vector<PixelCorrespondence> PredictFrameCorrespondences(const CorrespondenceForestModel& model,
                                                             const scenes::HumanFrame& frame);

}  // namespace posebench::methods
