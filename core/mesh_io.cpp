#include "core/mesh_io.h"

#include <algorithm>
#include <bit>
#include <cctype>
#include <cstdarg>
#include <cstdio>
#include <cstring>
#include <map>
#include <set>
#include <string>
#include <vector>

#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "core/error.h"
#include "core/file.h"
#include "core/internal/one_line.h"
#include "core/log.h"
#include "core/png.h"

namespace posebench::core {
namespace {

static_assert(std::endian::native == std::endian::little,
              "PLY writer assumes a little-endian host");

using Texture = std::shared_ptr<const Image<uint8_t>>;

// Uncompressed or run-length encoded true-colour / grey TGA (types 2, 3, 10, 11), which OpenCV's
// codecs do not read but older mesh formats reference (e.g. Collada's duck). Returns an empty image
// for anything else.
Image<uint8_t> DecodeTga(std::string_view bytes) {
  const auto* p = reinterpret_cast<const uint8_t*>(bytes.data());
  if (bytes.size() < 18) return {};
  const int id_length = p[0];
  const int colour_map_type = p[1];
  const int type = p[2];
  const int width = p[12] | (p[13] << 8);
  const int height = p[14] | (p[15] << 8);
  const int bits = p[16];
  const bool top_down = (p[17] & 0x20) != 0;
  const bool rle = type == 10 || type == 11;
  const bool grey = type == 3 || type == 11;
  if (colour_map_type != 0 || !(type == 2 || type == 3 || type == 10 || type == 11)) return {};
  const int bytes_per_pixel = bits / 8;
  if (grey ? bits != 8 : (bits != 24 && bits != 32)) return {};
  if (width <= 0 || height <= 0 || width > 16384 || height > 16384) return {};
  const int channels = grey ? 1 : bytes_per_pixel;
  Image<uint8_t> image(width, height, channels);
  size_t pos = 18 + static_cast<size_t>(id_length);
  const size_t num_pixels = static_cast<size_t>(width) * height;
  size_t pixel = 0;
  auto put = [&](const uint8_t* src) {
    const int x = static_cast<int>(pixel % width);
    const int row = static_cast<int>(pixel / width);
    const int y = top_down ? row : height - 1 - row;
    uint8_t* dst = &image(x, y);
    if (grey) {
      dst[0] = src[0];
    } else {
      dst[0] = src[2];  // TGA stores BGR(A).
      dst[1] = src[1];
      dst[2] = src[0];
      if (channels == 4) dst[3] = src[3];
    }
    ++pixel;
  };
  while (pixel < num_pixels) {
    if (!rle) {
      if (pos + bytes_per_pixel > bytes.size()) return {};
      put(p + pos);
      pos += bytes_per_pixel;
      continue;
    }
    if (pos >= bytes.size()) return {};
    const int header = p[pos++];
    const size_t count = static_cast<size_t>(header & 0x7f) + 1;
    if (pixel + count > num_pixels) return {};
    if (header & 0x80) {
      if (pos + bytes_per_pixel > bytes.size()) return {};
      for (size_t i = 0; i < count; ++i) put(p + pos);
      pos += bytes_per_pixel;
    } else {
      if (pos + count * bytes_per_pixel > bytes.size()) return {};
      for (size_t i = 0; i < count; ++i, pos += bytes_per_pixel) put(p + pos);
    }
  }
  return image;
}

// Compressed image bytes (PNG, JPEG, BMP, TGA, ...) to an 8-bit grey, RGB or RGBA image; empty when
// they cannot be decoded.
Image<uint8_t> DecodeImage(std::string_view bytes, std::string_view format_hint) {
  std::string hint(format_hint);
  std::transform(hint.begin(), hint.end(), hint.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (hint == "tga") return DecodeTga(bytes);
  const cv::Mat encoded(1, static_cast<int>(bytes.size()), CV_8UC1,
                        const_cast<char*>(bytes.data()));
  cv::Mat decoded = cv::imdecode(encoded, cv::IMREAD_UNCHANGED);
  if (decoded.empty()) return DecodeTga(bytes);
  if (decoded.depth() == CV_16U) decoded.convertTo(decoded, CV_8U, 1.0 / 257.0);
  if (decoded.depth() != CV_8U) return {};
  const int channels = decoded.channels();
  if (channels != 1 && channels != 3 && channels != 4) return {};
  Image<uint8_t> image(decoded.cols, decoded.rows, channels);
  for (int y = 0; y < decoded.rows; ++y) {
    const uint8_t* src = decoded.ptr<uint8_t>(y);
    uint8_t* dst = image.view().Row(y);
    for (int x = 0; x < decoded.cols; ++x, src += channels, dst += channels) {
      if (channels == 1) {
        dst[0] = src[0];
      } else {  // OpenCV decodes to BGR(A).
        dst[0] = src[2];
        dst[1] = src[1];
        dst[2] = src[0];
        if (channels == 4) dst[3] = src[3];
      }
    }
  }
  return image;
}

std::string Lowercase(std::string text) {
  std::transform(text.begin(), text.end(), text.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return text;
}

// Finds and decodes the texture a material names, caching by path so that shared textures are
// decoded once.
class TextureLoader {
 public:
  TextureLoader(const aiScene& scene, std::filesystem::path folder, std::string mesh_name)
      : scene_(scene), folder_(std::move(folder)), mesh_name_(std::move(mesh_name)) {}

  Texture Load(const std::string& reference) {
    if (auto it = cache_.find(reference); it != cache_.end()) return it->second;
    Image<uint8_t> image = Decode(reference);
    Texture texture;
    if (image.empty()) {
      LogWarning(mesh_name_, ": texture '", reference,
                 "' not found or not decodable; using the diffuse colour");
    } else {
      texture = std::make_shared<const Image<uint8_t>>(std::move(image));
    }
    cache_.emplace(reference, texture);
    return texture;
  }

 private:
  Image<uint8_t> Decode(const std::string& reference) {
    if (const aiTexture* embedded = scene_.GetEmbeddedTexture(reference.c_str())) {
      if (embedded->mHeight == 0) {  // Compressed file bytes; mWidth is their size.
        return DecodeImage(
            std::string_view(reinterpret_cast<const char*>(embedded->pcData), embedded->mWidth),
            embedded->achFormatHint);
      }
      Image<uint8_t> image(static_cast<int>(embedded->mWidth), static_cast<int>(embedded->mHeight),
                           4);
      for (unsigned y = 0; y < embedded->mHeight; ++y) {
        for (unsigned x = 0; x < embedded->mWidth; ++x) {
          const aiTexel& t = embedded->pcData[y * embedded->mWidth + x];
          uint8_t* dst = &image(static_cast<int>(x), static_cast<int>(y));
          dst[0] = t.r;
          dst[1] = t.g;
          dst[2] = t.b;
          dst[3] = t.a;
        }
      }
      return image;
    }
    std::string relative = reference;
    std::replace(relative.begin(), relative.end(), '\\', '/');
    const std::filesystem::path candidate(relative);
    for (const std::filesystem::path& path :
         {candidate.is_absolute() ? candidate : folder_ / candidate,
          folder_ / candidate.filename()}) {
      std::error_code ec;
      if (!std::filesystem::is_regular_file(path, ec)) continue;
      std::string extension = Lowercase(path.extension().string());
      if (!extension.empty()) extension.erase(0, 1);
      return DecodeImage(ReadFileToString(path), extension);
    }
    return {};
  }

  const aiScene& scene_;
  std::filesystem::path folder_;
  std::string mesh_name_;
  std::map<std::string, Texture> cache_;
};

Material ConvertMaterial(const aiMaterial& source, TextureLoader* textures) {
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

void AppendFloat(std::string& out, float value) {
  char bytes[4];
  std::memcpy(bytes, &value, 4);
  out.append(bytes, 4);
}

void AppendInt(std::string& out, int32_t value) {
  char bytes[4];
  std::memcpy(bytes, &value, 4);
  out.append(bytes, 4);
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

// Debian's assimp 5.2.5 loops forever on PLY files with a malformed header (one that never ends,
// or an unreadable element or property line: found by fuzzing, docs/fuzzing.md). assimp picks the
// PLY importer by extension or by a leading "ply" line, so such files get their header checked
// first: printable ASCII, format / element / property lines as the PLY grammar has them, and an
// end_header within 1 MiB.
void CheckPlyHeader(const std::filesystem::path& path, const std::string& where) {
  std::FILE* file = std::fopen(path.c_str(), "rb");
  if (file == nullptr) return;  // assimp reports it.
  std::string head(size_t{1} << 20, '\0');
  head.resize(std::fread(head.data(), 1, head.size(), file));
  std::fclose(file);
  std::string extension = path.extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  const bool ply_content =
      head.size() >= 4 && head.compare(0, 3, "ply") == 0 && (head[3] == '\n' || head[3] == '\r');
  if (extension != ".ply" && !ply_content) return;
  static const std::set<std::string, std::less<>> kTypes = {
      "char", "uchar", "short", "ushort", "int",   "uint",   "float",   "double",
      "int8", "uint8", "int16", "uint16", "int32", "uint32", "float32", "float64"};
  auto bad = [&](size_t line, std::string_view what) {
    return Error::BadInput(StrCat(where, ":", line), StrCat("bad PLY header: ", what));
  };
  size_t pos = 0;
  for (size_t line = 1;; ++line) {
    const size_t end = head.find('\n', pos);
    if (end == std::string::npos) throw bad(line, "no end_header line in the first MiB");
    std::string text = head.substr(pos, end - pos);
    pos = end + 1;
    if (!text.empty() && text.back() == '\r') text.pop_back();
    for (const char c : text) {
      if (static_cast<unsigned char>(c) < 0x20 && c != '\t') throw bad(line, "control character");
      if (static_cast<unsigned char>(c) >= 0x7f) throw bad(line, "non-ASCII character");
    }
    std::vector<std::string> t;
    for (size_t i = 0; i < text.size();) {
      const size_t j = text.find_first_of(" \t", i);
      if (j != i) t.push_back(text.substr(i, j == std::string::npos ? std::string::npos : j - i));
      if (j == std::string::npos) break;
      i = j + 1;
    }
    if (line == 1) {
      if (t.size() != 1 || t[0] != "ply") throw bad(line, "first line must be 'ply'");
      continue;
    }
    if (t.empty()) continue;
    const std::string& word = t[0];
    const bool digits =
        t.size() == 3 && !t[2].empty() &&
        std::all_of(t[2].begin(), t[2].end(), [](unsigned char c) { return std::isdigit(c) != 0; });
    if (word == "end_header") return;
    // Other lines (comments, and free text some exporters write) are left to assimp.
    if (word != "format" && word != "element" && word != "property") continue;
    if (word == "format" && t.size() == 3 &&
        (t[1] == "ascii" || t[1] == "binary_little_endian" || t[1] == "binary_big_endian"))
      continue;
    if (word == "element" && digits && t[2].size() <= 10) continue;
    if (word == "property" && t.size() == 3 && kTypes.contains(t[1])) continue;
    if (word == "property" && t.size() == 5 && t[1] == "list" && kTypes.contains(t[2]) &&
        kTypes.contains(t[3]))
      continue;
    throw bad(line, StrCat("unexpected line '", internal::OneLine(text.substr(0, 60)), "'"));
  }
}

}  // namespace

TriangleMesh LoadMesh(const std::filesystem::path& path, const MeshLoadOptions& options) {
  const std::string where = path.string();
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw Error::BadInput(where, "no such file");
  if (!(options.scale > 0.0 && std::isfinite(options.scale)))
    throw Error::BadInput(where, StrCat("mesh scale must be positive, got ", options.scale));

  CheckPlyHeader(path, where);
  Assimp::Importer importer;
  importer.SetPropertyInteger(AI_CONFIG_PP_SBP_REMOVE,
                              aiPrimitiveType_POINT | aiPrimitiveType_LINE);
  // Import first, check what the importer built, then post-process: assimp's importers do not
  // check faces, and its own post-processing crashed on a binary PLY whose faces index past its
  // vertices, and aborted on one with an empty face (found by fuzzing, docs/fuzzing.md).
  const aiScene* scene = importer.ReadFile(where, 0);
  auto refuse = [&] {
    return Error::BadInput(
        where, StrCat("cannot load mesh: ", internal::OneLine(importer.GetErrorString())));
  };
  if (scene == nullptr || (scene->mFlags & AI_SCENE_FLAGS_INCOMPLETE) != 0) throw refuse();
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    const aiMesh* part = scene->mMeshes[m];
    if (part == nullptr) throw Error::BadInput(where, "cannot load mesh: a mesh is missing");
    for (unsigned f = 0; f < part->mNumFaces; ++f) {
      const aiFace& face = part->mFaces[f];
      // A face without vertices trips an assertion (abort) in assimp's triangulation.
      if (face.mNumIndices == 0)
        throw Error::BadInput(where, StrCat("mesh ", m, " face ", f, " has no vertices"));
      for (unsigned k = 0; k < face.mNumIndices; ++k) {
        if (face.mIndices == nullptr || face.mIndices[k] >= part->mNumVertices)
          throw Error::BadInput(where, StrCat("mesh ", m, " face ", f, " refers to vertex ",
                                              face.mIndices == nullptr ? -1 : face.mIndices[k],
                                              " of ", part->mNumVertices));
      }
    }
  }
  scene = importer.ApplyPostProcessing(aiProcess_Triangulate | aiProcess_JoinIdenticalVertices |
                                       aiProcess_SortByPType | aiProcess_PreTransformVertices |
                                       aiProcess_GenSmoothNormals);
  if (scene == nullptr) throw refuse();

  TriangleMesh mesh;
  TextureLoader textures(*scene, path.parent_path(), where);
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

void WriteMeshPly(const std::filesystem::path& path, const TriangleMesh& mesh) {
  mesh.Validate(path.string());
  const size_t n = mesh.num_vertices();
  std::string header =
      StrCat("ply\nformat binary_little_endian 1.0\ncomment written by posebench\n",
             "element vertex ", n, "\nproperty float x\nproperty float y\n", "property float z\n");
  if (!mesh.normals.empty()) header += "property float nx\nproperty float ny\nproperty float nz\n";
  if (!mesh.uvs.empty()) header += "property float s\nproperty float t\n";
  for (const auto& [name, values] : mesh.vertex_int_attributes)
    header += StrCat("property int ", name, "\n");
  for (const auto& [name, attribute] : mesh.vertex_float_attributes) {
    for (int k = 0; k < attribute.dimension; ++k) {
      header += attribute.dimension == 1 ? StrCat("property float ", name, "\n")
                                         : StrCat("property float ", name, "_", k, "\n");
    }
  }
  header += StrCat("element face ", mesh.num_triangles(),
                   "\nproperty list uchar int vertex_indices\nend_header\n");

  std::string body;
  body.reserve(n * 40 + mesh.num_triangles() * 13);
  for (size_t v = 0; v < n; ++v) {
    for (int k = 0; k < 3; ++k) AppendFloat(body, mesh.positions[v][k]);
    if (!mesh.normals.empty())
      for (int k = 0; k < 3; ++k) AppendFloat(body, mesh.normals[v][k]);
    if (!mesh.uvs.empty())
      for (int k = 0; k < 2; ++k) AppendFloat(body, mesh.uvs[v][k]);
    for (const auto& [name, values] : mesh.vertex_int_attributes) AppendInt(body, values[v]);
    for (const auto& [name, attribute] : mesh.vertex_float_attributes) {
      for (int k = 0; k < attribute.dimension; ++k)
        AppendFloat(body, attribute.values[v * attribute.dimension + k]);
    }
  }
  for (const auto& t : mesh.triangles) {
    body.push_back(3);
    for (uint32_t index : t) AppendInt(body, static_cast<int32_t>(index));
  }
  WriteFileAtomically(path, header + body);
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
