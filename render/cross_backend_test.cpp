// The three backends render the same MakeHuman views: depth, coverage and triangle ids agree
// within fixed tolerances (shared edges may go either way, so ids are compared as a
// fraction).
#include <cmath>

#include <gtest/gtest.h>

#include "core/data_paths.h"
#include "core/mesh_io.h"
#include "render/renderer.h"
#include "render/shapes.h"

namespace posebench::render {
namespace {

struct Agreement {
  int both = 0;
  int depth_within_1mm = 0;
  int coverage_differs = 0;
  int same_id = 0;
  int pixels = 0;
};

Agreement Compare(const GBuffer& a, const GBuffer& b) {
  Agreement r;
  r.pixels = static_cast<int>(a.depth_m.size());
  for (int y = 0; y < a.height; ++y) {
    for (int x = 0; x < a.width; ++x) {
      const bool ha = a.depth_m(x, y) > 0;
      const bool hb = b.depth_m(x, y) > 0;
      if (ha != hb) ++r.coverage_differs;
      if (!(ha && hb)) continue;
      ++r.both;
      r.depth_within_1mm += std::abs(a.depth_m(x, y) - b.depth_m(x, y)) <= 1e-3f;
      r.same_id += a.triangle_id(x, y) == b.triangle_id(x, y);
    }
  }
  return r;
}

TEST(CrossBackend, MakeHumanViewsAgreeAcrossEmbreeOsmesaAndEgl) {
  const core::TriangleMesh human = core::LoadMesh(core::RequireDataFile("makehuman"));
  const Eigen::Vector3d centre = human.Bounds().center().cast<double>();
  const core::PinholeIntrinsics k{285.0, 285.0, 159.5, 119.5, 320, 240};
  std::vector<std::unique_ptr<Renderer>> renderers;
  for (const char* backend : {"embree", "osmesa", "egl"}) {
    renderers.push_back(CreateRenderer(backend));
    renderers.back()->SetScene({&human, 1});
  }
  for (double yaw : {0.0, 90.0, 215.0}) {
    const core::Camera camera = OrbitCamera(k, centre, 2.2, yaw);
    GBuffer reference;
    renderers[0]->Render(camera, {}, reference);
    int covered = 0;
    for (float z : reference.depth_m.pixels()) covered += z > 0;
    ASSERT_GT(covered, reference.depth_m.size() / 20) << "the body should fill the frame";
    for (size_t i = 1; i < renderers.size(); ++i) {
      GBuffer other;
      renderers[i]->Render(camera, {}, other);
      const Agreement r = Compare(reference, other);
      const std::string what =
          renderers[i]->backend() + " vs embree, yaw " + std::to_string(static_cast<int>(yaw));
      EXPECT_GE(r.depth_within_1mm, 0.995 * r.both) << what;
      EXPECT_LE(r.coverage_differs, 0.001 * r.pixels) << what;
      EXPECT_GE(r.same_id, 0.99 * r.both) << what;
      RecordProperty(what, std::to_string(r.coverage_differs) + " coverage, " +
                               std::to_string(r.both - r.same_id) + " ids differ of " +
                               std::to_string(r.both));
    }
  }
}

}  // namespace
}  // namespace posebench::render
