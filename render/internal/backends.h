// The backend constructors behind CreateRenderer. Private to render/.
#pragma once

#include <memory>
#include <string>
#include <string_view>

#include "render/renderer.h"

namespace posebench::render::internal {

std::unique_ptr<Renderer> CreateEmbreeRenderer(const RendererOptions& options);
// backend is "osmesa" or "egl": loads libposebench_render_<backend>.so (see render/gl/).
std::unique_ptr<Renderer> CreateGlRenderer(std::string_view backend,
                                           const RendererOptions& options);

}  // namespace posebench::render::internal

namespace posebench::render::internal {

// The reference for the benchmark: casts the primary ray of every pixel with rtcIntersect16 on a
// static BVH over `meshes` (built once in the constructor), keeping only each ray's hit distance,
// on the default thread pool.
class RawRaycaster {
 public:
  explicit RawRaycaster(std::span<const core::TriangleMesh> meshes);
  ~RawRaycaster();
  RawRaycaster(const RawRaycaster&) = delete;
  RawRaycaster& operator=(const RawRaycaster&) = delete;
  // Casts `frames` images from `camera`, one after another, each image's rows of tiles in
  // parallel; returns the seconds taken.
  double TimeFrames(const core::Camera& camera, int frames);
  // The same, but whole images in parallel: each pool thread casts every ray of the images it
  // takes (the frame-parallel mode of the benchmark).
  double TimeFramesInParallel(const core::Camera& camera, int frames);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace posebench::render::internal
