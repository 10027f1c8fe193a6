// Turns per-pixel visibility (depth and hit triangle, with or without barycentrics) into every
// requested G-buffer channel. Shared by all backends, so that nearest vertices, attributes, normals
// and shading are computed the same way whatever found the hit. Private to render/.
//
// Hit, HitWithoutBarycentrics and Miss may be called concurrently for different pixels; each call
// writes only its own pixel.
#pragma once

#include <cstdint>
#include <vector>

#include "core/camera.h"
#include "render/internal/scene_data.h"
#include "render/renderer.h"

namespace posebench::render::internal {

class Resolver {
 public:
  // Allocates the requested buffers of `out` (reusing those of the right size) and empties the
  // others. `scene` must have fresh normals if normals or RGB are requested.
  Resolver(const SceneData& scene, const core::Camera& camera, const RenderRequest& request,
           GBuffer& out);

  int width() const { return width_; }
  int height() const { return height_; }

  // Pixel (x, y) sees scene triangle `triangle` (0-based) at depth_m, at barycentrics (b1, b2).
  // Depth, triangle id and nearest vertex are written inline (the benchmark's and most datasets'
  // buffers); everything else goes through Shade.
  void Hit(int x, int y, float depth_m, uint32_t triangle, float b1, float b2) {
    const size_t i = static_cast<size_t>(y) * width_ + x;
    if (depth_ != nullptr) depth_[i] = depth_m;
    if (triangle_id_ != nullptr) triangle_id_[i] = triangle + 1;
    if (nearest_vertex_ != nullptr) {
      // Nearest vertex = largest barycentric weight; ties go to the lower corner.
      const float b0 = 1.0f - b1 - b2;
      const int corner = b0 >= b1 ? (b0 >= b2 ? 0 : 2) : (b1 >= b2 ? 1 : 2);
      nearest_vertex_[i] = triangles_[3 * static_cast<size_t>(triangle) + corner];
    }
    if (needs_shading_) Shade(i, x, y, triangle, b1, b2);
  }
  // The same for backends that only know depth and triangle: the barycentrics come from the
  // intersection of the pixel's ray with the triangle's plane.
  void HitWithoutBarycentrics(int x, int y, float depth_m, uint32_t triangle);
  void Miss(int x, int y) {
    const size_t i = static_cast<size_t>(y) * width_ + x;
    if (depth_ != nullptr) depth_[i] = 0.0f;
    if (triangle_id_ != nullptr) triangle_id_[i] = 0;
    if (nearest_vertex_ != nullptr) nearest_vertex_[i] = kNoVertex;
    if (needs_shading_) ShadeMiss(i);
  }

 private:
  void Shade(size_t i, int x, int y, uint32_t triangle, float b1, float b2);
  void ShadeMiss(size_t i);

  const SceneData& scene_;
  const RenderRequest& request_;
  int width_ = 0;
  int height_ = 0;
  bool needs_barycentrics_ = false;
  bool needs_shading_ = false;  // Anything beyond depth, triangle id and nearest vertex.
  const uint32_t* triangles_ = nullptr;
  Eigen::Matrix3f R_camera_from_world_;
  Eigen::Vector3f camera_centre_world_;
  Eigen::Matrix3f R_world_from_camera_;
  core::PinholeIntrinsics intrinsics_;
  Eigen::Vector3f light_camera_;
  float* depth_ = nullptr;
  uint32_t* triangle_id_ = nullptr;
  float* barycentrics_ = nullptr;
  uint32_t* nearest_vertex_ = nullptr;
  float* normal_ = nullptr;
  uint8_t* rgb_ = nullptr;
  struct FloatOutput {
    const core::VertexFloatAttribute* attribute;
    float* pixels;
  };
  struct IntOutput {
    const std::vector<int32_t>* values;
    int32_t* pixels;
  };
  std::vector<FloatOutput> float_outputs_;
  std::vector<IntOutput> int_outputs_;
};

}  // namespace posebench::render::internal
