// The "osmesa" and "egl" backends, host side: loads the backend's shared library
// (libposebench_render_<backend>.so, render/gl/) with dlopen(RTLD_LOCAL) so that its GL stays out
// of the global symbol scope, and resolves the depth + triangle-id image it draws through the
// shared Resolver. The library is looked up in $POSEBENCH_RENDER_LIBRARY_PATH, next to the
// executable (../lib), in the build tree and finally on the loader's search path; it stays
// loaded until the process ends.
#include <array>
#include <filesystem>
#include <map>
#include <mutex>

#include <dlfcn.h>

#include "core/error.h"
#include "core/strings.h"
#include "core/thread_pool.h"
#include "render/gl/rasterizer.h"
#include "render/internal/backends.h"
#include "render/internal/resolver.h"
#include "render/internal/scene_data.h"

namespace posebench::render::internal {
namespace {

std::vector<std::filesystem::path> LibraryCandidates(const std::string& file_name) {
  std::vector<std::filesystem::path> candidates;
  if (const char* env = std::getenv("POSEBENCH_RENDER_LIBRARY_PATH")) {
    for (const auto& folder : core::StrSplit(env, ':')) {
      if (!folder.empty()) candidates.push_back(std::filesystem::path(folder) / file_name);
    }
  }
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec) candidates.push_back(exe.parent_path().parent_path() / "lib" / file_name);
#ifdef POSEBENCH_RENDER_LIBRARY_DIR
  candidates.push_back(std::filesystem::path(POSEBENCH_RENDER_LIBRARY_DIR) / file_name);
#endif
  candidates.emplace_back(file_name);  // The dynamic loader's own search path.
  return candidates;
}

// The factory of backend `name`'s library, loading it on first use; throws an internal Error
// listing what was tried.
gl::CreateRasterizerFunction LoadBackendLibrary(const std::string& name) {
  static std::mutex mutex;
  static std::map<std::string, gl::CreateRasterizerFunction> loaded;
  std::lock_guard lock(mutex);
  if (auto it = loaded.find(name); it != loaded.end()) return it->second;
  const std::string file_name = core::StrCat("libposebench_render_", name, ".so");
  std::vector<std::string> tried;
  for (const auto& candidate : LibraryCandidates(file_name)) {
    if (candidate.has_parent_path() && !std::filesystem::exists(candidate)) continue;
    void* handle = dlopen(candidate.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (handle == nullptr) {
      tried.push_back(core::StrCat(candidate.string(), ": ", dlerror()));
      continue;
    }
    auto create =
        reinterpret_cast<gl::CreateRasterizerFunction>(dlsym(handle, gl::kCreateRasterizerSymbol));
    if (create == nullptr) {
      tried.push_back(core::StrCat(candidate.string(), ": no ", gl::kCreateRasterizerSymbol));
      dlclose(handle);
      continue;
    }
    loaded.emplace(name, create);
    return create;
  }
  throw core::Error::Internal(core::StrCat("render backend '", name, "': cannot load ", file_name,
                                           " (", core::StrJoin(tried, "; "), ")"));
}

class GlRenderer final : public Renderer {
 public:
  GlRenderer(std::string_view backend, const RendererOptions& options)
      : Renderer(std::string(backend), options) {
    const gl::CreateRasterizerFunction create = LoadBackendLibrary(this->backend());
    std::array<char, 1024> error{};
    rasterizer_.reset(create(error.data(), error.size()));
    if (rasterizer_ == nullptr) {
      throw core::Error::Internal(
          core::StrCat("render backend '", this->backend(), "': ", error.data()));
    }
  }

  std::string Describe() const override { return rasterizer_->Describe(); }

 protected:
  void OnSceneChanged() override {
    const SceneData& s = scene();
    Check(rasterizer_->SetMesh(s.positions.data(), static_cast<uint32_t>(s.num_vertices()),
                               s.triangles.data(), static_cast<uint32_t>(s.num_triangles())));
  }
  void OnPositionsChanged(size_t vertex_begin, size_t vertex_end) override {
    Check(rasterizer_->UpdatePositions(scene().positions.data() + 3 * vertex_begin,
                                       static_cast<uint32_t>(vertex_begin),
                                       static_cast<uint32_t>(vertex_end)));
  }

  void RenderVisibility(const core::Camera& camera, Resolver& resolver) override {
    const core::PinholeIntrinsics& k = camera.intrinsics;
    const int w = k.width;
    const int h = k.height;
    // Pinhole intrinsics as a GL projection with pixel centres where OpenCV puts them: pixel u
    // spans window x in [u, u + 1), so x_ndc = (2u + 1) / w - 1 with u = fx X / Z + cx. Image row
    // v maps to window row v (the image is drawn "upside down", so glReadPixels' bottom-up rows
    // come back in image order). clip w = Z; depth is the standard [near, far] mapping.
    const double n = options().near_m;
    const double f = options().far_m;
    Eigen::Matrix4d clip_from_camera = Eigen::Matrix4d::Zero();
    clip_from_camera(0, 0) = 2.0 * k.fx / w;
    clip_from_camera(0, 2) = (2.0 * k.cx + 1.0) / w - 1.0;
    clip_from_camera(1, 1) = 2.0 * k.fy / h;
    clip_from_camera(1, 2) = (2.0 * k.cy + 1.0) / h - 1.0;
    clip_from_camera(2, 2) = (f + n) / (f - n);
    clip_from_camera(2, 3) = -2.0 * f * n / (f - n);
    clip_from_camera(3, 2) = 1.0;
    const Eigen::Matrix4d camera_from_world = camera.T_world_from_camera.inverse().matrix();
    const Eigen::Matrix4f clip_from_world = (clip_from_camera * camera_from_world).cast<float>();
    const Eigen::Vector4f camera_z = camera_from_world.row(2).transpose().cast<float>();
    const size_t pixels = static_cast<size_t>(w) * h;
    depth_.resize(pixels);
    ids_.resize(pixels);
    Check(rasterizer_->Render(w, h, clip_from_world.data(), camera_z.data(), depth_.data(),
                              ids_.data()));
    core::ParallelFor(0, h, 8, [&](int64_t begin, int64_t end) {
      for (auto y = static_cast<int>(begin); y < end; ++y) {
        const size_t row = static_cast<size_t>(y) * w;
        for (int x = 0; x < w; ++x) {
          const uint32_t id = ids_[row + x];
          if (id == 0 || id > scene().num_triangles()) {
            resolver.Miss(x, y);
          } else {
            resolver.HitWithoutBarycentrics(x, y, depth_[row + x], id - 1);
          }
        }
      }
    });
  }

 private:
  void Check(bool ok) const {
    if (!ok) {
      throw core::Error::Internal(
          core::StrCat("render backend '", backend(), "': ", rasterizer_->LastError()));
    }
  }

  std::unique_ptr<gl::Rasterizer> rasterizer_;
  std::vector<float> depth_;
  std::vector<uint32_t> ids_;
};

}  // namespace

std::unique_ptr<Renderer> CreateGlRenderer(std::string_view backend,
                                           const RendererOptions& options) {
  return std::make_unique<GlRenderer>(backend, options);
}

}  // namespace posebench::render::internal

#if defined(__SANITIZE_ADDRESS__)
// LeakSanitizer suppressions for every program that links the render library (tests, the CLI,
// benchmarks) in sanitizer builds: Mesa's OSMesa, EGL and DRI drivers and LLVM (llvmpipe's JIT)
// allocate per-process state they never free. Matching is by module, so posebench's own leaks are
// still reported. LeakSanitizer calls this hook at exit; LSAN_OPTIONS=suppressions=... adds more.
extern "C" __attribute__((visibility("default"))) const char* __lsan_default_suppressions() {
  return "leak:libOSMesa.so\n"
         "leak:libEGL_mesa.so\n"
         "leak:libGLX_mesa.so\n"
         "leak:swrast_dri.so\n"
         "leak:libglapi.so\n"
         "leak:libLLVM\n";
}
#endif
