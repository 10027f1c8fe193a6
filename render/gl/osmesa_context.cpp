// The OSMesa context of the osmesa backend: a GL 3.3 core context on Mesa's off-screen renderer
// (llvmpipe). Rendering goes to framebuffer objects; the 1x1 colour buffer OSMesa needs to make a
// context current is never drawn into. llvmpipe's thread count is $LP_NUM_THREADS.
#include <array>
#include <cstdint>

#include <GL/osmesa.h>

#include "render/gl/context.h"

namespace posebench::render::gl {
namespace {

class OsmesaContext final : public Context {
 public:
  explicit OsmesaContext(OSMesaContext context) : context_(context) {}
  ~OsmesaContext() override { OSMesaDestroyContext(context_); }

  bool MakeCurrent() override {
    return OSMesaMakeCurrent(context_, pixel_.data(), GL_UNSIGNED_BYTE, 1, 1) == GL_TRUE;
  }
  std::string Describe() const override { return "OSMesa off-screen context"; }

 private:
  OSMesaContext context_;
  std::array<uint8_t, 4> pixel_{};
};

}  // namespace

std::unique_ptr<Context> CreateContext(std::string* error) {
  const int attributes[] = {OSMESA_FORMAT,
                            OSMESA_RGBA,
                            OSMESA_DEPTH_BITS,
                            0,
                            OSMESA_STENCIL_BITS,
                            0,
                            OSMESA_ACCUM_BITS,
                            0,
                            OSMESA_PROFILE,
                            OSMESA_CORE_PROFILE,
                            OSMESA_CONTEXT_MAJOR_VERSION,
                            3,
                            OSMESA_CONTEXT_MINOR_VERSION,
                            3,
                            0};
  OSMesaContext context = OSMesaCreateContextAttribs(attributes, nullptr);
  if (context == nullptr) {
    *error = "OSMesaCreateContextAttribs failed to create a GL 3.3 core context";
    return nullptr;
  }
  auto result = std::make_unique<OsmesaContext>(context);
  if (!result->MakeCurrent()) {
    *error = "OSMesaMakeCurrent failed";
    return nullptr;
  }
  return result;
}

}  // namespace posebench::render::gl
