// A headless GL 3.3 core context, implemented once per backend library (osmesa_context.cpp,
// egl_context.cpp). Private to the GL backends.
#pragma once

#include <memory>
#include <string>

namespace posebench::render::gl {

class Context {
 public:
  virtual ~Context() = default;
  // Makes the context current on the calling thread; false on failure.
  virtual bool MakeCurrent() = 0;
  // Which platform and device, e.g. "OSMesa" or "EGL device 0 of 2 (EGL_MESA_device_software)".
  virtual std::string Describe() const = 0;
};

// nullptr with *error set when no GL 3.3 core context can be made.
std::unique_ptr<Context> CreateContext(std::string* error);

}  // namespace posebench::render::gl
