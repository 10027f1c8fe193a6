// The triangle mesh every module exchanges: positions in metres, optional normals and UVs, named
// per-vertex integer attributes (vertex id, part label, instance id) and float attributes (e.g. a
// canonical-surface embedding, 3 floats per vertex), and materials per triangle. Loading from files
// lives in core/mesh_io.h (assimp); this type only holds and checks the data.
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "core/image.h"

namespace posebench::core {

struct Material {
  std::string name;
  Eigen::Vector3f diffuse_rgb = Eigen::Vector3f(0.8f, 0.8f, 0.8f);  // Linear, in [0, 1].
  // Optional RGB(A) 8-bit texture addressed by the mesh's UVs (u right, v up, as in OpenGL).
  std::shared_ptr<const Image<uint8_t>> diffuse_texture;
};

// A float attribute with `dimension` floats per vertex, stored vertex after vertex.
struct VertexFloatAttribute {
  int dimension = 1;
  std::vector<float> values;  // num_vertices * dimension.
};

struct TriangleMesh {
  using Triangle = std::array<uint32_t, 3>;  // Vertex indices, counter-clockwise seen from outside.

  std::vector<Eigen::Vector3f> positions;  // Metres.
  std::vector<Eigen::Vector3f> normals;    // Empty, or one unit normal per vertex.
  std::vector<Eigen::Vector2f> uvs;        // Empty, or one per vertex.
  std::vector<Triangle> triangles;
  std::vector<uint32_t> triangle_materials;  // Empty (all use materials[0]), or one per triangle.
  std::vector<Material> materials;           // May be empty: a default material is implied.
  std::map<std::string, std::vector<int32_t>, std::less<>> vertex_int_attributes;
  std::map<std::string, VertexFloatAttribute, std::less<>> vertex_float_attributes;

  size_t num_vertices() const { return positions.size(); }
  size_t num_triangles() const { return triangles.size(); }

  // Axis-aligned bounds of the positions (empty box for an empty mesh).
  Eigen::AlignedBox3f Bounds() const;
  // Area-weighted vertex normals from the triangles; replaces `normals`.
  void ComputeVertexNormals();
  // Total surface area in square metres.
  double SurfaceArea() const;

  // Throws a bad-input Error naming `where` if indices are out of range, positions are not finite,
  // or an attribute, normal, UV or material array has the wrong size.
  void Validate(std::string_view where) const;
};

}  // namespace posebench::core
