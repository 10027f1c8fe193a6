#include "render/benchmark.h"

#include <chrono>
#include <cmath>

#include "core/thread_pool.h"
#include "render/internal/backends.h"
#include "render/renderer.h"
#include "render/shapes.h"

namespace posebench::render {
namespace {

constexpr int kPoses = 8;

core::PinholeIntrinsics BenchIntrinsics(int width, int height) {
  const double f = 525.0 * width / 640.0;
  return {f, f, 0.5 * (width - 1), 0.5 * (height - 1), width, height};
}

// Stand-ins for re-skinned frames: the body swaying and breathing by a few centimetres, a
// different displacement of every vertex in each pose.
std::vector<std::vector<Eigen::Vector3f>> Poses(const core::TriangleMesh& body) {
  std::vector<std::vector<Eigen::Vector3f>> poses(kPoses);
  for (int i = 0; i < kPoses; ++i) {
    const float phase = 0.7f * static_cast<float>(i);
    poses[i].reserve(body.num_vertices());
    for (const auto& p : body.positions) {
      poses[i].emplace_back(p.x() + 0.03f * std::sin(phase + 2.0f * p.y()),
                            p.y() + 0.01f * std::sin(phase + 5.0f * p.x()),
                            p.z() + 0.02f * std::cos(phase + 3.0f * p.y()));
    }
  }
  return poses;
}

double Coverage(const GBuffer& g) {
  int covered = 0;
  for (float z : g.depth_m.pixels()) covered += z > 0;
  return static_cast<double>(covered) / static_cast<double>(g.depth_m.size());
}

// The camera distance at which the body, seen from the front at its chest height, covers
// `target` of a 320x240 frame (bisection; coverage falls with distance).
double DistanceForCoverage(const core::TriangleMesh& body, const Eigen::Vector3d& target_point,
                           double target) {
  auto renderer = CreateRenderer("embree");
  renderer->SetScene({&body, 1});
  double near_m = 0.3;
  double far_m = 10.0;
  GBuffer g;
  for (int i = 0; i < 30; ++i) {
    const double mid = 0.5 * (near_m + far_m);
    renderer->Render(OrbitCamera(BenchIntrinsics(320, 240), target_point, mid, 0.0), {}, g);
    (Coverage(g) > target ? near_m : far_m) = mid;
  }
  return 0.5 * (near_m + far_m);
}

}  // namespace

std::vector<RenderBenchmarkCase> RunRenderBenchmark(const core::TriangleMesh& body,
                                                    const RenderBenchmarkOptions& options) {
  using Clock = std::chrono::steady_clock;
  const Eigen::AlignedBox3f bounds = body.Bounds();
  // Aim at the chest (70% of the height), so a close camera frames the torso, not the knees.
  const Eigen::Vector3d target_point(bounds.center().x(),
                                     bounds.min().y() + 0.7 * (bounds.max().y() - bounds.min().y()),
                                     bounds.center().z());
  const double distance_m = DistanceForCoverage(body, target_point, options.target_coverage);
  const std::vector<std::vector<Eigen::Vector3f>> poses = Poses(body);
  RenderRequest request;
  request.buffers.nearest_vertex = true;

  // Raw ray casting and the backend alternate in short batches, so that a machine whose load
  // changes during the run (other jobs) slows both alike and their ratio stays meaningful.
  internal::RawRaycaster raw({&body, 1});
  std::vector<RenderBenchmarkCase> results;
  for (const auto& [width, height] : options.sizes) {
    const core::Camera camera =
        OrbitCamera(BenchIntrinsics(width, height), target_point, distance_m, 0.0);
    for (const std::string& backend : options.backends) {
      auto renderer = CreateRenderer(backend);
      renderer->SetScene({&body, 1});
      GBuffer g;
      renderer->Render(camera, request, g);  // Warm-up: builds the BVH, compiles shaders.
      raw.TimeFrames(camera, 1);
      RenderBenchmarkCase result;
      result.backend = backend;
      result.backend_description = renderer->Describe();
      result.width = width;
      result.height = height;
      result.threads = core::DefaultThreadCount();
      result.coverage = Coverage(g);
      result.distance_m = distance_m;
      // Batch size: about a tenth of the measurement time per batch.
      const auto batch_start = Clock::now();
      renderer->UpdatePositions(0, poses[1]);
      renderer->Render(camera, request, g);
      const double one_frame_s = std::chrono::duration<double>(Clock::now() - batch_start).count();
      const int batch = std::max(1, static_cast<int>(0.05 * options.min_time_s / one_frame_s));
      double backend_s = 0;
      double raw_s = 0;
      double update_s = 0;
      double render_s = 0;
      int frames = 0;
      while (frames < options.min_frames || backend_s < options.min_time_s) {
        raw_s += raw.TimeFrames(camera, batch);
        const auto start = Clock::now();
        for (int i = 0; i < batch; ++i, ++frames) {
          renderer->UpdatePositions(0, poses[frames % kPoses]);
          renderer->Render(camera, request, g);
          update_s += renderer->last_timings().update_s;
          render_s += renderer->last_timings().render_s;
        }
        backend_s += std::chrono::duration<double>(Clock::now() - start).count();
      }
      result.frames = frames;
      result.images_per_s = frames / backend_s;
      result.raw_raycast_images_per_s = frames / raw_s;
      result.update_ms = 1e3 * update_s / frames;
      result.render_ms = 1e3 * render_s / frames;
      results.push_back(result);
    }
  }
  return results;
}

core::Json ToJson(const RenderBenchmarkCase& r) {
  return {{"backend", r.backend},
          {"backend_description", r.backend_description},
          {"width", r.width},
          {"height", r.height},
          {"threads", r.threads},
          {"images_per_s", r.images_per_s},
          {"raw_raycast_images_per_s", r.raw_raycast_images_per_s},
          {"ratio_to_raw", r.images_per_s / r.raw_raycast_images_per_s},
          {"coverage", r.coverage},
          {"distance_m", r.distance_m},
          {"frames", r.frames},
          {"update_ms", r.update_ms},
          {"render_ms", r.render_ms}};
}

}  // namespace posebench::render
