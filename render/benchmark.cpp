#include "render/benchmark.h"

#include <cmath>

#include "core/thread_pool.h"
#include "core/timing.h"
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
  const int threads = core::DefaultThreadCount();
  std::vector<RenderBenchmarkCase> results;
  for (const auto& [width, height] : options.sizes) {
    const core::Camera camera =
        OrbitCamera(BenchIntrinsics(width, height), target_point, distance_m, 0.0);
    for (const std::string& backend : options.backends) {
      for (const RenderParallelism parallelism : options.parallelism) {
        const bool frame_parallel = parallelism == RenderParallelism::kFrameParallel;
        // With one thread both modes are the same; GL contexts are not shared between threads.
        if (frame_parallel && (threads == 1 || backend != "embree")) continue;
        // One renderer per thread in the frame-parallel mode (as the dataset generators hold one
        // per pool thread), one in all in the image-split mode.
        const int num_renderers = frame_parallel ? threads : 1;
        std::vector<std::unique_ptr<Renderer>> renderers;
        std::vector<GBuffer> gbuffers(num_renderers);
        for (int r = 0; r < num_renderers; ++r) {
          renderers.push_back(CreateRenderer(backend));
          renderers.back()->SetScene({&body, 1});
          // Warm-up: builds the BVH (the first position change turns Embree's static BVH into
          // the dynamic one that later changes refit), compiles shaders.
          renderers.back()->Render(camera, request, gbuffers[r]);
          renderers.back()->UpdatePositions(0, poses[0]);
          renderers.back()->Render(camera, request, gbuffers[r]);
        }
        raw.TimeFrames(camera, 1);
        RenderBenchmarkCase result;
        result.backend = backend;
        result.backend_description = renderers[0]->Describe();
        result.width = width;
        result.height = height;
        result.threads = threads;
        result.parallelism =
            frame_parallel ? RenderParallelism::kFrameParallel : RenderParallelism::kImageSplit;
        result.coverage = Coverage(gbuffers[0]);
        result.distance_m = distance_m;
        // Batch size: about a twentieth of the measurement time per batch; in the frame-parallel
        // mode that many frames per renderer.
        const auto batch_start = core::SteadyClock::now();
        renderers[0]->UpdatePositions(0, poses[1]);
        renderers[0]->Render(camera, request, gbuffers[0]);
        const double one_frame_s = core::SecondsSince(batch_start);
        const int batch =
            num_renderers * std::max(1, static_cast<int>(0.05 * options.min_time_s / one_frame_s));
        double backend_s = 0;
        double raw_s = 0;
        // Per renderer (each used by one thread at a time), summed at the end.
        std::vector<double> update_s(num_renderers, 0.0);
        std::vector<double> render_s(num_renderers, 0.0);
        int frames = 0;
        while (frames < options.min_frames || backend_s < options.min_time_s) {
          if (frame_parallel) {
            raw_s += raw.TimeFramesInParallel(camera, batch);
            const auto backend_start = core::SteadyClock::now();
            core::ParallelFor(0, batch, 1, [&](int64_t begin, int64_t end) {
              const int r = core::ThreadPool::CurrentThreadIndex();
              for (int64_t i = begin; i < end; ++i) {
                renderers[r]->UpdatePositions(0, poses[(frames + i) % kPoses]);
                renderers[r]->Render(camera, request, gbuffers[r]);
                update_s[r] += renderers[r]->last_timings().update_s;
                render_s[r] += renderers[r]->last_timings().render_s;
              }
            });
            backend_s += core::SecondsSince(backend_start);
          } else {
            raw_s += raw.TimeFrames(camera, batch);
            const auto backend_start = core::SteadyClock::now();
            for (int i = 0; i < batch; ++i) {
              renderers[0]->UpdatePositions(0, poses[(frames + i) % kPoses]);
              renderers[0]->Render(camera, request, gbuffers[0]);
              update_s[0] += renderers[0]->last_timings().update_s;
              render_s[0] += renderers[0]->last_timings().render_s;
            }
            backend_s += core::SecondsSince(backend_start);
          }
          frames += batch;
        }
        result.frames = frames;
        result.images_per_s = frames / backend_s;
        result.raw_raycast_images_per_s = frames / raw_s;
        double update_sum_s = 0;
        double render_sum_s = 0;
        for (int r = 0; r < num_renderers; ++r) {
          update_sum_s += update_s[r];
          render_sum_s += render_s[r];
        }
        result.update_ms = 1e3 * update_sum_s / frames;
        result.render_ms = 1e3 * render_sum_s / frames;
        results.push_back(result);
      }
    }
  }
  return results;
}

const char* ToString(RenderParallelism parallelism) {
  switch (parallelism) {
    case RenderParallelism::kImageSplit:
      return "image_split";
    case RenderParallelism::kFrameParallel:
      return "frame_parallel";
  }
  return "unknown";
}

core::Json ToJson(const RenderBenchmarkCase& r) {
  return {{"backend", r.backend},
          {"backend_description", r.backend_description},
          {"width", r.width},
          {"height", r.height},
          {"threads", r.threads},
          {"parallelism", ToString(r.parallelism)},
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
