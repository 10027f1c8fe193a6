// The mesh writers of core/mesh_io.h: binary little-endian PLY and Wavefront OBJ + MTL.
#include <algorithm>
#include <bit>
#include <cstdarg>
#include <cstdio>
#include <cstring>
#include <string>
#include <string_view>

#include "core/error.h"
#include "core/file.h"
#include "core/mesh_io.h"
#include "core/png.h"

namespace posebench::core {
namespace {

static_assert(std::endian::native == std::endian::little,
              "PLY writer assumes a little-endian host");

// Appends the bytes of a float, int32 or uint8 as they are in memory (little-endian, above).
template <typename T>
void AppendBytes(std::string& out, T value) {
  char bytes[sizeof(T)];
  std::memcpy(bytes, &value, sizeof(T));
  out.append(bytes, sizeof(T));
}

__attribute__((format(printf, 2, 3))) void AppendFormatted(std::string& out, const char* format,
                                                           ...) {
  char buffer[160];
  va_list args;
  va_start(args, format);
  const int n = std::vsnprintf(buffer, sizeof(buffer), format, args);
  va_end(args);
  out.append(buffer, static_cast<size_t>(std::clamp(n, 0, static_cast<int>(sizeof(buffer)) - 1)));
}

std::string EncodePly(const TriangleMesh& mesh, const PlyWriteOptions& options,
                      std::string_view where) {
  mesh.Validate(where);
  const size_t n = mesh.num_vertices();
  if (!options.vertex_rgb.empty() && options.vertex_rgb.size() != n) {
    throw Error::BadInput(
        where, StrCat(options.vertex_rgb.size(), " PLY vertex colours for ", n, " vertices"));
  }
  const bool normals = options.normals && !mesh.normals.empty();
  const bool rgb = !options.vertex_rgb.empty();
  const bool uvs = options.uvs && !mesh.uvs.empty();
  const bool attributes = options.vertex_attributes;
  std::string header = "ply\nformat binary_little_endian 1.0\n";
  if (!options.comment.empty()) header += StrCat("comment ", options.comment, "\n");
  header +=
      StrCat("element vertex ", n, "\nproperty float x\nproperty float y\n", "property float z\n");
  if (normals) header += "property float nx\nproperty float ny\nproperty float nz\n";
  if (rgb) header += "property uchar red\nproperty uchar green\nproperty uchar blue\n";
  if (uvs) header += "property float s\nproperty float t\n";
  if (attributes) {
    for (const auto& [name, values] : mesh.vertex_int_attributes)
      header += StrCat("property int ", name, "\n");
    for (const auto& [name, attribute] : mesh.vertex_float_attributes) {
      for (int k = 0; k < attribute.dimension; ++k) {
        header += attribute.dimension == 1 ? StrCat("property float ", name, "\n")
                                           : StrCat("property float ", name, "_", k, "\n");
      }
    }
  }
  header += StrCat("element face ", mesh.num_triangles(),
                   "\nproperty list uchar int vertex_indices\nend_header\n");

  std::string body;
  body.reserve(n * 40 + mesh.num_triangles() * 13);
  for (size_t v = 0; v < n; ++v) {
    // float * 1.0 in double rounds back to the same float: the default scale changes no byte.
    for (int k = 0; k < 3; ++k)
      AppendBytes(body, static_cast<float>(mesh.positions[v][k] * options.position_scale));
    if (normals)
      for (int k = 0; k < 3; ++k) AppendBytes(body, mesh.normals[v][k]);
    if (rgb)
      for (int k = 0; k < 3; ++k) AppendBytes(body, options.vertex_rgb[v][k]);
    if (uvs)
      for (int k = 0; k < 2; ++k) AppendBytes(body, mesh.uvs[v][k]);
    if (!attributes) continue;
    for (const auto& [name, values] : mesh.vertex_int_attributes) AppendBytes(body, values[v]);
    for (const auto& [name, attribute] : mesh.vertex_float_attributes) {
      for (int k = 0; k < attribute.dimension; ++k)
        AppendBytes(body, attribute.values[v * attribute.dimension + k]);
    }
  }
  for (const auto& t : mesh.triangles) {
    body.push_back(3);
    for (uint32_t index : t) AppendBytes(body, static_cast<int32_t>(index));
  }
  return header + body;
}

}  // namespace

std::string EncodeMeshPly(const TriangleMesh& mesh, const PlyWriteOptions& options) {
  return EncodePly(mesh, options, "PLY mesh");
}

void WriteMeshPly(const std::filesystem::path& path, const TriangleMesh& mesh,
                  const PlyWriteOptions& options) {
  WriteFileAtomically(path, EncodePly(mesh, options, path.string()));
}

void WriteMeshObj(const std::filesystem::path& path, const TriangleMesh& mesh) {
  mesh.Validate(path.string());
  const std::string stem = path.stem().string();
  const bool has_materials = !mesh.materials.empty();
  std::string obj = "# written by posebench\n";
  if (has_materials) {
    std::string mtl = "# written by posebench\n";
    for (size_t i = 0; i < mesh.materials.size(); ++i) {
      const Material& material = mesh.materials[i];
      AppendFormatted(mtl, "newmtl m%zu\nKd %.6g %.6g %.6g\n", i, material.diffuse_rgb.x(),
                      material.diffuse_rgb.y(), material.diffuse_rgb.z());
      if (material.diffuse_texture != nullptr) {
        const std::string texture_name = StrCat(stem, "_", i, ".png");
        WritePng(path.parent_path() / texture_name, material.diffuse_texture->view());
        mtl += StrCat("map_Kd ", texture_name, "\n");
      }
    }
    WriteFileAtomically(path.parent_path() / (stem + ".mtl"), mtl);
    obj += StrCat("mtllib ", stem, ".mtl\n");
  }
  for (const auto& p : mesh.positions)
    AppendFormatted(obj, "v %.9g %.9g %.9g\n", p.x(), p.y(), p.z());
  for (const auto& n : mesh.normals)
    AppendFormatted(obj, "vn %.9g %.9g %.9g\n", n.x(), n.y(), n.z());
  for (const auto& uv : mesh.uvs) AppendFormatted(obj, "vt %.9g %.9g\n", uv.x(), uv.y());
  const bool has_normals = !mesh.normals.empty();
  const bool has_uvs = !mesh.uvs.empty();
  uint32_t current_material = UINT32_MAX;
  for (size_t f = 0; f < mesh.triangles.size(); ++f) {
    if (has_materials) {
      const uint32_t material = mesh.triangle_materials.empty() ? 0 : mesh.triangle_materials[f];
      if (material != current_material) {
        AppendFormatted(obj, "usemtl m%u\n", material);
        current_material = material;
      }
    }
    obj += 'f';
    for (uint32_t index : mesh.triangles[f]) {
      const uint32_t i = index + 1;  // OBJ indices start at 1.
      if (has_uvs && has_normals) {
        AppendFormatted(obj, " %u/%u/%u", i, i, i);
      } else if (has_uvs) {
        AppendFormatted(obj, " %u/%u", i, i);
      } else if (has_normals) {
        AppendFormatted(obj, " %u//%u", i, i);
      } else {
        AppendFormatted(obj, " %u", i);
      }
    }
    obj += '\n';
  }
  WriteFileAtomically(path, obj);
}

}  // namespace posebench::core
