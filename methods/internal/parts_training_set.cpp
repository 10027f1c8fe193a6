#include "methods/internal/parts_training_set.h"

#include "core/thread_pool.h"
#include "scenes/pixel_sampling.h"

namespace posebench::methods::internal {

LabelledPixels SampleLabelledPixels(const scenes::HumanDataset& data,
                                    const scenes::HumanFrame& frame, int64_t frame_index,
                                    const core::Image<float>& depth_m, int count) {
  // The same sample HumanDataset::SamplePixels draws, from the mask already read.
  const std::vector<scenes::PixelCoord> sample = scenes::SampleForegroundPixels(
      frame.mask.view(), count, data.dataset().manifest().seed, frame_index);
  LabelledPixels out;
  for (const scenes::PixelCoord& p : sample) {
    const uint8_t part = frame.parts(p.x, p.y);
    if (part >= kNumParts || depth_m(p.x, p.y) <= 0.0f) continue;
    out.pixels.push_back({static_cast<uint32_t>(frame_index), static_cast<uint16_t>(p.x),
                          static_cast<uint16_t>(p.y)});
    out.labels.push_back(part);
  }
  return out;
}

std::optional<JointOffsets> JointOffsetsFromCentroid(const scenes::HumanFrame& frame,
                                                     const Foreground& fg) {
  Eigen::Vector3d centroid;
  if (!ForegroundCentroid(fg, &centroid)) return std::nullopt;
  JointOffsets offsets;
  for (int j = 0; j < kNumJoints; ++j)
    offsets[static_cast<size_t>(j)] = frame.joints_camera_m[static_cast<size_t>(j)] - centroid;
  return offsets;
}

JointOffsets MeanJointOffsets(std::span<const std::optional<JointOffsets>> frame_offsets) {
  JointOffsets mean;
  mean.fill(Eigen::Vector3d::Zero());
  int64_t count = 0;
  for (const std::optional<JointOffsets>& offsets : frame_offsets) {
    if (!offsets) continue;
    ++count;
    for (int j = 0; j < kNumJoints; ++j)
      mean[static_cast<size_t>(j)] += (*offsets)[static_cast<size_t>(j)];
  }
  if (count > 0)
    for (Eigen::Vector3d& m : mean) m /= static_cast<double>(count);
  return mean;
}

PartsTrainingSet ReadPartsTrainingSet(const scenes::HumanDataset& data, int64_t num_frames,
                                      int pixels_per_image) {
  const auto n = static_cast<size_t>(num_frames);
  PartsTrainingSet set;
  set.depth_m.resize(n);
  std::vector<LabelledPixels> frame_pixels(n);
  std::vector<std::optional<JointOffsets>> frame_offsets(n);
  core::ParallelFor(0, num_frames, 1, [&](int64_t b, int64_t e) {
    for (int64_t f = b; f < e; ++f) {
      const auto i = static_cast<size_t>(f);
      const scenes::HumanFrame frame = data.Read(f, {.depth = true, .parts = true, .mask = true});
      Foreground fg = ExtractForeground(frame);
      if (f == 0) set.fx_px = frame.camera.intrinsics.fx;
      frame_pixels[i] = SampleLabelledPixels(data, frame, f, fg.depth_m, pixels_per_image);
      frame_offsets[i] = JointOffsetsFromCentroid(frame, fg);
      set.depth_m[i] = std::move(fg.depth_m);
    }
  });
  for (LabelledPixels& p : frame_pixels) {
    set.pixels.insert(set.pixels.end(), p.pixels.begin(), p.pixels.end());
    set.labels.insert(set.labels.end(), p.labels.begin(), p.labels.end());
    p = {};
  }
  set.mean_joint_offsets_m = MeanJointOffsets(frame_offsets);
  return set;
}

}  // namespace posebench::methods::internal
