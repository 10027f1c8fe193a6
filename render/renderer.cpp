#include "render/renderer.h"

#include <algorithm>
#include <cmath>
#include <mutex>

#include "core/error.h"
#include "core/log.h"
#include "core/rng.h"
#include "core/timing.h"
#include "render/internal/backends.h"
#include "render/internal/resolver.h"
#include "render/internal/scene_data.h"

namespace posebench::render {
namespace internal {
namespace {

template <typename T>
void Allocate(core::Image<T>& image, bool wanted, int width, int height, int channels) {
  if (!wanted) {
    image = core::Image<T>();
  } else if (image.width() != width || image.height() != height || image.channels() != channels) {
    image = core::Image<T>(width, height, channels);
  }
}

// Bilinear lookup with wrap-around at (u, v), v up (OpenGL convention), as RGB in [0, 1].
Eigen::Vector3f SampleTexture(const core::Image<uint8_t>& texture, float u, float v) {
  const int w = texture.width();
  const int h = texture.height();
  const float x = u * static_cast<float>(w) - 0.5f;
  const float y = (1.0f - v) * static_cast<float>(h) - 0.5f;
  const float fx = std::floor(x);
  const float fy = std::floor(y);
  const float ax = x - fx;
  const float ay = y - fy;
  // i mod n in [0, n); no division for the usual 0 <= i < n (this runs for every textured pixel).
  auto wrap = [](int64_t i, int n) {
    if (static_cast<uint64_t>(i) < static_cast<uint64_t>(n)) return static_cast<int>(i);
    const int64_t r = i % n;
    return static_cast<int>(r < 0 ? r + n : r);
  };
  const int x0 = wrap(static_cast<int64_t>(fx), w);
  const int x1 = x0 + 1 == w ? 0 : x0 + 1;
  const int y0 = wrap(static_cast<int64_t>(fy), h);
  const int y1 = y0 + 1 == h ? 0 : y0 + 1;
  const int channels = texture.channels();
  Eigen::Vector3f rgb;
  for (int c = 0; c < 3; ++c) {
    const int k = channels >= 3 ? c : 0;
    const float top = (1 - ax) * texture(x0, y0, k) + ax * texture(x1, y0, k);
    const float bottom = (1 - ax) * texture(x0, y1, k) + ax * texture(x1, y1, k);
    rgb[c] = ((1 - ay) * top + ay * bottom) / 255.0f;
  }
  return rgb;
}

// std::lround(255 * clamp(value, 0, 1)) as a byte, inline: for v in [0, 255], double(v) + 0.5 is
// exact where it matters (next to an integer), so truncating it rounds halves away from zero as
// lround does; NaN gives 0 like lround's out-of-range result cast to a byte.
uint8_t UnitToByte(float value) {
  const float v = 255.0f * std::clamp(value, 0.0f, 1.0f);
  return v > 0.0f ? static_cast<uint8_t>(static_cast<int>(static_cast<double>(v) + 0.5)) : 0;
}

}  // namespace

SceneData SceneData::FromMeshes(std::span<const core::TriangleMesh> meshes) {
  SceneData scene;
  scene.vertex_offsets.push_back(0);
  scene.triangle_offsets.push_back(0);
  bool any_uvs = false;
  for (size_t m = 0; m < meshes.size(); ++m) {
    meshes[m].Validate(core::StrCat("scene mesh ", m));
    any_uvs = any_uvs || !meshes[m].uvs.empty();
    scene.vertex_offsets.push_back(scene.vertex_offsets.back() + meshes[m].num_vertices());
    scene.triangle_offsets.push_back(scene.triangle_offsets.back() + meshes[m].num_triangles());
  }
  if (scene.num_triangles() == 0) throw core::Error::BadInput("scene", "has no triangles");
  if (scene.num_vertices() >= kNoVertex || scene.num_triangles() >= 0xFFFFFFFFu)
    throw core::Error::BadInput("scene", "too many vertices or triangles");
  for (const auto& mesh : meshes) {
    for (const auto& [name, attribute] : mesh.vertex_float_attributes) {
      auto [it, added] = scene.float_attributes.try_emplace(name);
      if (added) {
        it->second.dimension = attribute.dimension;
        it->second.values.assign(scene.num_vertices() * attribute.dimension, 0.0f);
      } else if (it->second.dimension != attribute.dimension) {
        throw core::Error::BadInput(core::StrCat("scene: vertex attribute '", name, "'"),
                                    "has different dimensions in different meshes");
      }
    }
    for (const auto& [name, values] : mesh.vertex_int_attributes)
      scene.int_attributes.try_emplace(name, scene.num_vertices(), kNoAttribute);
  }

  scene.positions.reserve(3 * scene.num_vertices() + 4);
  scene.triangles.reserve(3 * scene.num_triangles());
  scene.triangle_materials.reserve(scene.num_triangles());
  for (size_t m = 0; m < meshes.size(); ++m) {
    const core::TriangleMesh& mesh = meshes[m];
    const auto vertex_base = static_cast<uint32_t>(scene.vertex_offsets[m]);
    const auto material_base = static_cast<uint32_t>(scene.materials.size());
    for (const auto& p : mesh.positions)
      scene.positions.insert(scene.positions.end(), {p.x(), p.y(), p.z()});
    for (const auto& t : mesh.triangles) {
      for (uint32_t v : t) scene.triangles.push_back(vertex_base + v);
    }
    if (mesh.materials.empty()) {
      scene.materials.emplace_back();
    } else {
      scene.materials.insert(scene.materials.end(), mesh.materials.begin(), mesh.materials.end());
    }
    for (size_t t = 0; t < mesh.num_triangles(); ++t) {
      scene.triangle_materials.push_back(
          material_base + (mesh.triangle_materials.empty() ? 0 : mesh.triangle_materials[t]));
    }
    scene.normals_stale.push_back(mesh.normals.empty());
    if (mesh.normals.empty()) {
      scene.normals.resize(scene.normals.size() + mesh.num_vertices(), Eigen::Vector3f::UnitZ());
    } else {
      scene.normals.insert(scene.normals.end(), mesh.normals.begin(), mesh.normals.end());
    }
    if (any_uvs) {
      if (mesh.uvs.empty()) {
        scene.uvs.resize(scene.uvs.size() + mesh.num_vertices(), Eigen::Vector2f::Zero());
      } else {
        scene.uvs.insert(scene.uvs.end(), mesh.uvs.begin(), mesh.uvs.end());
      }
    }
    for (const auto& [name, attribute] : mesh.vertex_float_attributes) {
      std::copy(attribute.values.begin(), attribute.values.end(),
                scene.float_attributes.find(name)->second.values.begin() +
                    static_cast<std::ptrdiff_t>(vertex_base * attribute.dimension));
    }
    for (const auto& [name, values] : mesh.vertex_int_attributes) {
      std::copy(values.begin(), values.end(),
                scene.int_attributes.find(name)->second.begin() + vertex_base);
    }
  }
  scene.positions.insert(scene.positions.end(), 4, 0.0f);
  scene.RefreshNormals();
  return scene;
}

void SceneData::RefreshNormals() {
  for (size_t m = 0; m < num_meshes(); ++m) {
    if (!normals_stale[m]) continue;
    const size_t v0 = vertex_offsets[m];
    std::vector<Eigen::Vector3d> sums(vertex_offsets[m + 1] - v0, Eigen::Vector3d::Zero());
    for (size_t t = triangle_offsets[m]; t < triangle_offsets[m + 1]; ++t) {
      const uint32_t* tri = &triangles[3 * t];
      const Eigen::Vector3d a = Position(tri[0]).cast<double>();
      const Eigen::Vector3d b = Position(tri[1]).cast<double>();
      const Eigen::Vector3d c = Position(tri[2]).cast<double>();
      const Eigen::Vector3d area_weighted = (b - a).cross(c - a);
      for (int k = 0; k < 3; ++k) sums[tri[k] - v0] += area_weighted;
    }
    for (size_t i = 0; i < sums.size(); ++i) {
      const double length = sums[i].norm();
      normals[v0 + i] =
          length > 0 ? Eigen::Vector3f((sums[i] / length).cast<float>()) : Eigen::Vector3f::UnitZ();
    }
    normals_stale[m] = false;
  }
}

Resolver::Resolver(const SceneData& scene, const core::Camera& camera, const RenderRequest& request,
                   GBuffer& out)
    : scene_(scene),
      request_(request),
      width_(camera.intrinsics.width),
      height_(camera.intrinsics.height),
      intrinsics_(camera.intrinsics) {
  const BufferSet& b = request.buffers;
  const int w = width_;
  const int h = height_;
  out.width = w;
  out.height = h;
  Allocate(out.depth_m, b.depth, w, h, 1);
  Allocate(out.triangle_id, b.triangle_id, w, h, 1);
  Allocate(out.barycentrics, b.barycentrics, w, h, 2);
  Allocate(out.nearest_vertex, b.nearest_vertex, w, h, 1);
  Allocate(out.normal_camera, b.normal, w, h, 3);
  Allocate(out.rgb, b.rgb, w, h, 3);
  depth_ = b.depth ? out.depth_m.data() : nullptr;
  triangle_id_ = b.triangle_id ? out.triangle_id.data() : nullptr;
  barycentrics_ = b.barycentrics ? out.barycentrics.data() : nullptr;
  nearest_vertex_ = b.nearest_vertex ? out.nearest_vertex.data() : nullptr;
  normal_ = b.normal ? out.normal_camera.data() : nullptr;
  rgb_ = b.rgb ? out.rgb.data() : nullptr;

  // Attribute images: drop those no longer requested, allocate the requested ones.
  std::erase_if(out.float_attributes, [&](const auto& entry) {
    return std::find(b.float_attributes.begin(), b.float_attributes.end(), entry.first) ==
           b.float_attributes.end();
  });
  std::erase_if(out.int_attributes, [&](const auto& entry) {
    return std::find(b.int_attributes.begin(), b.int_attributes.end(), entry.first) ==
           b.int_attributes.end();
  });
  for (const std::string& name : b.float_attributes) {
    const auto it = scene.float_attributes.find(name);
    if (it == scene.float_attributes.end())
      throw core::Error::BadInput(core::StrCat("render request: float attribute '", name, "'"),
                                  "no scene mesh has it");
    Allocate(out.float_attributes[name], true, w, h, it->second.dimension);
    float_outputs_.push_back({&it->second, out.float_attributes[name].data()});
  }
  for (const std::string& name : b.int_attributes) {
    const auto it = scene.int_attributes.find(name);
    if (it == scene.int_attributes.end())
      throw core::Error::BadInput(core::StrCat("render request: int attribute '", name, "'"),
                                  "no scene mesh has it");
    Allocate(out.int_attributes[name], true, w, h, 1);
    int_outputs_.push_back({&it->second, out.int_attributes[name].data()});
  }
  needs_shading_ =
      b.barycentrics || b.normal || b.rgb || !float_outputs_.empty() || !int_outputs_.empty();
  needs_barycentrics_ = needs_shading_ || b.nearest_vertex;
  triangles_ = scene.triangles.data();

  R_world_from_camera_ = camera.T_world_from_camera.linear().cast<float>();
  R_camera_from_world_ = R_world_from_camera_.transpose();
  camera_centre_world_ = camera.T_world_from_camera.translation().cast<float>();
  light_camera_ = request.light.direction_to_light_camera.normalized().cast<float>();
  for (int c = 0; c < 3; ++c)
    background_rgb_[static_cast<size_t>(c)] = UnitToByte(request.background_rgb[c]);
  if (b.rgb) {
    ray_x_.resize(static_cast<size_t>(w));
    ray_y_.resize(static_cast<size_t>(h));
    for (int x = 0; x < w; ++x)
      ray_x_[static_cast<size_t>(x)] = static_cast<float>((x - intrinsics_.cx) / intrinsics_.fx);
    for (int y = 0; y < h; ++y)
      ray_y_[static_cast<size_t>(y)] = static_cast<float>((y - intrinsics_.cy) / intrinsics_.fy);
  }
}

void Resolver::HitWithoutBarycentrics(int x, int y, float depth_m, uint32_t triangle) {
  if (!needs_barycentrics_) {
    Hit(x, y, depth_m, triangle, 0.0f, 0.0f);
    return;
  }
  // Moeller-Trumbore on the pixel's ray without the inside test: the rasteriser decided coverage,
  // this only finds where on the triangle's plane the ray lands. Clamped onto the triangle.
  const uint32_t* tri = &scene_.triangles[3 * triangle];
  const Eigen::Vector3f p0 = scene_.Position(tri[0]);
  const Eigen::Vector3f e1 = scene_.Position(tri[1]) - p0;
  const Eigen::Vector3f e2 = scene_.Position(tri[2]) - p0;
  const Eigen::Vector3f d_camera(static_cast<float>((x - intrinsics_.cx) / intrinsics_.fx),
                                 static_cast<float>((y - intrinsics_.cy) / intrinsics_.fy), 1.0f);
  const Eigen::Vector3f d = R_world_from_camera_ * d_camera;
  const Eigen::Vector3f s = camera_centre_world_ - p0;
  const Eigen::Vector3f pv = d.cross(e2);
  const float det = e1.dot(pv);
  float b1 = 0.0f;
  float b2 = 0.0f;
  if (std::abs(det) > 0.0f) {
    const Eigen::Vector3f q = s.cross(e1);
    b1 = std::clamp(s.dot(pv) / det, 0.0f, 1.0f);
    b2 = std::clamp(d.dot(q) / det, 0.0f, 1.0f);
    if (b1 + b2 > 1.0f) {
      const float sum = b1 + b2;
      b1 /= sum;
      b2 /= sum;
    }
  }
  Hit(x, y, depth_m, triangle, b1, b2);
}

void Resolver::ShadeMiss(size_t i) {
  if (barycentrics_ != nullptr) barycentrics_[2 * i] = barycentrics_[2 * i + 1] = 0.0f;
  if (normal_ != nullptr) std::fill_n(normal_ + 3 * i, 3, 0.0f);
  if (rgb_ != nullptr) std::copy_n(background_rgb_.data(), 3, rgb_ + 3 * i);
  for (const FloatOutput& out : float_outputs_) {
    const int dim = out.attribute->dimension;
    std::fill_n(out.pixels + i * dim, dim, 0.0f);
  }
  for (const IntOutput& out : int_outputs_) out.pixels[i] = kNoAttribute;
}

void Resolver::Shade(size_t i, int x, int y, uint32_t triangle, float b1, float b2) {
  const uint32_t* tri = &scene_.triangles[3 * triangle];
  const float b0 = 1.0f - b1 - b2;
  if (barycentrics_ != nullptr) {
    barycentrics_[2 * i] = b1;
    barycentrics_[2 * i + 1] = b2;
  }
  const int corner = b0 >= b1 ? (b0 >= b2 ? 0 : 2) : (b1 >= b2 ? 1 : 2);  // As in Hit.
  const uint32_t nearest = tri[corner];
  for (const IntOutput& out : int_outputs_) out.pixels[i] = (*out.values)[nearest];
  for (const FloatOutput& out : float_outputs_) {
    const int dim = out.attribute->dimension;
    const float* a0 = &out.attribute->values[static_cast<size_t>(tri[0]) * dim];
    const float* a1 = &out.attribute->values[static_cast<size_t>(tri[1]) * dim];
    const float* a2 = &out.attribute->values[static_cast<size_t>(tri[2]) * dim];
    for (int k = 0; k < dim; ++k) out.pixels[i * dim + k] = b0 * a0[k] + b1 * a1[k] + b2 * a2[k];
  }
  if (normal_ == nullptr && rgb_ == nullptr) return;
  Eigen::Vector3f n_world =
      b0 * scene_.normals[tri[0]] + b1 * scene_.normals[tri[1]] + b2 * scene_.normals[tri[2]];
  const float length = n_world.norm();
  n_world = length > 0.0f ? Eigen::Vector3f(n_world / length) : Eigen::Vector3f::UnitZ();
  const Eigen::Vector3f n = R_camera_from_world_ * n_world;
  if (normal_ != nullptr) {
    normal_[3 * i] = n.x();
    normal_[3 * i + 1] = n.y();
    normal_[3 * i + 2] = n.z();
  }
  if (rgb_ == nullptr) return;
  const Eigen::Vector3f ray(ray_x_[static_cast<size_t>(x)], ray_y_[static_cast<size_t>(y)], 1.0f);
  const Eigen::Vector3f facing = n.dot(ray) > 0.0f ? Eigen::Vector3f(-n) : n;
  const core::Material& material = scene_.materials[scene_.triangle_materials[triangle]];
  Eigen::Vector3f albedo = material.diffuse_rgb;
  if (material.diffuse_texture != nullptr && !scene_.uvs.empty()) {
    const Eigen::Vector2f uv =
        b0 * scene_.uvs[tri[0]] + b1 * scene_.uvs[tri[1]] + b2 * scene_.uvs[tri[2]];
    albedo = albedo.cwiseProduct(SampleTexture(*material.diffuse_texture, uv.x(), uv.y()));
  }
  if (request_.vertex_noise_albedo) {
    float grey = 0.0f;
    const float weights[3] = {b0, b1, b2};
    for (int k = 0; k < 3; ++k) {
      const uint64_t hash = core::Mix64(0x5eed0000ull + tri[k]);
      grey += weights[k] * (0.25f + 0.75f * static_cast<float>(hash >> 40) * 0x1.0p-24f);
    }
    albedo *= grey;
  }
  const auto ambient = static_cast<float>(request_.light.ambient);
  const float lit = ambient + (1.0f - ambient) * std::max(0.0f, facing.dot(light_camera_));
  for (int c = 0; c < 3; ++c) {
    rgb_[3 * i + c] = UnitToByte(albedo[c] * lit);
  }
}

}  // namespace internal

Renderer::Renderer(std::string backend, const RendererOptions& options)
    : backend_(std::move(backend)), options_(options) {}

Renderer::~Renderer() = default;

size_t Renderer::num_meshes() const {
  return scene_ == nullptr ? 0 : scene_->num_meshes();
}

void Renderer::SetScene(std::span<const core::TriangleMesh> meshes) {
  scene_ = std::make_unique<internal::SceneData>(internal::SceneData::FromMeshes(meshes));
  scene_dirty_ = true;
  dirty_begin_ = dirty_end_ = 0;
}

void Renderer::UpdatePositions(size_t mesh_index, std::span<const Eigen::Vector3f> positions,
                               std::span<const Eigen::Vector3f> normals) {
  if (scene_ == nullptr || mesh_index >= scene_->num_meshes())
    throw core::Error::BadInput("UpdatePositions", core::StrCat("no scene mesh ", mesh_index));
  const size_t begin = scene_->vertex_offsets[mesh_index];
  const size_t end = scene_->vertex_offsets[mesh_index + 1];
  const std::string where = core::StrCat("UpdatePositions: mesh ", mesh_index);
  if (positions.size() != end - begin)
    throw core::Error::BadInput(
        where, core::StrCat("expected ", end - begin, " positions, got ", positions.size()));
  if (!normals.empty() && normals.size() != positions.size())
    throw core::Error::BadInput(where, "normals do not match the positions");
  float* out = scene_->positions.data() + 3 * begin;
  for (const auto& p : positions) {
    if (!p.allFinite()) throw core::Error::BadInput(where, "non-finite position");
    *out++ = p.x();
    *out++ = p.y();
    *out++ = p.z();
  }
  if (normals.empty()) {
    scene_->normals_stale[mesh_index] = true;
  } else {
    std::copy(normals.begin(), normals.end(),
              scene_->normals.begin() + static_cast<std::ptrdiff_t>(begin));
    scene_->normals_stale[mesh_index] = false;
  }
  if (dirty_begin_ == dirty_end_) {
    dirty_begin_ = begin;
    dirty_end_ = end;
  } else {
    dirty_begin_ = std::min(dirty_begin_, begin);
    dirty_end_ = std::max(dirty_end_, end);
  }
}

void Renderer::Render(const core::Camera& camera, const RenderRequest& request, GBuffer& out) {
  if (scene_ == nullptr) throw core::Error::BadInput("Render", "no scene was set");
  camera.intrinsics.Validate("Render: camera");
  const auto t0 = core::SteadyClock::now();
  if (scene_dirty_) {
    OnSceneChanged();
    scene_dirty_ = false;
  } else if (dirty_begin_ != dirty_end_) {
    OnPositionsChanged(dirty_begin_, dirty_end_);
  }
  dirty_begin_ = dirty_end_ = 0;
  const BufferSet& b = request.buffers;
  if (b.normal || b.rgb) scene_->RefreshNormals();
  const auto t1 = core::SteadyClock::now();
  internal::Resolver resolver(*scene_, camera, request, out);
  RenderVisibility(camera, resolver);
  const auto t2 = core::SteadyClock::now();
  timings_.update_s = core::Seconds(t0, t1);
  timings_.render_s = core::Seconds(t1, t2);
}

std::vector<std::string> KnownBackends() {
  return {"embree", "osmesa", "egl"};
}

std::vector<std::string> AvailableBackends() {
  static std::once_flag once;
  static std::vector<std::string> available;
  std::call_once(once, [] {
    for (const std::string& name : KnownBackends()) {
      try {
        CreateRenderer(name);
        available.push_back(name);
      } catch (const core::Error& e) {
        core::LogDebug("render backend ", name, " unavailable: ", e.what());
      }
    }
  });
  return available;
}

std::unique_ptr<Renderer> CreateRenderer(std::string_view backend, const RendererOptions& options) {
  if (!(options.near_m > 0.0 && options.far_m > options.near_m && std::isfinite(options.far_m)))
    throw core::Error::BadInput("renderer options", "need 0 < near_m < far_m");
  if (backend == "embree") return internal::CreateEmbreeRenderer(options);
  if (backend == "osmesa" || backend == "egl") return internal::CreateGlRenderer(backend, options);
  throw core::Error::BadInput(
      core::StrCat("render backend '", backend, "'"),
      core::StrCat("unknown; choose one of ", core::StrJoin(KnownBackends(), ", ")));
}

}  // namespace posebench::render
