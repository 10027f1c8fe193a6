// The scene as every backend sees it: all meshes concatenated into one vertex array and one
// triangle array (global vertex indices), with materials, normals, UVs and attributes merged, so a
// hit is identified by one triangle index. Private to render/.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/mesh.h"

namespace posebench::render::internal {

struct SceneData {
  // x, y, z per vertex, followed by 4 padding floats (Embree reads vertices with 16-byte loads).
  std::vector<float> positions;
  std::vector<uint32_t> triangles;           // 3 global vertex indices per triangle.
  std::vector<Eigen::Vector3f> normals;      // One per vertex.
  std::vector<Eigen::Vector2f> uvs;          // One per vertex, or empty when no mesh has UVs.
  std::vector<uint32_t> triangle_materials;  // Index into materials, one per triangle.
  std::vector<core::Material> materials;     // At least one.
  std::map<std::string, core::VertexFloatAttribute, std::less<>> float_attributes;  // 0 if absent.
  std::map<std::string, std::vector<int32_t>, std::less<>>
      int_attributes;                    // kNoAttribute if absent.
  std::vector<size_t> vertex_offsets;    // num_meshes + 1 entries.
  std::vector<size_t> triangle_offsets;  // num_meshes + 1 entries.
  // Meshes whose vertex normals must be recomputed from the positions before they are used.
  std::vector<bool> normals_stale;

  size_t num_vertices() const { return vertex_offsets.back(); }
  size_t num_triangles() const { return triangle_offsets.back(); }
  size_t num_meshes() const { return vertex_offsets.size() - 1; }
  Eigen::Vector3f Position(uint32_t vertex) const {
    return Eigen::Vector3f(positions[3 * vertex], positions[3 * vertex + 1],
                           positions[3 * vertex + 2]);
  }

  // Builds the merged scene; throws a bad-input Error if a mesh is invalid or there is no triangle.
  static SceneData FromMeshes(std::span<const core::TriangleMesh> meshes);
  // Area-weighted vertex normals of the stale meshes, from the current positions.
  void RefreshNormals();
};

}  // namespace posebench::render::internal
