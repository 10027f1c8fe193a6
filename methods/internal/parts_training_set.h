// The training frames of `shotton_parts`, each read once: per frame the segmented depth image the
// forest probes, the labelled pixels it trains on (Shotton et al. 2011: a few thousand sampled
// per image, each labelled with its body part) and the joints' offsets from the foreground
// centroid that the missing-joint fallback averages.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "core/image.h"
#include "forest/features.h"
#include "methods/internal/human_frames.h"
#include "methods/joint_proposals.h"
#include "scenes/human_dataset.h"

namespace posebench::methods::internal {

using JointOffsets = std::array<Eigen::Vector3d, kNumJoints>;

struct PartsTrainingSet {
  double fx_px = 0.0;                       // Focal length of frame 0's camera.
  std::vector<core::Image<float>> depth_m;  // Segmented depth of each frame.
  std::vector<forest::PixelSample> pixels;  // Labelled pixels of every frame, in frame order.
  std::vector<int32_t> labels;              // Their parts, 0..kNumParts-1.
  // Mean over frames with a foreground of each joint's offset from the foreground centroid (m).
  JointOffsets mean_joint_offsets_m;
};

// Reads frames [0, num_frames) of `data` (depth, parts and mask, once each, in parallel) into a
// training set; identical for any thread count.
PartsTrainingSet ReadPartsTrainingSet(const scenes::HumanDataset& data, int64_t num_frames,
                                      int pixels_per_image);

// The steps of one frame. The dataset's deterministic foreground sample of up to `count` pixels
// (scenes/pixel_sampling.h, on the frame's mask), keeping those with a part label and a segmented
// depth; PixelSample::image is the frame index.
struct LabelledPixels {
  std::vector<forest::PixelSample> pixels;
  std::vector<int32_t> labels;
};
LabelledPixels SampleLabelledPixels(const scenes::HumanDataset& data,
                                    const scenes::HumanFrame& frame, int64_t frame_index,
                                    const core::Image<float>& depth_m, int count);
// Each joint minus the foreground centroid; nullopt without foreground.
std::optional<JointOffsets> JointOffsetsFromCentroid(const scenes::HumanFrame& frame,
                                                     const Foreground& fg);
// The mean of the frames' offsets, summed in frame order; zero when no frame has any.
JointOffsets MeanJointOffsets(std::span<const std::optional<JointOffsets>> frame_offsets);

}  // namespace posebench::methods::internal
