// The EGL context of the egl backend: a GL 3.3 core context without any window system. It prefers
// a hardware EGL device (eglQueryDevicesEXT; a GPU when the machine has one), then Mesa's software
// device, then the surfaceless platform, then the default display; Describe() says which was used.
// Rendering goes to framebuffer objects, so the context is made current without a surface.
#include <cstring>
#include <vector>

#include <EGL/egl.h>
#include <EGL/eglext.h>

#include "render/gl/context.h"

namespace posebench::render::gl {
namespace {

bool HasExtension(const char* extensions, const char* name) {
  if (extensions == nullptr) return false;
  const size_t length = std::strlen(name);
  for (const char* p = extensions; (p = std::strstr(p, name)) != nullptr; p += length) {
    if ((p == extensions || p[-1] == ' ') && (p[length] == ' ' || p[length] == '\0')) return true;
  }
  return false;
}

class EglContext final : public Context {
 public:
  EglContext(EGLDisplay display, EGLContext context, std::string description)
      : display_(display), context_(context), description_(std::move(description)) {}
  ~EglContext() override {
    eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    eglDestroyContext(display_, context_);
    // No eglTerminate: the display is shared by every context of the process (EGL returns the same
    // display for the same device), and terminating it would unload the driver under the others.
  }

  bool MakeCurrent() override {
    if (eglGetCurrentContext() == context_) return true;
    return eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, context_) == EGL_TRUE;
  }
  std::string Describe() const override { return description_; }

 private:
  EGLDisplay display_;
  EGLContext context_;
  std::string description_;
};

// A GL 3.3 core context on `display` (already initialised), or EGL_NO_CONTEXT.
EGLContext MakeContext(EGLDisplay display) {
  if (eglBindAPI(EGL_OPENGL_API) != EGL_TRUE) return EGL_NO_CONTEXT;
  const EGLint config_attributes[] = {EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_NONE};
  EGLConfig config = nullptr;
  EGLint num_configs = 0;
  const bool no_config =
      HasExtension(eglQueryString(display, EGL_EXTENSIONS), "EGL_KHR_no_config_context");
  if (eglChooseConfig(display, config_attributes, &config, 1, &num_configs) != EGL_TRUE ||
      num_configs < 1) {
    if (!no_config) return EGL_NO_CONTEXT;
    config = nullptr;  // EGL_NO_CONFIG_KHR.
  }
  const EGLint context_attributes[] = {EGL_CONTEXT_MAJOR_VERSION,
                                       3,
                                       EGL_CONTEXT_MINOR_VERSION,
                                       3,
                                       EGL_CONTEXT_OPENGL_PROFILE_MASK,
                                       EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT,
                                       EGL_NONE};
  return eglCreateContext(display, config, EGL_NO_CONTEXT, context_attributes);
}

struct Candidate {
  EGLDisplay display;
  std::string description;
};

}  // namespace

std::unique_ptr<Context> CreateContext(std::string* error) {
  std::vector<Candidate> candidates;
  const char* client_extensions = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
  auto get_platform_display = reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(
      eglGetProcAddress("eglGetPlatformDisplayEXT"));
  auto query_devices =
      reinterpret_cast<PFNEGLQUERYDEVICESEXTPROC>(eglGetProcAddress("eglQueryDevicesEXT"));
  auto query_device_string = reinterpret_cast<PFNEGLQUERYDEVICESTRINGEXTPROC>(
      eglGetProcAddress("eglQueryDeviceStringEXT"));
  if (get_platform_display != nullptr && query_devices != nullptr &&
      HasExtension(client_extensions, "EGL_EXT_platform_device")) {
    EGLint num_devices = 0;
    if (query_devices(0, nullptr, &num_devices) == EGL_TRUE && num_devices > 0) {
      std::vector<EGLDeviceEXT> devices(static_cast<size_t>(num_devices));
      query_devices(num_devices, devices.data(), &num_devices);
      std::vector<Candidate> software;
      for (EGLint i = 0; i < num_devices; ++i) {
        const char* extensions = query_device_string != nullptr
                                     ? query_device_string(devices[i], EGL_EXTENSIONS)
                                     : nullptr;
        const bool is_software = HasExtension(extensions, "EGL_MESA_device_software");
        const char* drm =
            query_device_string != nullptr && HasExtension(extensions, "EGL_EXT_device_drm")
                ? query_device_string(devices[i], EGL_DRM_DEVICE_FILE_EXT)
                : nullptr;
        Candidate candidate{
            get_platform_display(EGL_PLATFORM_DEVICE_EXT, devices[i], nullptr),
            std::string("EGL device ") + std::to_string(i) + " of " + std::to_string(num_devices) +
                (is_software
                     ? " (Mesa software device)"
                     : std::string(" (hardware") + (drm ? std::string(", ") + drm : "") + ")")};
        (is_software ? software : candidates).push_back(candidate);
      }
      candidates.insert(candidates.end(), software.begin(), software.end());
    }
  }
  if (get_platform_display != nullptr &&
      HasExtension(client_extensions, "EGL_MESA_platform_surfaceless")) {
    candidates.push_back(
        {get_platform_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr),
         "EGL surfaceless platform"});
  }
  candidates.push_back({eglGetDisplay(EGL_DEFAULT_DISPLAY), "EGL default display"});

  std::string tried;
  for (const Candidate& candidate : candidates) {
    if (candidate.display == EGL_NO_DISPLAY) continue;
    EGLint major = 0;
    EGLint minor = 0;
    if (eglInitialize(candidate.display, &major, &minor) != EGL_TRUE) {
      tried += candidate.description + ": eglInitialize failed; ";
      continue;
    }
    EGLContext context = MakeContext(candidate.display);
    if (context == EGL_NO_CONTEXT) {
      tried += candidate.description + ": no GL 3.3 core context; ";
      eglTerminate(candidate.display);
      continue;
    }
    auto result = std::make_unique<EglContext>(
        candidate.display, context,
        candidate.description + ", EGL " + std::to_string(major) + "." + std::to_string(minor));
    if (!result->MakeCurrent()) {
      tried += candidate.description + ": eglMakeCurrent without a surface failed; ";
      continue;
    }
    return result;
  }
  *error = "no EGL display gives a GL 3.3 core context (" + tried + ")";
  return nullptr;
}

}  // namespace posebench::render::gl
