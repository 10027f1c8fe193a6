// The object_rgbd table: a textured square at z = 0 facing +z, and its tileable procedural texture
// (wood grain, checker, cloth or stone) drawn per scene.
#pragma once

#include <cstdint>
#include <memory>

#include "core/image.h"
#include "core/mesh.h"

namespace posebench::scenes::internal {

// The texture of scene `frame`: RGB 8-bit, `size_px` square, tileable, from
// Rng(seed, kTexture, frame).
std::shared_ptr<const core::Image<uint8_t>> MakeTableTexture(uint64_t seed, int64_t frame,
                                                             int size_px);

// The table: a `size_m` square at z = 0 facing +z, the texture repeated every `period_m`.
core::TriangleMesh MakeTable(double size_m, double period_m,
                             std::shared_ptr<const core::Image<uint8_t>> texture);

}  // namespace posebench::scenes::internal
