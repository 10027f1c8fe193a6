// Turns per-pixel visibility (depth and hit triangle, with or without barycentrics) into every
// requested G-buffer channel. Shared by all backends, so that nearest vertices, attributes, normals
// and shading are computed the same way whatever found the hit. Private to render/.
//
// Hit, HitWithoutBarycentrics and Miss may be called concurrently for different pixels; each call
// writes only its own pixel.
#pragma once

#include <algorithm>
#include <cstdint>
#include <cstring>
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
  // The same with the nearest vertex already known (it must be the triangle corner with the
  // largest barycentric weight, ties to the lower corner, as Hit computes it).
  void HitWithNearestVertex(int x, int y, float depth_m, uint32_t triangle, float b1, float b2,
                            uint32_t nearest_vertex) {
    const size_t i = static_cast<size_t>(y) * width_ + x;
    if (depth_ != nullptr) depth_[i] = depth_m;
    if (triangle_id_ != nullptr) triangle_id_[i] = triangle + 1;
    if (nearest_vertex_ != nullptr) nearest_vertex_[i] = nearest_vertex;
    if (needs_shading_) Shade(i, x, y, triangle, b1, b2);
  }
  // A 4x4 tile at (x0, y0) at once, from per-lane arrays in row-major order (lane = 4 row + col):
  // triangle_plus_1 is 0 for a miss. Lanes outside the image are ignored. Rows of depth, triangle
  // id and nearest vertex are copied four pixels at a time.
  void HitTile4x4(int x0, int y0, const float* depth_m, const uint32_t* triangle_plus_1,
                  const float* b1, const float* b2, const uint32_t* nearest_vertex) {
    const int columns = std::min(4, width_ - x0);
    const int rows = std::min(4, height_ - y0);
    for (int r = 0; r < rows; ++r) {
      const size_t i = static_cast<size_t>(y0 + r) * width_ + x0;
      const int lane = 4 * r;
      if (columns == 4) {
        if (depth_ != nullptr) std::memcpy(depth_ + i, depth_m + lane, 4 * sizeof(float));
        if (triangle_id_ != nullptr)
          std::memcpy(triangle_id_ + i, triangle_plus_1 + lane, 4 * sizeof(uint32_t));
        if (nearest_vertex_ != nullptr)
          std::memcpy(nearest_vertex_ + i, nearest_vertex + lane, 4 * sizeof(uint32_t));
      } else {
        for (int c = 0; c < columns; ++c) {
          if (depth_ != nullptr) depth_[i + c] = depth_m[lane + c];
          if (triangle_id_ != nullptr) triangle_id_[i + c] = triangle_plus_1[lane + c];
          if (nearest_vertex_ != nullptr) nearest_vertex_[i + c] = nearest_vertex[lane + c];
        }
      }
      if (needs_shading_) {
        for (int c = 0; c < columns; ++c) {
          const int l = lane + c;
          if (triangle_plus_1[l] == 0) {
            ShadeMiss(i + c);
          } else {
            Shade(i + c, x0 + c, y0 + r, triangle_plus_1[l] - 1, b1[l], b2[l]);
          }
        }
      }
    }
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
