// Headless rendering of triangle meshes into G-buffers (depth, triangle ids, barycentrics, nearest
// vertex, interpolated and nearest-vertex attributes, camera-frame normals, shaded RGB). Backends
// are chosen by name at run time behind one interface: "embree" (ray casting, the default),
// "osmesa" (OpenGL 3.3 on Mesa's llvmpipe) and "egl" (the same GL code on an EGL context, on a GPU
// when there is one). Render knows meshes, not bodies: callers re-pose a mesh by passing new vertex
// positions every frame.
//
// Conventions (core/camera.h): OpenCV camera frame, pixel centres at integer coordinates; a pixel's
// sample is the ray through its centre, in every backend. Depth is z along the optical axis in
// metres, 0 where nothing is hit. Triangle ids count the triangles of all scene meshes in order,
// starting at 1 (0 = background).
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "core/camera.h"
#include "core/image.h"
#include "core/mesh.h"

namespace posebench::render {

namespace internal {
struct SceneData;
class Resolver;
}  // namespace internal

// Nearest-vertex value of background pixels.
inline constexpr uint32_t kNoVertex = 0xFFFFFFFFu;
// Integer-attribute value of background pixels.
inline constexpr int32_t kNoAttribute = -1;

// Which buffers Render computes; the others stay empty. Depth and triangle ids are cheap (every
// backend produces them); the rest is derived per pixel from the hit triangle and barycentrics.
struct BufferSet {
  bool depth = true;
  bool triangle_id = true;
  bool barycentrics = false;
  bool nearest_vertex = false;
  bool normal = false;
  bool rgb = false;
  std::vector<std::string> float_attributes;  // Vertex float attributes, interpolated.
  std::vector<std::string> int_attributes;    // Vertex int attributes, of the nearest vertex.
};

// A directional light for the RGB buffer: colour = albedo * (ambient + (1 - ambient) * max(0, n.l))
// with n the shading normal turned towards the camera (Lambert + ambient, no gamma).
struct Light {
  Eigen::Vector3d direction_to_light_camera = Eigen::Vector3d(-0.3, -0.5, -1.0).normalized();
  double ambient = 0.3;
};

struct RenderRequest {
  BufferSet buffers;
  Light light;
  Eigen::Vector3f background_rgb = Eigen::Vector3f::Zero();  // In [0, 1].
  // Multiplies the albedo by a pseudo-random grey level in [0.25, 1] per scene vertex, interpolated
  // across triangles: texture that moves with the surface, for stereo matching on meshes that
  // have none.
  bool vertex_noise_albedo = false;
};

struct GBuffer {
  int width = 0;
  int height = 0;
  core::Image<float> depth_m;            // z in metres, 0 = no surface.
  core::Image<uint32_t> triangle_id;     // 1 + scene triangle index, 0 = background.
  core::Image<float> barycentrics;       // 2 channels (b1, b2): p = (1-b1-b2) p0 + b1 p1 + b2 p2.
  core::Image<uint32_t> nearest_vertex;  // Scene vertex index (meshes in order), kNoVertex.
  core::Image<float> normal_camera;      // 3 channels, unit shading normal, camera frame; 0.
  core::Image<uint8_t> rgb;              // 3 channels, Lambert + ambient with textures.
  std::map<std::string, core::Image<float>, std::less<>> float_attributes;  // dimension channels.
  std::map<std::string, core::Image<int32_t>, std::less<>> int_attributes;  // kNoAttribute.
};

struct RendererOptions {
  // GL backends: near and far clipping planes in metres (Embree has none). Surfaces nearer than
  // near_m are not drawn by the GL backends.
  double near_m = 0.05;
  double far_m = 1000.0;
};

// Timings of the last Render call, in seconds.
struct RenderTimings {
  double update_s = 0.0;  // BVH refit or vertex upload for changed positions.
  double render_s = 0.0;  // Ray casting or rasterisation and read-back, and the resolve step.
};

class Renderer {
 public:
  virtual ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  // "embree", "osmesa" or "egl".
  const std::string& backend() const { return backend_; }
  // What renders, e.g. "Embree 3.13.5" or the GL renderer string and device.
  virtual std::string Describe() const = 0;

  // Replaces the scene with copies of `meshes` (validated; at least one triangle in total).
  void SetScene(std::span<const core::TriangleMesh> meshes);
  // New vertex positions for mesh `mesh_index` (same vertex count, same topology), and optionally
  // new normals; without them the vertex normals are recomputed when a buffer needs them. Cheaper
  // than SetScene: Embree refits its BVH, GL re-uploads the vertex buffer.
  void UpdatePositions(size_t mesh_index, std::span<const Eigen::Vector3f> positions,
                       std::span<const Eigen::Vector3f> normals = {});

  // Renders one view. Buffers of `out` are reused when their size fits; the ones not requested
  // are emptied.
  void Render(const core::Camera& camera, const RenderRequest& request, GBuffer& out);

  const RenderTimings& last_timings() const { return timings_; }
  size_t num_meshes() const;

 protected:
  Renderer(std::string backend, const RendererOptions& options);

  const internal::SceneData& scene() const { return *scene_; }
  const RendererOptions& options() const { return options_; }

  // The scene was replaced (SetScene), or the positions of vertices [begin, end) of the scene
  // changed (UpdatePositions); called before the next render.
  virtual void OnSceneChanged() = 0;
  virtual void OnPositionsChanged(size_t vertex_begin, size_t vertex_end) = 0;
  // Fills the visibility of every pixel through resolver.Hit / resolver.HitWithoutBarycentrics /
  // resolver.Miss.
  virtual void RenderVisibility(const core::Camera& camera, internal::Resolver& resolver) = 0;

 private:
  std::string backend_;
  RendererOptions options_;
  std::unique_ptr<internal::SceneData> scene_;
  bool scene_dirty_ = false;
  size_t dirty_begin_ = 0;
  size_t dirty_end_ = 0;
  RenderTimings timings_;
};

// The backends this build can start on this machine (probed once per process).
std::vector<std::string> AvailableBackends();
// Every backend name, available or not.
std::vector<std::string> KnownBackends();
// A renderer for `backend`; throws a bad-input Error naming the backend if it is unknown, and an
// internal Error (with the reason) if it cannot start here.
std::unique_ptr<Renderer> CreateRenderer(std::string_view backend,
                                         const RendererOptions& options = {});

}  // namespace posebench::render
