#include "render/internal/sensor_support.h"

#include "core/error.h"
#include "core/strings.h"

namespace posebench::render::internal {

core::Rng RowRng(uint64_t seed, uint64_t frame, uint64_t purpose, int row) {
  return core::Rng::ForItem(
      seed, core::RngStream::kSensorNoise,
      core::HashCombine(core::HashCombine(frame, purpose), static_cast<uint64_t>(row)));
}

GBuffer RenderIdeal(Renderer& renderer, const core::Camera& camera, bool normals) {
  RenderRequest request;
  request.buffers.triangle_id = false;
  request.buffers.normal = normals;
  GBuffer g;
  renderer.Render(camera, request, g);
  return g;
}

void CheckIdeal(const GBuffer& ideal, const core::Camera& camera, bool normals,
                std::string_view sensor) {
  const int w = camera.intrinsics.width, h = camera.intrinsics.height;
  const bool depth_ok =
      ideal.depth_m.width() == w && ideal.depth_m.height() == h && ideal.depth_m.channels() == 1;
  const bool normals_ok =
      !normals || (ideal.normal_camera.width() == w && ideal.normal_camera.height() == h &&
                   ideal.normal_camera.channels() == 3);
  if (!depth_ok || !normals_ok) {
    throw core::Error::Internal(core::StrCat("sensor ", sensor, ": CaptureFrom needs the ", w, "x",
                                             h, " depth", normals ? " and normal" : "",
                                             " buffers of the camera's render"));
  }
}

}  // namespace posebench::render::internal
