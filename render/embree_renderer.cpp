// The "embree" backend: primary rays in 4x4 packets (rtcIntersect16) on core's thread pool, one
// chunk per row of tiles, so every pixel's result is independent of the thread count. The scene is
// one Embree quad geometry over SceneData's shared vertex array: consecutive triangles that share
// an edge (how assimp and most exporters triangulate quad meshes) become one quad whose diagonal
// is that edge, the others degenerate quads (last vertex repeated). Embree splits a quad along the
// same diagonal, so every hit maps back to exactly one scene triangle; the BVH has half as many
// primitives, which halves the per-frame refit. Changed positions refit the BVH
// (RTC_BUILD_QUALITY_REFIT, dynamic scene) instead of rebuilding it.
#include <array>
#include <chrono>
#include <cmath>
#include <limits>
#include <vector>

#include <embree3/rtcore.h>

#include "core/error.h"
#include "core/thread_pool.h"
#include "render/internal/backends.h"
#include "render/internal/resolver.h"
#include "render/internal/scene_data.h"

namespace posebench::render::internal {
namespace {

constexpr int kTile = 4;  // 4x4 pixels = one 16-ray packet.

std::string DeviceError(RTCDevice device) {
  switch (rtcGetDeviceError(device)) {
    case RTC_ERROR_NONE:
      return "no error";
    case RTC_ERROR_INVALID_ARGUMENT:
      return "invalid argument";
    case RTC_ERROR_INVALID_OPERATION:
      return "invalid operation";
    case RTC_ERROR_OUT_OF_MEMORY:
      return "out of memory";
    case RTC_ERROR_UNSUPPORTED_CPU:
      return "unsupported CPU";
    case RTC_ERROR_CANCELLED:
      return "cancelled";
    default:
      return "unknown error";
  }
}

// Embree's own build threads (refits and rebuilds) follow the posebench thread count.
RTCDevice NewDevice() {
  const std::string config = core::StrCat("threads=", core::DefaultThreadCount());
  RTCDevice device = rtcNewDevice(config.c_str());
  if (device == nullptr) throw core::Error::Internal("embree: cannot create a device");
  return device;
}

// Quads over a triangle list. Embree intersects quad (v0, v1, v2, v3) as triangles (v0, v1, v3)
// and (v2, v3, v1) and reports the quad parametrisation p = v0 + u (v1 - v0) + v (v3 - v0) for
// both (Embree's RTC_GEOMETRY_TYPE_QUAD: the second triangle's coordinates are mirrored,
// u = 1 - u', v = 1 - v'), so the quad vertex weights are (1 - u - v, u, 0, v) on the first half
// and (0, 1 - v, u + v - 1, 1 - u) on the second.
constexpr uint32_t kNoTriangle = std::numeric_limits<uint32_t>::max();

// What a hit on one quad resolves to; 32 bytes, so one cache line read per hit.
struct QuadRecord {
  std::array<uint32_t, 4> vertex;    // v0..v3 (scene vertex indices).
  std::array<uint32_t, 2> triangle;  // Scene triangle of each half; kNoTriangle for none.
  // For each half, the quad vertex (0-3) at the scene triangle's corners 0, 1 and 2.
  std::array<std::array<uint8_t, 3>, 2> corner;
  uint8_t padding[2] = {0, 0};
};
static_assert(sizeof(QuadRecord) == 32);

class QuadList {
 public:
  explicit QuadList(const SceneData& scene) {
    const std::vector<uint32_t>& t = scene.triangles;
    const size_t n = scene.num_triangles();
    index_.reserve(4 * (n / 2 + 1));
    records_.reserve(n / 2 + 1);
    for (size_t i = 0; i < n;) {
      if (i + 1 < n && Pair(&t[3 * i], &t[3 * i + 3], static_cast<uint32_t>(i))) {
        i += 2;
      } else {
        const uint32_t* a = &t[3 * i];
        AddQuad({a[0], a[1], a[2], a[2]}, static_cast<uint32_t>(i), kNoTriangle, a, nullptr);
        i += 1;
      }
    }
  }
  const std::vector<uint32_t>& index() const { return index_; }
  size_t size() const { return records_.size(); }

  // The scene triangle, its barycentrics (b1, b2) of corners 1 and 2 and its nearest vertex
  // (largest weight, ties to the lower corner, as Resolver::Hit) for a hit at quad coordinates
  // (u, v). On the shared diagonal (u + v = 1) the first half is taken.
  void Resolve(uint32_t quad, float u, float v, uint32_t* triangle, float* b1, float* b2,
               uint32_t* nearest_vertex) const {
    // Branch-free: which half and which corner wins depend on the pixel, so branches here would be
    // mispredicted on about every other hit.
    const QuadRecord& q = records_[quad];
    const int second =
        static_cast<int>(u + v > 1.0f) & static_cast<int>(q.triangle[1] != kNoTriangle);
    const float s = static_cast<float>(second);
    const float r = 1.0f - s;
    const std::array<float, 4> w = {r * (1.0f - u - v), r * u + s * (1.0f - v), s * (u + v - 1.0f),
                                    r * v + s * (1.0f - u)};
    const std::array<uint8_t, 3>& corner = q.corner[static_cast<size_t>(second)];
    const float c0 = w[corner[0]];
    const float c1 = w[corner[1]];
    const float c2 = w[corner[2]];
    *triangle = q.triangle[static_cast<size_t>(second)];
    *b1 = c1;
    *b2 = c2;
    const int first_wins = static_cast<int>(c0 >= c1) & static_cast<int>(c0 >= c2);
    const int second_wins = static_cast<int>(c0 < c1) & static_cast<int>(c1 >= c2);
    const int k = 2 - 2 * first_wins - second_wins;
    *nearest_vertex = q.vertex[corner[static_cast<size_t>(k)]];
  }

 private:
  // Triangles a and b (consecutive) as one quad when they share exactly one edge.
  bool Pair(const uint32_t* a, const uint32_t* b, uint32_t first) {
    if (a[0] == a[1] || a[1] == a[2] || a[0] == a[2] || b[0] == b[1] || b[1] == b[2] ||
        b[0] == b[2])
      return false;
    int shared = 0;
    int a_only = -1;
    for (int k = 0; k < 3; ++k) {
      const bool in_b = a[k] == b[0] || a[k] == b[1] || a[k] == b[2];
      shared += in_b ? 1 : 0;
      if (!in_b) a_only = k;
    }
    if (shared != 2) return false;
    // Quad (a's own vertex, s, b's own vertex, t) with diagonal s-t: its first half (v0, v1, v3)
    // is a, its second half (v2, v3, v1) is b.
    const uint32_t s = a[(a_only + 1) % 3];
    const uint32_t t = a[(a_only + 2) % 3];
    uint32_t b_only = b[0];
    for (int k = 0; k < 3; ++k)
      if (b[k] != s && b[k] != t) b_only = b[k];
    AddQuad({a[a_only], s, b_only, t}, first, first + 1, a, b);
    return true;
  }

  void AddQuad(const std::array<uint32_t, 4>& quad, uint32_t first, uint32_t second,
               const uint32_t* a, const uint32_t* b) {
    index_.insert(index_.end(), quad.begin(), quad.end());
    QuadRecord q{quad, {first, second}, {}};
    // The quad vertices of each half, in the order that puts a degenerate quad's repeated last
    // vertex (v2 = v3) on v3, the one its first half uses.
    constexpr std::array<std::array<uint8_t, 3>, 2> kHalfVertices = {{{0, 1, 3}, {2, 3, 1}}};
    for (size_t half = 0; half < 2; ++half) {
      const uint32_t* tri = half == 0 ? a : b;
      if (tri == nullptr) continue;
      for (size_t corner = 0; corner < 3; ++corner) {
        for (uint8_t role : kHalfVertices[half]) {
          if (quad[role] == tri[corner]) {
            q.corner[half][corner] = role;
            break;
          }
        }
      }
    }
    records_.push_back(q);
  }

  std::vector<uint32_t> index_;  // 4 vertex indices per quad, Embree's index buffer.
  std::vector<QuadRecord> records_;
};

// An Embree scene over `scene`'s shared vertex array, with the triangles as quads.
class EmbreeScene {
 public:
  EmbreeScene(RTCDevice device, const SceneData& scene, bool dynamic) : quads_(scene) {
    scene_ = rtcNewScene(device);
    // Robust (watertight) intersection: a ray through a shared edge must not slip between the two
    // triangles, which non-robust mode lets happen for rays exactly on the edge.
    rtcSetSceneFlags(
        scene_, dynamic ? RTC_SCENE_FLAG_DYNAMIC | RTC_SCENE_FLAG_ROBUST : RTC_SCENE_FLAG_ROBUST);
    // A dynamic scene must be built with LOW quality for the geometry's REFIT quality to be
    // used: with MEDIUM, every commit rebuilds the SAH BVH (measured: 15 ms instead of 0.4 ms
    // per frame for MakeHuman).
    rtcSetSceneBuildQuality(scene_, dynamic ? RTC_BUILD_QUALITY_LOW : RTC_BUILD_QUALITY_MEDIUM);
    geometry_ = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_QUAD);
    rtcSetGeometryBuildQuality(geometry_,
                               dynamic ? RTC_BUILD_QUALITY_REFIT : RTC_BUILD_QUALITY_MEDIUM);
    rtcSetSharedGeometryBuffer(geometry_, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                               scene.positions.data(), 0, 3 * sizeof(float), scene.num_vertices());
    rtcSetSharedGeometryBuffer(geometry_, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT4,
                               quads_.index().data(), 0, 4 * sizeof(uint32_t), quads_.size());
    rtcCommitGeometry(geometry_);
    rtcAttachGeometryByID(scene_, geometry_, 0);
    rtcCommitScene(scene_);
    if (rtcGetDeviceError(device) != RTC_ERROR_NONE)
      throw core::Error::Internal(
          core::StrCat("embree: scene build failed: ", DeviceError(device)));
  }
  ~EmbreeScene() {
    rtcReleaseGeometry(geometry_);
    rtcReleaseScene(scene_);
  }
  EmbreeScene(const EmbreeScene&) = delete;
  EmbreeScene& operator=(const EmbreeScene&) = delete;

  RTCScene get() const { return scene_; }
  const QuadList& quads() const { return quads_; }
  void Refit() {
    rtcUpdateGeometryBuffer(geometry_, RTC_BUFFER_TYPE_VERTEX, 0);
    rtcCommitGeometry(geometry_);
    rtcCommitScene(scene_);
  }

 private:
  QuadList quads_;  // Before scene_: Embree reads its index array.
  RTCScene scene_ = nullptr;
  RTCGeometry geometry_ = nullptr;
};

// Casts every pixel's primary ray in 4x4 packets and calls on_packet(tile_x, tile_y, rayhit) for
// each, in parallel over rows of tiles. Ray directions have camera-frame z = 1, so the hit
// distance tfar is the depth z.
template <typename OnPacket>
void TracePackets(RTCScene scene, const core::Camera& camera, const OnPacket& on_packet) {
  const core::PinholeIntrinsics& k = camera.intrinsics;
  const Eigen::Matrix3f R = camera.T_world_from_camera.linear().cast<float>();
  const Eigen::Vector3f origin = camera.T_world_from_camera.translation().cast<float>();
  const int tiles_x = (k.width + kTile - 1) / kTile;
  const int tiles_y = (k.height + kTile - 1) / kTile;
  const auto inv_fx = static_cast<float>(1.0 / k.fx);
  const auto inv_fy = static_cast<float>(1.0 / k.fy);
  const auto cx = static_cast<float>(k.cx);
  const auto cy = static_cast<float>(k.cy);
  core::ParallelFor(0, tiles_y, 1, [&](int64_t begin, int64_t end) {
    alignas(64) RTCRayHit16 packet;
    alignas(64) int valid[16];
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
    for (int64_t ty = begin; ty < end; ++ty) {
      for (int tx = 0; tx < tiles_x; ++tx) {
        for (int lane = 0; lane < 16; ++lane) {
          const int x = tx * kTile + lane % kTile;
          const int y = static_cast<int>(ty) * kTile + lane / kTile;
          valid[lane] = (x < k.width && y < k.height) ? -1 : 0;
          const Eigen::Vector3f d =
              R * Eigen::Vector3f((static_cast<float>(x) - cx) * inv_fx,
                                  (static_cast<float>(y) - cy) * inv_fy, 1.0f);
          packet.ray.org_x[lane] = origin.x();
          packet.ray.org_y[lane] = origin.y();
          packet.ray.org_z[lane] = origin.z();
          packet.ray.dir_x[lane] = d.x();
          packet.ray.dir_y[lane] = d.y();
          packet.ray.dir_z[lane] = d.z();
          packet.ray.tnear[lane] = 0.0f;
          packet.ray.tfar[lane] = std::numeric_limits<float>::infinity();
          packet.ray.time[lane] = 0.0f;
          packet.ray.mask[lane] = 0xFFFFFFFFu;
          packet.ray.id[lane] = static_cast<unsigned>(lane);
          packet.ray.flags[lane] = 0;
          packet.hit.geomID[lane] = RTC_INVALID_GEOMETRY_ID;
          packet.hit.instID[0][lane] = RTC_INVALID_GEOMETRY_ID;
        }
        rtcIntersect16(valid, scene, &context, &packet);
        on_packet(tx, static_cast<int>(ty), packet);
      }
    }
  });
}

class EmbreeRenderer final : public Renderer {
 public:
  explicit EmbreeRenderer(const RendererOptions& options)
      : Renderer("embree", options), device_(NewDevice()) {}
  ~EmbreeRenderer() override {
    embree_scene_.reset();
    rtcReleaseDevice(device_);
  }

  std::string Describe() const override {
    return core::StrCat("Embree ", RTC_VERSION_STRING,
                        ", rtcIntersect16 packets, triangle pairs as quads");
  }

 protected:
  void OnSceneChanged() override {
    embree_scene_.reset();
    embree_scene_ = std::make_unique<EmbreeScene>(device_, scene(), /*dynamic=*/true);
  }
  void OnPositionsChanged(size_t /*vertex_begin*/, size_t /*vertex_end*/) override {
    embree_scene_->Refit();
  }
  void RenderVisibility(const core::Camera& camera, Resolver& resolver) override {
    const QuadList& quads = embree_scene_->quads();
    TracePackets(embree_scene_->get(), camera, [&](int tx, int ty, const RTCRayHit16& packet) {
      alignas(64) std::array<float, 16> depth_m;
      alignas(64) std::array<uint32_t, 16> triangle_plus_1;
      alignas(64) std::array<uint32_t, 16> nearest_vertex;
      alignas(64) std::array<float, 16> b1;
      alignas(64) std::array<float, 16> b2;
      for (size_t lane = 0; lane < 16; ++lane) {
        if (packet.hit.geomID[lane] == RTC_INVALID_GEOMETRY_ID) {
          depth_m[lane] = 0.0f;
          triangle_plus_1[lane] = 0;
          nearest_vertex[lane] = kNoVertex;
          b1[lane] = b2[lane] = 0.0f;
        } else {
          uint32_t triangle = 0;
          quads.Resolve(packet.hit.primID[lane], packet.hit.u[lane], packet.hit.v[lane], &triangle,
                        &b1[lane], &b2[lane], &nearest_vertex[lane]);
          depth_m[lane] = packet.ray.tfar[lane];
          triangle_plus_1[lane] = triangle + 1;
        }
      }
      resolver.HitTile4x4(tx * kTile, ty * kTile, depth_m.data(), triangle_plus_1.data(), b1.data(),
                          b2.data(), nearest_vertex.data());
    });
  }

 private:
  RTCDevice device_;
  std::unique_ptr<EmbreeScene> embree_scene_;
};

}  // namespace

std::unique_ptr<Renderer> CreateEmbreeRenderer(const RendererOptions& options) {
  return std::make_unique<EmbreeRenderer>(options);
}

struct RawRaycaster::Impl {
  explicit Impl(std::span<const core::TriangleMesh> meshes)
      : scene(SceneData::FromMeshes(meshes)), device(NewDevice()) {
    embree_scene = std::make_unique<EmbreeScene>(device, scene, /*dynamic=*/false);
  }
  ~Impl() {
    embree_scene.reset();
    rtcReleaseDevice(device);
  }
  SceneData scene;
  RTCDevice device;
  std::unique_ptr<EmbreeScene> embree_scene;
  std::vector<float> t;
};

RawRaycaster::RawRaycaster(std::span<const core::TriangleMesh> meshes)
    : impl_(std::make_unique<Impl>(meshes)) {}
RawRaycaster::~RawRaycaster() = default;

double RawRaycaster::TimeFrames(const core::Camera& camera, int frames) {
  const int width = camera.intrinsics.width;
  const int height = camera.intrinsics.height;
  impl_->t.resize(static_cast<size_t>(width) * height);
  float* t = impl_->t.data();
  const auto start = std::chrono::steady_clock::now();
  for (int frame = 0; frame < frames; ++frame) {
    TracePackets(impl_->embree_scene->get(), camera,
                 [&](int tx, int ty, const RTCRayHit16& packet) {
                   for (int lane = 0; lane < 16; ++lane) {
                     const int x = tx * kTile + lane % kTile;
                     const int y = ty * kTile + lane / kTile;
                     if (x < width && y < height)
                       t[static_cast<size_t>(y) * width + x] = packet.ray.tfar[lane];
                   }
                 });
  }
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace posebench::render::internal
