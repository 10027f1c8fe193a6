// Exact silhouettes of triangle meshes: the pixels whose centre lies inside a projected triangle,
// which are exactly the pixels whose centre ray hits the mesh as the renderers sample them. For
// unoccluded object masks (BOP's mask/ and bbox_obj) without a render.
#pragma once

#include <array>
#include <cstdint>
#include <span>

#include <Eigen/Core>

#include "core/camera.h"
#include "core/image.h"
#include "core/mesh.h"

namespace posebench::render {

// What RasterizeSilhouette set: the pixel count inside the image and the bounding box of the whole
// silhouette, also beyond the image border (BOP's bbox_obj includes the truncated part), searched
// within the image enlarged by its size on each side.
struct Silhouette {
  int64_t px_count = 0;
  std::array<int, 4> bbox = {-1, -1, -1, -1};  // x, y, w, h as bop_toolkit (w = x_max - x_min).
  // The pixels of the mask that were set lie in rows [row_begin, row_end) and columns
  // [col_begin, col_end) (empty when none was).
  int row_begin = 0, row_end = 0, col_begin = 0, col_end = 0;
};

// Sets the silhouette's pixels of `mask` (k's size, one channel, all 0 on entry) to 255; callers
// reuse one mask for many meshes, clearing the returned rows and columns after use. `p_camera`
// holds the mesh's vertices in the camera frame; every vertex should be in front of the camera
// (triangles with a vertex at z <= 0 are skipped). A pixel centre on a triangle's edge is inside.
Silhouette RasterizeSilhouette(std::span<const Eigen::Vector3d> p_camera,
                               std::span<const core::TriangleMesh::Triangle> triangles,
                               const core::PinholeIntrinsics& k, core::Image<uint8_t>& mask);

}  // namespace posebench::render
