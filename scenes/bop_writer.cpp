#include "scenes/bop_writer.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>

#include "core/json.h"
#include "core/mesh_io.h"
#include "core/strings.h"

namespace posebench::scenes {
namespace {

using OrderedJson = nlohmann::ordered_json;

OrderedJson RowMajor(const Eigen::Matrix3d& r) {
  OrderedJson a = OrderedJson::array();
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) a.push_back(r(i, j));
  return a;
}

OrderedJson Vector(const Eigen::Vector3d& v) {
  return OrderedJson::array({v.x(), v.y(), v.z()});
}

// bop_toolkit's layout: one line per id (in increasing order), its list items one per line.
std::string FormatPerIdJson(const std::vector<std::pair<int, OrderedJson>>& entries) {
  std::string out = "{\n";
  for (size_t i = 0; i < entries.size(); ++i) {
    const auto& [id, value] = entries[i];
    out += core::StrCat("  \"", id, "\": ");
    if (value.is_array()) {
      out += "[\n";
      for (size_t j = 0; j < value.size(); ++j)
        out += core::StrCat("    ", value[j].dump(), j + 1 < value.size() ? ",\n" : "\n");
      out += "  ]";
    } else {
      out += value.dump();
    }
    out += i + 1 < entries.size() ? ",\n" : "\n";
  }
  out += "}\n";
  return out;
}

// Per image id, the list of `Item`s as JSON objects.
template <typename Item, typename ToJson>
std::string PerImageListJson(const std::map<int, std::vector<Item>>& items, ToJson to_json) {
  std::vector<std::pair<int, OrderedJson>> entries;
  for (const auto& [im_id, list] : items) {
    OrderedJson array = OrderedJson::array();
    for (const Item& item : list) array.push_back(to_json(item));
    entries.emplace_back(im_id, std::move(array));
  }
  return FormatPerIdJson(entries);
}

}  // namespace

std::string BopCameraJson(const BopCameraInfo& camera) {
  const core::PinholeIntrinsics& k = camera.intrinsics;
  const OrderedJson json = {{"cx", k.cx},      {"cy", k.cy}, {"depth_scale", camera.depth_scale},
                            {"fx", k.fx},      {"fy", k.fy}, {"height", k.height},
                            {"width", k.width}};
  return json.dump(2) + "\n";
}

std::string BopModelsInfoJson(std::span<const BopModelInfo> models) {
  std::vector<std::pair<int, OrderedJson>> entries;
  for (const BopModelInfo& model : models) {
    OrderedJson entry = {{"diameter", model.diameter_mm}, {"min_x", model.min_mm.x()},
                         {"min_y", model.min_mm.y()},     {"min_z", model.min_mm.z()},
                         {"size_x", model.size_mm.x()},   {"size_y", model.size_mm.y()},
                         {"size_z", model.size_mm.z()}};
    if (!model.symmetries_discrete_mm.empty()) {
      OrderedJson list = OrderedJson::array();
      for (const Eigen::Isometry3d& t : model.symmetries_discrete_mm) {
        const Eigen::Matrix4d m = t.matrix();
        OrderedJson flat = OrderedJson::array();
        for (int r = 0; r < 4; ++r)
          for (int c = 0; c < 4; ++c) flat.push_back(m(r, c));
        list.push_back(flat);
      }
      entry["symmetries_discrete"] = list;
    }
    if (!model.symmetries_continuous.empty()) {
      OrderedJson list = OrderedJson::array();
      for (const BopContinuousSymmetry& s : model.symmetries_continuous)
        list.push_back({{"axis", Vector(s.axis)}, {"offset", Vector(s.offset_mm)}});
      entry["symmetries_continuous"] = list;
    }
    entries.emplace_back(model.obj_id, std::move(entry));
  }
  return FormatPerIdJson(entries);
}

std::string BopModelsNamesJson(std::span<const std::pair<int, std::string>> names) {
  std::vector<std::pair<int, OrderedJson>> entries;
  for (const auto& [obj_id, name] : names) entries.emplace_back(obj_id, OrderedJson(name));
  return FormatPerIdJson(entries);
}

std::string BopSceneCameraJson(const std::map<int, BopImageCamera>& cameras) {
  std::vector<std::pair<int, OrderedJson>> entries;
  for (const auto& [im_id, camera] : cameras) {
    OrderedJson entry = {{"cam_K", RowMajor(camera.K)}};
    if (camera.R_w2c) entry["cam_R_w2c"] = RowMajor(*camera.R_w2c);
    if (camera.t_w2c_mm) entry["cam_t_w2c"] = Vector(*camera.t_w2c_mm);
    entry["depth_scale"] = camera.depth_scale;
    entries.emplace_back(im_id, std::move(entry));
  }
  return FormatPerIdJson(entries);
}

std::string BopSceneGtJson(const std::map<int, std::vector<BopGtPose>>& gt) {
  return PerImageListJson(gt, [](const BopGtPose& pose) {
    return OrderedJson{{"cam_R_m2c", RowMajor(pose.R_m2c)},
                       {"cam_t_m2c", Vector(pose.t_m2c_mm)},
                       {"obj_id", pose.obj_id}};
  });
}

std::string BopSceneGtInfoJson(const std::map<int, std::vector<BopGtInfo>>& gt_info) {
  return PerImageListJson(gt_info, [](const BopGtInfo& info) {
    return OrderedJson{{"bbox_obj", info.bbox_obj},
                       {"bbox_visib", info.bbox_visib},
                       {"px_count_all", info.px_count_all},
                       {"px_count_valid", info.px_count_valid},
                       {"px_count_visib", info.px_count_visib},
                       {"visib_fract", info.visib_fract}};
  });
}

std::string BopModelPly(const core::TriangleMesh& mesh_m, std::string_view comment) {
  std::vector<Eigen::Vector3f> colour(mesh_m.num_vertices(), Eigen::Vector3f::Constant(0.8f));
  std::vector<bool> coloured(mesh_m.num_vertices(), false);
  std::vector<Eigen::Vector3f> material_rgb;
  for (const auto& m : mesh_m.materials) {
    Eigen::Vector3f rgb = m.diffuse_rgb;
    if (m.diffuse_texture != nullptr && !m.diffuse_texture->empty()) {
      Eigen::Vector3d mean = Eigen::Vector3d::Zero();
      const auto& t = *m.diffuse_texture;
      for (int y = 0; y < t.height(); ++y)
        for (int x = 0; x < t.width(); ++x)
          for (int c = 0; c < 3; ++c) mean[c] += t(x, y, t.channels() >= 3 ? c : 0);
      rgb = rgb.cwiseProduct((mean / (255.0 * t.width() * t.height())).cast<float>());
    }
    material_rgb.push_back(rgb);
  }
  for (size_t t = 0; t < mesh_m.num_triangles(); ++t) {
    const size_t m = mesh_m.triangle_materials.empty() ? 0 : mesh_m.triangle_materials[t];
    if (m >= material_rgb.size()) continue;
    for (const uint32_t v : mesh_m.triangles[t]) {
      if (!coloured[v]) colour[v] = material_rgb[m], coloured[v] = true;
    }
  }
  // Millimetres; BOP models have no UVs.
  core::PlyWriteOptions options;
  options.position_scale = 1000.0;
  options.comment = std::string(comment);
  options.uvs = false;
  options.vertex_attributes = false;
  options.vertex_rgb.resize(mesh_m.num_vertices());
  for (size_t i = 0; i < mesh_m.num_vertices(); ++i) {
    for (int c = 0; c < 3; ++c) {
      options.vertex_rgb[i][static_cast<size_t>(c)] =
          static_cast<uint8_t>(std::lround(255.0f * std::clamp(colour[i][c], 0.0f, 1.0f)));
    }
  }
  return core::EncodeMeshPly(mesh_m, options);
}

std::string BopSceneDir(std::string_view split, int64_t scene_id) {
  char name[32];
  std::snprintf(name, sizeof(name), "%06lld", static_cast<long long>(scene_id));
  return core::StrCat(split, "/", name);
}

std::string BopImageFileName(int im_id) {
  char name[32];
  std::snprintf(name, sizeof(name), "%06d.png", im_id);
  return name;
}

std::string BopMaskFileName(int im_id, int gt_id) {
  char name[32];
  std::snprintf(name, sizeof(name), "%06d_%06d.png", im_id, gt_id);
  return name;
}

std::string BopModelPath(int obj_id) {
  char name[32];
  std::snprintf(name, sizeof(name), "models/obj_%06d.ply", obj_id);
  return name;
}

}  // namespace posebench::scenes
