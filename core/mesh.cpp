#include "core/mesh.h"

#include <cmath>

#include "core/error.h"

namespace posebench::core {

Eigen::AlignedBox3f TriangleMesh::Bounds() const {
  Eigen::AlignedBox3f box;
  for (const auto& p : positions) box.extend(p);
  return box;
}

void TriangleMesh::ComputeVertexNormals() {
  std::vector<Eigen::Vector3d> sums(positions.size(), Eigen::Vector3d::Zero());
  for (const auto& t : triangles) {
    const Eigen::Vector3d a = positions[t[0]].cast<double>();
    const Eigen::Vector3d b = positions[t[1]].cast<double>();
    const Eigen::Vector3d c = positions[t[2]].cast<double>();
    const Eigen::Vector3d area_weighted = (b - a).cross(c - a);  // Length = twice the area.
    for (uint32_t v : t) sums[v] += area_weighted;
  }
  normals.resize(positions.size());
  for (size_t i = 0; i < sums.size(); ++i) {
    const double length = sums[i].norm();
    normals[i] =
        length > 0 ? Eigen::Vector3f((sums[i] / length).cast<float>()) : Eigen::Vector3f::UnitZ();
  }
}

double TriangleMesh::SurfaceArea() const {
  double area = 0.0;
  for (const auto& t : triangles) {
    const Eigen::Vector3d a = positions[t[0]].cast<double>();
    const Eigen::Vector3d b = positions[t[1]].cast<double>();
    const Eigen::Vector3d c = positions[t[2]].cast<double>();
    area += 0.5 * (b - a).cross(c - a).norm();
  }
  return area;
}

void TriangleMesh::Validate(std::string_view where) const {
  const size_t n = positions.size();
  for (size_t i = 0; i < n; ++i) {
    if (!positions[i].allFinite())
      throw Error::BadInput(where, StrCat("vertex ", i, " has a non-finite position"));
  }
  for (size_t i = 0; i < triangles.size(); ++i) {
    for (uint32_t v : triangles[i]) {
      if (v >= n)
        throw Error::BadInput(where, StrCat("triangle ", i, " refers to vertex ", v, " of ", n));
    }
  }
  if (!normals.empty() && normals.size() != n)
    throw Error::BadInput(where, "normals do not match the vertex count");
  if (!uvs.empty() && uvs.size() != n)
    throw Error::BadInput(where, "UVs do not match the vertex count");
  if (!triangle_materials.empty()) {
    if (triangle_materials.size() != triangles.size()) {
      throw Error::BadInput(where, "triangle materials do not match the triangle count");
    }
    for (uint32_t m : triangle_materials) {
      if (m >= std::max<size_t>(materials.size(), 1))
        throw Error::BadInput(where, StrCat("material ", m, " does not exist"));
    }
  }
  for (const auto& [name, values] : vertex_int_attributes) {
    if (values.size() != n)
      throw Error::BadInput(where, StrCat("vertex attribute '", name, "' has the wrong size"));
  }
  for (const auto& [name, attribute] : vertex_float_attributes) {
    if (attribute.dimension <= 0 ||
        attribute.values.size() != n * static_cast<size_t>(attribute.dimension)) {
      throw Error::BadInput(where, StrCat("vertex attribute '", name, "' has the wrong size"));
    }
  }
}

}  // namespace posebench::core
