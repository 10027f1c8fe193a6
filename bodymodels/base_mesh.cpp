#include "bodymodels/base_mesh.h"

#include <array>
#include <map>
#include <numeric>

#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include "core/data_paths.h"
#include "core/error.h"

namespace posebench::bodymodels {

size_t KeepLargestComponent(core::TriangleMesh& mesh) {
  const size_t n = mesh.num_vertices();
  std::vector<uint32_t> parent(n);
  std::iota(parent.begin(), parent.end(), 0u);
  auto find = [&](uint32_t x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  };
  for (const auto& t : mesh.triangles) {
    for (int k = 1; k < 3; ++k) {
      const uint32_t a = find(t[0]), b = find(t[static_cast<size_t>(k)]);
      if (a != b) parent[std::max(a, b)] = std::min(a, b);
    }
  }
  std::vector<uint32_t> count(n, 0);
  for (uint32_t v = 0; v < n; ++v) ++count[find(v)];
  uint32_t best = 0;
  size_t components = 0;
  for (uint32_t v = 0; v < n; ++v) {
    if (find(v) != v) continue;
    ++components;
    if (count[v] > count[best]) best = v;
  }
  if (components <= 1) return 0;
  std::vector<uint32_t> remap(n, UINT32_MAX);
  std::vector<Eigen::Vector3f> positions;
  for (uint32_t v = 0; v < n; ++v) {
    if (find(v) != best) continue;
    remap[v] = static_cast<uint32_t>(positions.size());
    positions.push_back(mesh.positions[v]);
  }
  std::vector<core::TriangleMesh::Triangle> triangles;
  for (const auto& t : mesh.triangles)
    if (remap[t[0]] != UINT32_MAX) triangles.push_back({remap[t[0]], remap[t[1]], remap[t[2]]});
  core::TriangleMesh kept;
  kept.positions = std::move(positions);
  kept.triangles = std::move(triangles);
  mesh = std::move(kept);
  return components - 1;
}

core::TriangleMesh LoadBodyMesh(const std::filesystem::path& path, BaseMeshSummary* summary) {
  Assimp::Importer importer;
  const aiScene* scene = importer.ReadFile(path.string(), aiProcess_Triangulate);
  if (scene == nullptr || scene->mNumMeshes == 0)
    throw core::Error::BadInput(path.string(),
                                core::StrCat("cannot read a mesh: ", importer.GetErrorString()));
  // The body is the mesh with the most triangles; the others (eyes) are dropped.
  unsigned body = 0;
  for (unsigned i = 1; i < scene->mNumMeshes; ++i)
    if (scene->mMeshes[i]->mNumFaces > scene->mMeshes[body]->mNumFaces) body = i;
  const aiMesh* in = scene->mMeshes[body];
  BaseMeshSummary s;
  s.file_vertices = in->mNumVertices;
  s.dropped_meshes = scene->mNumMeshes - 1;

  // Weld vertices split at UV seams: bit-identical positions become one vertex, numbered in order
  // of first appearance, so indices are a pure function of the file.
  core::TriangleMesh mesh;
  std::map<std::array<float, 3>, uint32_t> index_of;
  std::vector<uint32_t> remap(in->mNumVertices);
  for (unsigned v = 0; v < in->mNumVertices; ++v) {
    const aiVector3D& p = in->mVertices[v];
    const auto [it, inserted] = index_of.emplace(std::array<float, 3>{p.x, p.y, p.z},
                                                 static_cast<uint32_t>(index_of.size()));
    if (inserted) mesh.positions.emplace_back(p.x, p.y, p.z);
    remap[v] = it->second;
  }
  for (unsigned f = 0; f < in->mNumFaces; ++f) {
    const aiFace& face = in->mFaces[f];
    if (face.mNumIndices != 3) continue;  // Points and lines left by the triangulation.
    const uint32_t a = remap[face.mIndices[0]], b = remap[face.mIndices[1]],
                   c = remap[face.mIndices[2]];
    if (a == b || b == c || a == c) continue;
    mesh.triangles.push_back({a, b, c});
  }
  if (mesh.triangles.empty()) throw core::Error::BadInput(path.string(), "mesh has no triangles");
  s.welded_vertices = mesh.num_vertices();
  s.dropped_components = KeepLargestComponent(mesh);
  mesh.Validate(path.string());
  if (summary != nullptr) *summary = s;
  return mesh;
}

core::TriangleMesh LoadMakeHumanMesh(BaseMeshSummary* summary) {
  return LoadBodyMesh(core::RequireDataFile("makehuman"), summary);
}

}  // namespace posebench::bodymodels
