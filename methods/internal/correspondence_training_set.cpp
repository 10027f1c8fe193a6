#include "methods/internal/correspondence_training_set.h"

#include "core/error.h"
#include "core/strings.h"
#include "core/thread_pool.h"
#include "methods/internal/human_frames.h"
#include "methods/internal/parts_training_set.h"

namespace posebench::methods::internal {
namespace {

// The labelled sample of one frame with its correspondences appended to `out`.
void AddFramePixels(const scenes::HumanDataset& data, const CanonicalBody& body,
                    const scenes::HumanFrame& frame, int64_t f, const core::Image<float>& depth_m,
                    int count, CorrespondencePixels& out) {
  const LabelledPixels sample = SampleLabelledPixels(data, frame, f, depth_m, count);
  for (size_t i = 0; i < sample.pixels.size(); ++i) {
    const forest::PixelSample& p = sample.pixels[i];
    const uint32_t vertex = frame.vertex_index(p.x, p.y);
    if (vertex == scenes::kNoCorrespondence) continue;
    if (vertex >= body.num_vertices())
      throw core::Error::BadInput(
          data.dataset().dir().string(),
          core::StrCat("frame ", f, ": vertex index ", vertex, " outside the ", body.name(),
                       " body's ", body.num_vertices(), " vertices"));
    out.pixels.push_back(p);
    out.parts.push_back(sample.labels[i]);
    out.bins.push_back(static_cast<int32_t>(body.PointOfVertex(vertex)));
    for (int c = 0; c < 3; ++c) out.canonical_m.push_back(frame.correspondence(p.x, p.y, c));
  }
}

void Append(CorrespondencePixels& to, CorrespondencePixels& from) {
  to.pixels.insert(to.pixels.end(), from.pixels.begin(), from.pixels.end());
  to.parts.insert(to.parts.end(), from.parts.begin(), from.parts.end());
  to.bins.insert(to.bins.end(), from.bins.begin(), from.bins.end());
  to.canonical_m.insert(to.canonical_m.end(), from.canonical_m.begin(), from.canonical_m.end());
  from = {};
}

}  // namespace

CorrespondenceTrainingSet ReadCorrespondenceTrainingSet(
    const scenes::HumanDataset& data, const CanonicalBody& body, int64_t num_frames,
    int64_t structure_frames, int pixels_per_image, int repopulate_pixels_per_image) {
  const auto n = static_cast<size_t>(num_frames);
  CorrespondenceTrainingSet set;
  set.depth_m.resize(n);
  std::vector<CorrespondencePixels> structure(n), repopulation(n);
  core::ParallelFor(0, num_frames, 1, [&](int64_t b, int64_t e) {
    for (int64_t f = b; f < e; ++f) {
      const auto i = static_cast<size_t>(f);
      const scenes::HumanFrame frame =
          data.Read(f, {.depth = true, .parts = true, .mask = true, .correspondences = true});
      if (f == 0) set.fx_px = frame.camera.intrinsics.fx;
      set.depth_m[i] = SegmentedDepth(frame);
      if (f < structure_frames)
        AddFramePixels(data, body, frame, f, set.depth_m[i], pixels_per_image, structure[i]);
      AddFramePixels(data, body, frame, f, set.depth_m[i], repopulate_pixels_per_image,
                     repopulation[i]);
    }
  });
  for (size_t i = 0; i < n; ++i) {
    Append(set.structure, structure[i]);
    Append(set.repopulation, repopulation[i]);
  }
  return set;
}

}  // namespace posebench::methods::internal
