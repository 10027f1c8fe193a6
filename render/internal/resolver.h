// Turns per-pixel visibility (depth and hit triangle, with or without barycentrics) into every
// requested G-buffer channel. Shared by all backends, so that nearest vertices, attributes, normals
// and shading are computed the same way whatever found the hit. Private to render/.
//
// Hit, HitWithoutBarycentrics and Miss may be called concurrently for different pixels; each call
// writes only its own pixel.
#pragma once

#include <array>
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
  // A whole 4x4 tile at (x0, y0) from a ray packet (lane = 4 * row + column): lane l hit scene
  // triangle prim[l] at depth t[l] and barycentrics (u[l], v[l]) if geom[l] != miss_geom, else
  // nothing. Writes exactly what Hit / Miss write for each pixel. Tiles that lie wholly inside the
  // image and need no shading (depth, triangle id, nearest vertex: the benchmark's buffers) take a
  // path with one loop per buffer and no per-pixel checks; the others go pixel by pixel.
  void Tile4x4(int x0, int y0, const float* t, const uint32_t* geom, uint32_t miss_geom,
               const uint32_t* prim, const float* u, const float* v) {
    if (needs_shading_ || x0 + 4 > width_ || y0 + 4 > height_) {
      for (int lane = 0; lane < 16; ++lane) {
        const int x = x0 + (lane & 3);
        const int y = y0 + (lane >> 2);
        if (x >= width_ || y >= height_) continue;
        if (geom[lane] == miss_geom) {
          Miss(x, y);
        } else {
          Hit(x, y, t[lane], prim[lane], u[lane], v[lane]);
        }
      }
      return;
    }
    // Locals, so that the stores below cannot make the compiler reload the members.
    const size_t width = static_cast<size_t>(width_);
    const size_t base = static_cast<size_t>(y0) * width + static_cast<size_t>(x0);
    if (float* depth = depth_; depth != nullptr) {
      for (int r = 0; r < 4; ++r)
        for (int c = 0; c < 4; ++c)
          depth[base + r * width + c] = geom[4 * r + c] != miss_geom ? t[4 * r + c] : 0.0f;
    }
    if (uint32_t* ids = triangle_id_; ids != nullptr) {
      for (int r = 0; r < 4; ++r)
        for (int c = 0; c < 4; ++c)
          ids[base + r * width + c] = geom[4 * r + c] != miss_geom ? prim[4 * r + c] + 1 : 0u;
    }
    if (uint32_t* nearest = nearest_vertex_; nearest != nullptr) {
      const uint32_t* triangles = triangles_;
      for (int r = 0; r < 4; ++r) {
        for (int c = 0; c < 4; ++c) {
          const int lane = 4 * r + c;
          uint32_t vertex = kNoVertex;
          if (geom[lane] != miss_geom) {
            // As in Hit: the largest barycentric weight, ties to the lower corner.
            const float b1 = u[lane];
            const float b2 = v[lane];
            const float b0 = 1.0f - b1 - b2;
            const int corner = b0 >= b1 ? (b0 >= b2 ? 0 : 2) : (b1 >= b2 ? 1 : 2);
            vertex = triangles[3 * static_cast<size_t>(prim[lane]) + static_cast<size_t>(corner)];
          }
          nearest[base + r * width + c] = vertex;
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
  // Each column's and row's viewing-ray x and y at z = 1, for shading.
  std::vector<float> ray_x_, ray_y_;
  std::array<uint8_t, 3> background_rgb_{};  // request.background_rgb as bytes.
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
