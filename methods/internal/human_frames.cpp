#include "methods/internal/human_frames.h"

namespace posebench::methods::internal {

core::Image<float> SegmentedDepth(const scenes::HumanFrame& frame) {
  const int w = frame.depth_m.width(), h = frame.depth_m.height();
  core::Image<float> depth(w, h, 1, 0.0f);
  const bool has_mask = frame.mask.width() == w && frame.mask.height() == h;
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const float d = frame.depth_m(x, y);
      if ((!has_mask || frame.mask(x, y) != 0) && d > 0.0f && std::isfinite(d)) depth(x, y) = d;
    }
  }
  return depth;
}

Foreground ExtractForeground(const scenes::HumanFrame& frame) {
  Foreground fg;
  fg.depth_m = SegmentedDepth(frame);
  for (int y = 0; y < fg.depth_m.height(); ++y) {
    for (int x = 0; x < fg.depth_m.width(); ++x) {
      const float d = fg.depth_m(x, y);
      if (d <= 0.0f) continue;
      fg.pixels.push_back({0, static_cast<uint16_t>(x), static_cast<uint16_t>(y)});
      fg.points_m.push_back(frame.camera.intrinsics.Unproject(Eigen::Vector2d(x, y), d));
    }
  }
  return fg;
}

bool ForegroundCentroid(const Foreground& fg, Eigen::Vector3d* centroid_m) {
  if (fg.points_m.empty()) return false;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& p : fg.points_m) sum += p;
  *centroid_m = sum / static_cast<double>(fg.points_m.size());
  return true;
}

}  // namespace posebench::methods::internal
