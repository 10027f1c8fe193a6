// Preview pictures for docs and debugging (bodymodels does not depend on render/): a z-buffered
// orthographic triangle rasteriser with per-vertex colours and simple Lambert shading, plus discs
// and lines drawn on top. Images are 8-bit RGB.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "core/image.h"
#include "core/mesh.h"

namespace posebench::bodymodels::internal {

class PreviewCanvas {
 public:
  PreviewCanvas(int width, int height, Eigen::Vector3f background = Eigen::Vector3f(1, 1, 1));

  // Orthographic view: pixel = offset_px + scale_px_per_m * (x_view, -y_view), x_view, y_view,
  // z_view = rotation * p; larger z_view is nearer the viewer.
  void DrawMesh(const core::TriangleMesh& mesh, const std::vector<Eigen::Vector3f>& vertex_rgb,
                const Eigen::Matrix3f& rotation, float scale_px_per_m, Eigen::Vector2f offset_px);
  void DrawDisc(const Eigen::Vector3f& p, const Eigen::Matrix3f& rotation, float scale_px_per_m,
                Eigen::Vector2f offset_px, float radius_px, const Eigen::Vector3f& rgb);
  void DrawLine(const Eigen::Vector3f& a, const Eigen::Vector3f& b, const Eigen::Matrix3f& rotation,
                float scale_px_per_m, Eigen::Vector2f offset_px, const Eigen::Vector3f& rgb);

  const core::Image<uint8_t>& image() const { return image_; }

 private:
  Eigen::Vector2f Project(const Eigen::Vector3f& p, const Eigen::Matrix3f& rotation, float scale,
                          Eigen::Vector2f offset) const;
  core::Image<uint8_t> image_;
  std::vector<float> depth_;
};

// Rotation of the front view (looking at the body from +z: the body's left is on the image's right)
// and the back view (from -z).
Eigen::Matrix3f FrontView();
Eigen::Matrix3f BackView();

// A colour ramp from blue (0) through green and yellow to red (1).
Eigen::Vector3f HeatColour(float t);
// A distinct colour for label k.
Eigen::Vector3f LabelColour(int k);

}  // namespace posebench::bodymodels::internal
