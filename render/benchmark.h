// The render benchmark behind `posebench bench render`: depth + triangle id + nearest vertex of
// the MakeHuman body filling about a third of the frame, its vertex positions changed every frame
// (BVH refit / vertex upload included), with raw Embree rtcIntersect16 primary-ray throughput on a
// static BVH of the same scene measured in the same run as the reference.
#pragma once

#include <string>
#include <vector>

#include "core/json.h"
#include "core/mesh.h"

namespace posebench::render {

// How the threads share the work of a case.
enum class RenderParallelism {
  // Every thread works on the same image (rows of tiles in parallel), one image after another:
  // the latency of one frame, as `posebench render` renders.
  kImageSplit,
  // Each thread renders whole frames of its own with a renderer of its own (its own scene, BVH and
  // refits), frames in parallel: how `posebench generate` renders datasets (one renderer per pool
  // thread). The raw reference is measured the same way (each thread casting whole frames).
  kFrameParallel,
};

const char* ToString(RenderParallelism parallelism);

struct RenderBenchmarkOptions {
  std::vector<std::string> backends = {"embree"};
  // Modes to measure; kFrameParallel is measured only with more than one thread (with one thread
  // it is kImageSplit) and only for backends that allow a renderer per thread (Embree).
  std::vector<RenderParallelism> parallelism = {RenderParallelism::kFrameParallel,
                                                RenderParallelism::kImageSplit};
  std::vector<std::pair<int, int>> sizes = {{320, 240}, {640, 480}};
  double min_time_s = 1.0;  // Per measurement.
  int min_frames = 10;
  double target_coverage = 1.0 / 3.0;  // Fraction of the frame the body fills.
};

struct RenderBenchmarkCase {
  std::string backend;
  std::string backend_description;
  int width = 0;
  int height = 0;
  int threads = 0;
  RenderParallelism parallelism = RenderParallelism::kImageSplit;
  double images_per_s = 0;
  double raw_raycast_images_per_s = 0;
  double coverage = 0;    // Fraction of pixels on the body.
  double distance_m = 0;  // Camera to body centre.
  int frames = 0;
  // Mean per frame, from the renderer's own timings (Renderer::last_timings): the BVH refit or
  // vertex upload, and the ray casting / rasterisation with the resolve; the rest of a frame is
  // copying the new positions in (UpdatePositions).
  double update_ms = 0;
  double render_ms = 0;
};

// Runs every backend x size on the default thread pool's current thread count. `body` is the
// mesh to render (MakeHuman for `posebench bench render`).
std::vector<RenderBenchmarkCase> RunRenderBenchmark(const core::TriangleMesh& body,
                                                    const RenderBenchmarkOptions& options);

core::Json ToJson(const RenderBenchmarkCase& result);

}  // namespace posebench::render
