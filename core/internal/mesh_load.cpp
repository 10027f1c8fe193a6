// LoadMesh of core/mesh_io.h: assimp import between the input checks
// (core/internal/assimp_guards.h), then the scene merged into one TriangleMesh.
#include <cmath>
#include <map>
#include <string>
#include <system_error>

#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include "core/error.h"
#include "core/internal/assimp_guards.h"
#include "core/internal/one_line.h"
#include "core/internal/texture_decode.h"
#include "core/mesh_io.h"

namespace posebench::core {
namespace {

Material ConvertMaterial(const aiMaterial& source, internal::TextureLoader* textures) {
  Material material;
  aiString name;
  if (source.Get(AI_MATKEY_NAME, name) == AI_SUCCESS) material.name = name.C_Str();
  aiColor3D diffuse;
  if (source.Get(AI_MATKEY_COLOR_DIFFUSE, diffuse) == AI_SUCCESS) {
    material.diffuse_rgb =
        Eigen::Vector3f(diffuse.r, diffuse.g, diffuse.b).cwiseMax(0.0f).cwiseMin(1.0f);
  }
  aiString texture;
  if (textures != nullptr && source.GetTexture(aiTextureType_DIFFUSE, 0, &texture) == AI_SUCCESS &&
      texture.length > 0) {
    material.diffuse_texture = textures->Load(texture.C_Str());
  }
  return material;
}

}  // namespace

TriangleMesh LoadMesh(const std::filesystem::path& path, const MeshLoadOptions& options) {
  const std::string where = path.string();
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw Error::BadInput(where, "no such file");
  if (!(options.scale > 0.0 && std::isfinite(options.scale)))
    throw Error::BadInput(where, StrCat("mesh scale must be positive, got ", options.scale));

  {
    internal::GuardedFile file(path);
    internal::CheckAssimpInput(file, where);
  }
  Assimp::Importer importer;
  importer.SetPropertyInteger(AI_CONFIG_PP_SBP_REMOVE,
                              aiPrimitiveType_POINT | aiPrimitiveType_LINE);
  // Import first, check what the importer built, then post-process (assimp's post-processing
  // trusts the node tree and the faces: core/internal/assimp_guards.h).
  const aiScene* scene = importer.ReadFile(where, 0);
  auto refuse = [&] {
    return Error::BadInput(
        where, StrCat("cannot load mesh: ", internal::OneLine(importer.GetErrorString())));
  };
  if (scene == nullptr || (scene->mFlags & AI_SCENE_FLAGS_INCOMPLETE) != 0) throw refuse();
  internal::CheckImportedScene(*scene, where);
  scene = importer.ApplyPostProcessing(aiProcess_Triangulate | aiProcess_JoinIdenticalVertices |
                                       aiProcess_SortByPType | aiProcess_PreTransformVertices |
                                       aiProcess_GenSmoothNormals);
  if (scene == nullptr) throw refuse();

  TriangleMesh mesh;
  internal::TextureLoader textures(*scene, path.parent_path(), where);
  // Materials used by some triangle mesh, renumbered densely in order of first use.
  std::map<unsigned, uint32_t> material_index;
  bool any_uvs = false;
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    const aiMesh& part = *scene->mMeshes[m];
    if ((part.mPrimitiveTypes & aiPrimitiveType_TRIANGLE) != 0 && part.HasTextureCoords(0))
      any_uvs = true;
  }
  const float scale = static_cast<float>(options.scale);
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    const aiMesh& part = *scene->mMeshes[m];
    if ((part.mPrimitiveTypes & aiPrimitiveType_TRIANGLE) == 0 || part.mNumFaces == 0) continue;
    const auto [it, added] =
        material_index.emplace(part.mMaterialIndex, static_cast<uint32_t>(material_index.size()));
    if (added) {
      mesh.materials.push_back(part.mMaterialIndex < scene->mNumMaterials
                                   ? ConvertMaterial(*scene->mMaterials[part.mMaterialIndex],
                                                     options.load_textures ? &textures : nullptr)
                                   : Material{});
    }
    const auto base = static_cast<uint32_t>(mesh.positions.size());
    for (unsigned v = 0; v < part.mNumVertices; ++v) {
      const aiVector3D& p = part.mVertices[v];
      mesh.positions.emplace_back(p.x * scale, p.y * scale, p.z * scale);
      Eigen::Vector3f n = Eigen::Vector3f::UnitZ();
      if (part.HasNormals()) {
        const aiVector3D& source = part.mNormals[v];
        const Eigen::Vector3f candidate(source.x, source.y, source.z);
        if (candidate.allFinite() && candidate.norm() > 0.0f) n = candidate.normalized();
      }
      mesh.normals.push_back(n);
      if (any_uvs) {
        mesh.uvs.push_back(part.HasTextureCoords(0) ? Eigen::Vector2f(part.mTextureCoords[0][v].x,
                                                                      part.mTextureCoords[0][v].y)
                                                    : Eigen::Vector2f::Zero());
      }
    }
    for (unsigned f = 0; f < part.mNumFaces; ++f) {
      const aiFace& face = part.mFaces[f];
      if (face.mNumIndices != 3) continue;
      mesh.triangles.push_back(
          {base + face.mIndices[0], base + face.mIndices[1], base + face.mIndices[2]});
      mesh.triangle_materials.push_back(it->second);
    }
  }
  if (mesh.triangles.empty()) throw Error::BadInput(where, "the file holds no triangles");
  if (mesh.materials.size() <= 1) mesh.triangle_materials.clear();
  mesh.Validate(where);
  return mesh;
}

}  // namespace posebench::core
