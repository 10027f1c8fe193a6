// The training frames of the correspondence forests (methods/correspondence_forest.h), each read
// once: the segmented depth image the forest probes, the pixels that grow the tree structure
// (from the first frames) and the larger set that repopulates the leaves (every frame), each
// with its body part, its canonical-body point (Vitruvian embedding, metres) and that point's
// MSIG discretisation bin alpha(u) (MSIG paper Eq. 13).
#pragma once

#include <cstdint>
#include <vector>

#include "core/image.h"
#include "forest/features.h"
#include "methods/canonical_body.h"
#include "scenes/human_dataset.h"

namespace posebench::methods::internal {

// Pixels with their targets, in frame order; PixelSample::image is the frame index.
struct CorrespondencePixels {
  std::vector<forest::PixelSample> pixels;
  std::vector<int32_t> parts;      // 0..kNumParts-1 (the PARTS objective's classes).
  std::vector<int32_t> bins;       // alpha(u) in [0, V') (the MSIG objective's bins).
  std::vector<float> canonical_m;  // 3 per pixel: the Vitruvian point (the leaves' targets).
  size_t size() const { return pixels.size(); }
};

struct CorrespondenceTrainingSet {
  double fx_px = 0.0;                       // Focal length of frame 0's camera.
  std::vector<core::Image<float>> depth_m;  // Segmented depth of each frame.
  CorrespondencePixels structure;           // Up to pixels_per_image of frames [0, structure).
  CorrespondencePixels repopulation;        // Up to repopulate_pixels_per_image of every frame.
};

// Reads frames [0, num_frames) of `data` (depth, parts, mask and correspondences, once each, in
// parallel): the dataset's deterministic foreground samples (scenes/pixel_sampling.h) keeping the
// pixels with a part, a segmented depth and a correspondence. A vertex index outside `body` is a
// bad-input Error naming the frame. Identical for any thread count.
CorrespondenceTrainingSet ReadCorrespondenceTrainingSet(
    const scenes::HumanDataset& data, const CanonicalBody& body, int64_t num_frames,
    int64_t structure_frames, int pixels_per_image, int repopulate_pixels_per_image);

}  // namespace posebench::methods::internal
