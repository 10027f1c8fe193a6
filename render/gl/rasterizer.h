// The interface between the render library and its GL backends, which are shared objects loaded
// at run time (libposebench_render_osmesa.so, libposebench_render_egl.so) so that OSMesa and
// libGL/libOpenGL never share one link: each carries its own GL dispatch, and linked together one
// silently takes the other's entry points. Only plain types cross this boundary.
//
// Each library exports PosebenchCreateRasterizer (kCreateRasterizerSymbol). A rasterizer owns its
// GL context and makes it current on the calling thread in every call.
#pragma once

#include <cstddef>
#include <cstdint>

namespace posebench::render::gl {

class Rasterizer {
 public:
  virtual ~Rasterizer() = default;
  // GL vendor, renderer and version strings, and the device used (EGL).
  virtual const char* Describe() const = 0;
  // Replaces the geometry: xyz per vertex, 3 vertex indices per triangle. False on GL errors.
  virtual bool SetMesh(const float* xyz, uint32_t num_vertices, const uint32_t* indices,
                       uint32_t num_triangles) = 0;
  // New positions for vertices [begin, end) of the current mesh (xyz points at vertex `begin`).
  virtual bool UpdatePositions(const float* xyz, uint32_t begin, uint32_t end) = 0;
  // Draws the mesh into a width x height float depth + R32UI id target and reads both back.
  // clip_from_world is column-major; camera_z is the row giving the camera-frame z of a world
  // point (z = dot(camera_z, (p, 1))). Output rows are image rows v = 0, 1, ...; depth is camera z
  // in metres (0 where nothing is drawn), ids are gl_PrimitiveID + 1 (0 = nothing).
  virtual bool Render(int width, int height, const float clip_from_world[16],
                      const float camera_z[4], float* depth_out, uint32_t* id_out) = 0;
  virtual const char* LastError() const = 0;
};

// Returns nullptr and writes a message to `error` when no context can be created.
using CreateRasterizerFunction = Rasterizer* (*)(char* error, size_t error_size);
inline constexpr const char* kCreateRasterizerSymbol = "PosebenchCreateRasterizer";

}  // namespace posebench::render::gl
