// Micro-benchmarks of the render hot paths on the MakeHuman mesh at 320x240: raw rtcIntersect16
// (the reference), the Embree backend with and without a per-frame refit, with shading (RGB and
// normals), and the GL backends.
#include <cmath>

#include <benchmark/benchmark.h>

#include "core/data_paths.h"
#include "core/mesh_io.h"
#include "render/internal/backends.h"
#include "render/renderer.h"
#include "render/shapes.h"

namespace posebench::render {
namespace {

const core::TriangleMesh& Body() {
  static const core::TriangleMesh body = core::LoadMesh(core::RequireDataFile("makehuman"));
  return body;
}

core::Camera BodyCamera() {
  const Eigen::AlignedBox3f b = Body().Bounds();
  const Eigen::Vector3d chest(b.center().x(), b.min().y() + 0.7 * (b.max().y() - b.min().y()),
                              b.center().z());
  return OrbitCamera({262.5, 262.5, 159.5, 119.5, 320, 240}, chest, 1.1, 0.0);
}

void BM_RawRaycast(benchmark::State& state) {
  const core::Camera camera = BodyCamera();
  internal::RawRaycaster raw({&Body(), 1});
  for (auto _ : state) raw.TimeFrames(camera, 1);
}
BENCHMARK(BM_RawRaycast)->Unit(benchmark::kMillisecond);

void RenderLoop(benchmark::State& state, const char* backend, bool move) {
  auto renderer = CreateRenderer(backend);
  renderer->SetScene({&Body(), 1});
  std::vector<Eigen::Vector3f> moved = Body().positions;
  RenderRequest request;
  request.buffers.nearest_vertex = true;
  GBuffer g;
  const core::Camera camera = BodyCamera();
  renderer->Render(camera, request, g);
  int frame = 0;
  double update_s = 0;
  for (auto _ : state) {
    if (move) {
      moved[0].x() = Body().positions[0].x() + 0.001f * static_cast<float>(++frame % 7);
      renderer->UpdatePositions(0, moved);
    }
    renderer->Render(camera, request, g);
    update_s += renderer->last_timings().update_s;
  }
  state.counters["update_ms"] = 1e3 * update_s / static_cast<double>(state.iterations());
}

void BM_EmbreeStatic(benchmark::State& state) {
  RenderLoop(state, "embree", false);
}
BENCHMARK(BM_EmbreeStatic)->Unit(benchmark::kMillisecond);
void BM_EmbreeRefit(benchmark::State& state) {
  RenderLoop(state, "embree", true);
}
BENCHMARK(BM_EmbreeRefit)->Unit(benchmark::kMillisecond);
// The shaded path (Resolver::Shade): RGB and camera-frame normals, as object and stereo scenes
// request them, on a static scene.
void BM_EmbreeShaded(benchmark::State& state) {
  auto renderer = CreateRenderer("embree");
  renderer->SetScene({&Body(), 1});
  RenderRequest request;
  request.buffers.normal = true;
  request.buffers.rgb = true;
  GBuffer g;
  const core::Camera camera = BodyCamera();
  for (auto _ : state) renderer->Render(camera, request, g);
}
BENCHMARK(BM_EmbreeShaded)->Unit(benchmark::kMillisecond);
void BM_OsmesaMoving(benchmark::State& state) {
  RenderLoop(state, "osmesa", true);
}
BENCHMARK(BM_OsmesaMoving)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace posebench::render
