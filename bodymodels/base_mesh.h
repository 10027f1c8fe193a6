// The MakeHuman base mesh of Debian's assimp-testmodels (Collada/human.zae) as one welded,
// connected triangle mesh. Body frame: metres, y up (feet at y = 0, top of head at 1.66 m), the
// body faces +z, so the body's left side is +x. Eyes and detached pieces are dropped; vertex
// indices are stable for a given input file (they define correspondences across poses and shapes).
#pragma once

#include <filesystem>

#include "core/mesh.h"

namespace posebench::bodymodels {

struct BaseMeshSummary {
  size_t file_vertices = 0;       // Vertices of the body mesh as stored (split at UV seams).
  size_t welded_vertices = 0;     // After merging vertices with bit-identical positions.
  size_t dropped_meshes = 0;      // Other meshes of the file (the eyes).
  size_t dropped_components = 0;  // Connected components other than the largest.
};

// Loads `path` with assimp, triangulates, welds vertices with identical positions and keeps the
// largest connected component of the largest mesh. Throws a bad-input Error naming the file when
// it cannot be read or holds no triangles.
core::TriangleMesh LoadBodyMesh(const std::filesystem::path& path,
                                BaseMeshSummary* summary = nullptr);

// LoadBodyMesh of the data file "makehuman"; the error names the Debian package when absent.
core::TriangleMesh LoadMakeHumanMesh(BaseMeshSummary* summary = nullptr);

// Keeps the largest connected component of `mesh` (by vertex count, ties to the lowest vertex
// index), renumbering vertices in their original order. Returns how many components were dropped.
size_t KeepLargestComponent(core::TriangleMesh& mesh);

}  // namespace posebench::bodymodels
