// Mesh files to and from core::TriangleMesh. Loading goes through assimp, so OBJ, PLY, STL,
// Collada (.dae and zipped .zae), 3DS, glTF and the other formats assimp reads all work; every
// mesh of the file is merged into one TriangleMesh (node transforms applied, polygons
// triangulated, identical vertices joined), keeping each part's material as a triangle material.
// Writers produce binary little-endian PLY and Wavefront OBJ (+ MTL), atomically.
// Implemented in core/internal/: mesh_load.cpp (import), assimp_guards.cpp and collada_guard.cpp
// (input checks before assimp), texture_decode.cpp, mesh_write.cpp.
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "core/mesh.h"

namespace posebench::core {

struct MeshLoadOptions {
  // Multiplies every position, e.g. 0.001 for a model stored in millimetres.
  double scale = 1.0;
  // Decode the diffuse textures (embedded, or files next to the mesh). A texture file that cannot
  // be found or decoded is skipped with a warning; the material keeps its diffuse colour.
  bool load_textures = true;
};

// Loads every triangle of `path`. Normals come from the file when present, otherwise they are
// computed (smooth, area-weighted); UVs are kept when any part has them (zeros for parts that do
// not). Points and lines are dropped. Throws a bad-input Error naming the file when it is missing,
// cannot be parsed, or holds no triangle.
TriangleMesh LoadMesh(const std::filesystem::path& path, const MeshLoadOptions& options = {});

// What the PLY writer stores besides positions and faces. The defaults store everything the mesh
// has.
struct PlyWriteOptions {
  // Multiplies every position (in double, then rounded to float), e.g. 1000 for a model stored in
  // millimetres as BOP's are.
  double position_scale = 1.0;
  // The header's comment line, "comment <comment>"; none when empty. One line: no newline.
  std::string comment = "written by posebench";
  // Empty, or one 8-bit RGB colour per vertex, stored as "uchar red green blue" after the normals.
  std::vector<std::array<uint8_t, 3>> vertex_rgb;
  // Store the mesh's normals, UVs and vertex attributes when it has them.
  bool normals = true;
  bool uvs = true;
  bool vertex_attributes = true;
};

// Binary little-endian PLY: x y z, then nx ny nz when there are normals, red green blue when
// options.vertex_rgb is given, s t when there are UVs, one int property per integer vertex
// attribute and one float property per float attribute component (named "<name>" or
// "<name>_<k>" for dimension > 1); faces as "list uchar int vertex_indices". Materials are not
// stored. Throws a bad-input Error when the mesh fails Validate or vertex_rgb has another size.
std::string EncodeMeshPly(const TriangleMesh& mesh, const PlyWriteOptions& options = {});
// EncodeMeshPly's bytes written atomically to `path` (errors name it).
void WriteMeshPly(const std::filesystem::path& path, const TriangleMesh& mesh,
                  const PlyWriteOptions& options = {});

// Wavefront OBJ with positions, normals and UVs when present. When the mesh has materials, a
// "<stem>.mtl" is written next to it (diffuse colour Kd, and map_Kd "<stem>_<i>.png" for each
// textured material, the PNG written too) and the faces are grouped by "usemtl". Every file is
// written atomically.
void WriteMeshObj(const std::filesystem::path& path, const TriangleMesh& mesh);

}  // namespace posebench::core
