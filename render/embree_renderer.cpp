// The "embree" backend: primary rays in 4x4 packets (rtcIntersect16) on core's thread pool, one
// chunk per row of tiles, so every pixel's result is independent of the thread count. The scene is
// one Embree triangle geometry sharing SceneData's vertex and index arrays; changed positions
// refit the BVH (RTC_BUILD_QUALITY_REFIT, dynamic scene) instead of rebuilding it; a scene whose
// positions never change keeps a static Morton-built BVH.
#include <cmath>
#include <limits>

#include <embree3/rtcore.h>

#include "core/error.h"
#include "core/thread_pool.h"
#include "core/timing.h"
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

// An Embree scene over `scene`'s shared vertex and index arrays.
class EmbreeScene {
 public:
  // dynamic: refit on every position change (a two-level BVH of Triangle4v leaves). Otherwise a
  // static BVH, built by Morton codes (fast_build, RTC_BUILD_QUALITY_LOW) or by binned SAH.
  EmbreeScene(RTCDevice device, const SceneData& scene, bool dynamic, bool fast_build = false) {
    scene_ = rtcNewScene(device);
    // Robust (watertight) intersection: a ray through a shared edge must not slip between the two
    // triangles, which non-robust mode lets happen for rays exactly on the edge.
    rtcSetSceneFlags(
        scene_, dynamic ? RTC_SCENE_FLAG_DYNAMIC | RTC_SCENE_FLAG_ROBUST : RTC_SCENE_FLAG_ROBUST);
    // A dynamic scene must be built with LOW quality for the geometry's REFIT quality to be
    // used: with MEDIUM, every commit rebuilds the SAH BVH (measured: 15 ms instead of 0.4 ms
    // per frame for MakeHuman).
    rtcSetSceneBuildQuality(
        scene_, dynamic || fast_build ? RTC_BUILD_QUALITY_LOW : RTC_BUILD_QUALITY_MEDIUM);
    geometry_ = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
    rtcSetGeometryBuildQuality(geometry_, dynamic      ? RTC_BUILD_QUALITY_REFIT
                                          : fast_build ? RTC_BUILD_QUALITY_LOW
                                                       : RTC_BUILD_QUALITY_MEDIUM);
    rtcSetSharedGeometryBuffer(geometry_, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                               scene.positions.data(), 0, 3 * sizeof(float), scene.num_vertices());
    rtcSetSharedGeometryBuffer(geometry_, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                               scene.triangles.data(), 0, 3 * sizeof(uint32_t),
                               scene.num_triangles());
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
  void Refit() {
    rtcUpdateGeometryBuffer(geometry_, RTC_BUFFER_TYPE_VERTEX, 0);
    rtcCommitGeometry(geometry_);
    rtcCommitScene(scene_);
  }

 private:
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
    return core::StrCat("Embree ", RTC_VERSION_STRING, ", rtcIntersect16 packets");
  }

 protected:
  // A new scene gets a static Morton-built BVH: for scenes rendered as they are (object scenes,
  // two views each) it builds and traces faster than the dynamic one (docs/render.md). The first
  // position change rebuilds it as a dynamic BVH, which later changes refit.
  void OnSceneChanged() override {
    embree_scene_.reset();
    embree_scene_ = std::make_unique<EmbreeScene>(device_, scene(), /*dynamic=*/false,
                                                  /*fast_build=*/true);
    dynamic_ = false;
  }
  void OnPositionsChanged(size_t /*vertex_begin*/, size_t /*vertex_end*/) override {
    if (!dynamic_) {
      embree_scene_.reset();
      embree_scene_ = std::make_unique<EmbreeScene>(device_, scene(), /*dynamic=*/true);
      dynamic_ = true;
      return;
    }
    embree_scene_->Refit();
  }
  void RenderVisibility(const core::Camera& camera, Resolver& resolver) override {
    static_assert(kTile == 4, "Resolver::Tile4x4 takes 4x4 packets");
    TracePackets(embree_scene_->get(), camera, [&](int tx, int ty, const RTCRayHit16& packet) {
      resolver.Tile4x4(tx * kTile, ty * kTile, packet.ray.tfar, packet.hit.geomID,
                       RTC_INVALID_GEOMETRY_ID, packet.hit.primID, packet.hit.u, packet.hit.v);
    });
  }

 private:
  RTCDevice device_;
  std::unique_ptr<EmbreeScene> embree_scene_;
  bool dynamic_ = false;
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

namespace {

// Writes every ray's hit distance of one image into t (width x height).
void CastImage(RTCScene scene, const core::Camera& camera, float* t) {
  const int width = camera.intrinsics.width;
  const int height = camera.intrinsics.height;
  TracePackets(scene, camera, [&](int tx, int ty, const RTCRayHit16& packet) {
    for (int lane = 0; lane < 16; ++lane) {
      const int x = tx * kTile + lane % kTile;
      const int y = ty * kTile + lane / kTile;
      if (x < width && y < height) t[static_cast<size_t>(y) * width + x] = packet.ray.tfar[lane];
    }
  });
}

}  // namespace

double RawRaycaster::TimeFrames(const core::Camera& camera, int frames) {
  const size_t pixels = static_cast<size_t>(camera.intrinsics.width) * camera.intrinsics.height;
  impl_->t.resize(pixels);
  const auto start = core::SteadyClock::now();
  for (int frame = 0; frame < frames; ++frame) {
    CastImage(impl_->embree_scene->get(), camera, impl_->t.data());
  }
  return core::SecondsSince(start);
}

double RawRaycaster::TimeFramesInParallel(const core::Camera& camera, int frames) {
  const size_t pixels = static_cast<size_t>(camera.intrinsics.width) * camera.intrinsics.height;
  impl_->t.resize(pixels * static_cast<size_t>(core::DefaultThreadCount()));
  const auto start = core::SteadyClock::now();
  // One image per chunk; the TracePackets inside runs inline on the thread that took it.
  core::ParallelFor(0, frames, 1, [&](int64_t begin, int64_t end) {
    float* t =
        impl_->t.data() + pixels * static_cast<size_t>(core::ThreadPool::CurrentThreadIndex());
    for (int64_t frame = begin; frame < end; ++frame) {
      CastImage(impl_->embree_scene->get(), camera, t);
    }
  });
  return core::SecondsSince(start);
}

}  // namespace posebench::render::internal
