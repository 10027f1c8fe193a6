#include "scenes/bop_dataset.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <limits>

#include "core/error.h"
#include "core/json.h"
#include "core/mesh_io.h"
#include "core/png.h"

namespace posebench::scenes {
namespace fs = std::filesystem;
namespace {

std::string Where(const fs::path& file, std::string_view key) {
  return core::StrCat(file.string(), ": ", key);
}

// A non-negative integer written in decimal (JSON keys, folder names); nullopt otherwise.
std::optional<int> ParseId(std::string_view text) {
  int value = 0;
  const auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (ec != std::errc() || ptr != text.data() + text.size() || text.empty() || value < 0)
    return std::nullopt;
  return value;
}

int IdKey(const std::string& key, const fs::path& file) {
  const auto id = ParseId(key);
  if (!id) throw core::Error::BadInput(Where(file, key), "key is not a non-negative integer id");
  return *id;
}

const core::Json& Member(const core::Json& object, std::string_view key, const fs::path& file,
                         std::string_view path) {
  if (!object.is_object() || !object.contains(key)) {
    throw core::Error::BadInput(Where(file, core::StrCat(path, path.empty() ? "" : ".", key)),
                                "missing");
  }
  return object.at(std::string(key));
}

double Number(const core::Json& value, const fs::path& file, std::string_view path) {
  if (!value.is_number()) throw core::Error::BadInput(Where(file, path), "must be a number");
  return value.get<double>();
}

// An integer that fits an int (BOP ids, pixel sizes and boxes): a JSON number with no fractional
// part within [INT_MIN, INT_MAX]; casting a larger double to int is undefined behaviour.
int Integer(double value, const fs::path& file, std::string_view path) {
  if (!(value >= static_cast<double>(std::numeric_limits<int>::min()) &&
        value <= static_cast<double>(std::numeric_limits<int>::max()) &&
        value == std::floor(value)))
    throw core::Error::BadInput(Where(file, path), core::StrCat("must be an integer, got ", value));
  return static_cast<int>(value);
}

std::vector<double> Numbers(const core::Json& value, size_t count, const fs::path& file,
                            std::string_view path) {
  if (!value.is_array() || value.size() != count) {
    throw core::Error::BadInput(Where(file, path),
                                core::StrCat("must be an array of ", count, " numbers"));
  }
  std::vector<double> out;
  for (const auto& v : value) out.push_back(Number(v, file, path));
  return out;
}

Eigen::Matrix3d RowMajor3(const core::Json& value, const fs::path& file, std::string_view path) {
  const std::vector<double> v = Numbers(value, 9, file, path);
  Eigen::Matrix3d m;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) m(i, j) = v[static_cast<size_t>(3 * i + j)];
  return m;
}

Eigen::Vector3d Vector3(const core::Json& value, const fs::path& file, std::string_view path) {
  const std::vector<double> v = Numbers(value, 3, file, path);
  return {v[0], v[1], v[2]};
}

std::array<int, 4> Box(const core::Json& value, const fs::path& file, std::string_view path) {
  const std::vector<double> v = Numbers(value, 4, file, path);
  return {Integer(v[0], file, path), Integer(v[1], file, path), Integer(v[2], file, path),
          Integer(v[3], file, path)};
}

// {"<im_id>": value, ...} as a map from id to value, each value checked to be a list when
// `lists` is set.
std::map<int, const core::Json*> PerImage(const core::Json& root, const fs::path& file,
                                          bool lists) {
  if (!root.is_object()) throw core::Error::BadInput(file.string(), "must be a JSON object");
  std::map<int, const core::Json*> out;
  for (const auto& [key, value] : root.items()) {
    if (lists && !value.is_array())
      throw core::Error::BadInput(Where(file, key), "must be a list of instances");
    out[IdKey(key, file)] = &value;
  }
  return out;
}

char* SixDigits(char (&buffer)[32], int id) {
  std::snprintf(buffer, sizeof(buffer), "%06d", id);
  return buffer;
}

}  // namespace

std::vector<Eigen::Isometry3d> BopModelInfo::SymmetriesDiscrete_m() const {
  std::vector<Eigen::Isometry3d> out = symmetries_discrete_mm;
  for (auto& t : out) t.translation() *= 1e-3;
  return out;
}

Eigen::Isometry3d BopGtPose::T_camera_from_model_m() const {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = R_m2c;
  t.translation() = t_m2c_m();
  return t;
}

std::vector<int> BopScene::ImageIds() const {
  std::vector<int> ids;
  for (const auto& [id, camera] : cameras_) ids.push_back(id);
  return ids;
}

const BopImageCamera& BopScene::Camera(int im_id) const {
  const auto it = cameras_.find(im_id);
  if (it == cameras_.end()) {
    throw core::Error::BadInput((dir_ / "scene_camera.json").string(),
                                core::StrCat("no image ", im_id));
  }
  return it->second;
}

const std::vector<BopGtPose>& BopScene::Gt(int im_id) const {
  static const std::vector<BopGtPose> empty;
  Camera(im_id);
  const auto it = gt_.find(im_id);
  return it == gt_.end() ? empty : it->second;
}

const std::vector<BopGtInfo>& BopScene::GtInfo(int im_id) const {
  static const std::vector<BopGtInfo> empty;
  Camera(im_id);
  const auto it = gt_info_.find(im_id);
  return it == gt_info_.end() ? empty : it->second;
}

fs::path BopScene::ImagePath(std::string_view folder, int im_id) const {
  char name[32];
  return dir_ / std::string(folder) / (std::string(SixDigits(name, im_id)) + ".png");
}

fs::path BopScene::MaskPath(std::string_view folder, int im_id, int gt_id) const {
  char a[32], b[32];
  return dir_ / std::string(folder) /
         core::StrCat(SixDigits(a, im_id), "_", SixDigits(b, gt_id), ".png");
}

core::Image<uint8_t> BopScene::ReadRgb(int im_id) const {
  Camera(im_id);
  fs::path path = ImagePath("rgb", im_id);
  if (!fs::exists(path) && fs::exists(ImagePath("gray", im_id))) path = ImagePath("gray", im_id);
  if (!fs::exists(path)) {
    fs::path jpg = path;
    jpg.replace_extension(".jpg");
    if (fs::exists(jpg)) {
      throw core::Error::BadInput(jpg.string(),
                                  "JPEG images are not read by posebench; convert them to PNG");
    }
  }
  return core::ReadPng8(path);
}

core::Image<float> BopScene::ReadDepth_m(int im_id) const {
  const double scale_m = Camera(im_id).depth_scale * 1e-3;
  const core::Image<uint16_t> raw = core::ReadPng16(ImagePath("depth", im_id));
  core::Image<float> depth(raw.width(), raw.height());
  for (size_t i = 0; i < raw.size(); ++i)
    depth.data()[i] = static_cast<float>(raw.data()[i] * scale_m);
  return depth;
}

core::Image<uint8_t> BopScene::ReadMask(int im_id, int gt_id) const {
  return core::ReadPng8(MaskPath("mask", im_id, gt_id));
}

core::Image<uint8_t> BopScene::ReadMaskVisib(int im_id, int gt_id) const {
  return core::ReadPng8(MaskPath("mask_visib", im_id, gt_id));
}

BopDataset BopDataset::Open(const fs::path& dir) {
  if (!fs::is_directory(dir)) throw core::Error::BadInput(dir.string(), "is not a folder");
  BopDataset d;
  d.dir_ = dir;
  const fs::path camera_path = dir / "camera.json";
  if (fs::exists(camera_path)) {
    const core::Json j = core::ReadJsonFile(camera_path);
    auto get = [&](const char* key) {
      return Number(Member(j, key, camera_path, ""), camera_path, key);
    };
    core::PinholeIntrinsics& k = d.camera_.intrinsics;
    k.fx = get("fx");
    k.fy = get("fy");
    k.cx = get("cx");
    k.cy = get("cy");
    k.width = Integer(get("width"), camera_path, "width");
    k.height = Integer(get("height"), camera_path, "height");
    if (j.contains("depth_scale")) d.camera_.depth_scale = get("depth_scale");
  }
  const fs::path info_path = dir / "models" / "models_info.json";
  if (fs::exists(info_path)) {
    const core::Json j = core::ReadJsonFile(info_path);
    for (const auto& [id, value] : PerImage(j, info_path, false)) {
      const std::string key = std::to_string(id);
      BopModelInfo info;
      info.obj_id = id;
      info.diameter_mm =
          Number(Member(*value, "diameter", info_path, key), info_path, key + ".diameter");
      for (int c = 0; c < 3; ++c) {
        const std::string axis(1, static_cast<char>('x' + c));
        if (value->contains("min_" + axis))
          info.min_mm[c] = Number(value->at("min_" + axis), info_path, key + ".min_" + axis);
        if (value->contains("size_" + axis))
          info.size_mm[c] = Number(value->at("size_" + axis), info_path, key + ".size_" + axis);
      }
      if (value->contains("symmetries_discrete")) {
        const std::string where = key + ".symmetries_discrete";
        const core::Json& list = value->at("symmetries_discrete");
        if (!list.is_array())
          throw core::Error::BadInput(Where(info_path, where), "must be a list");
        for (const auto& m : list) {
          const std::vector<double> v = Numbers(m, 16, info_path, where);
          Eigen::Matrix4d t;
          for (int r = 0; r < 4; ++r)
            for (int c = 0; c < 4; ++c) t(r, c) = v[static_cast<size_t>(4 * r + c)];
          Eigen::Isometry3d iso = Eigen::Isometry3d::Identity();
          iso.linear() = t.block<3, 3>(0, 0);
          iso.translation() = t.block<3, 1>(0, 3);
          info.symmetries_discrete_mm.push_back(iso);
        }
      }
      if (value->contains("symmetries_continuous")) {
        const std::string where = key + ".symmetries_continuous";
        const core::Json& list = value->at("symmetries_continuous");
        if (!list.is_array())
          throw core::Error::BadInput(Where(info_path, where), "must be a list");
        for (const auto& s : list) {
          BopContinuousSymmetry sym;
          sym.axis = Vector3(Member(s, "axis", info_path, where), info_path, where + ".axis");
          if (s.contains("offset"))
            sym.offset_mm = Vector3(s.at("offset"), info_path, where + ".offset");
          info.symmetries_continuous.push_back(sym);
        }
      }
      d.models_[id] = std::move(info);
    }
  }
  return d;
}

const BopModelInfo& BopDataset::Model(int obj_id) const {
  const auto it = models_.find(obj_id);
  if (it == models_.end()) {
    throw core::Error::BadInput((dir_ / "models" / "models_info.json").string(),
                                core::StrCat("no object ", obj_id));
  }
  return it->second;
}

core::TriangleMesh BopDataset::LoadModelMesh_m(int obj_id) const {
  char name[32];
  std::snprintf(name, sizeof(name), "obj_%06d.ply", obj_id);
  core::MeshLoadOptions options;
  options.scale = 1e-3;
  options.load_textures = false;
  return core::LoadMesh(dir_ / "models" / name, options);
}

std::vector<std::string> BopDataset::Splits() const {
  std::vector<std::string> splits;
  for (const auto& entry : fs::directory_iterator(dir_)) {
    if (!entry.is_directory() || entry.path().filename() == "models") continue;
    bool has_scene = false;
    for (const auto& sub : fs::directory_iterator(entry.path())) {
      const std::string name = sub.path().filename().string();
      has_scene = has_scene || (sub.is_directory() && name.size() == 6 && ParseId(name) &&
                                fs::exists(sub.path() / "scene_camera.json"));
    }
    if (has_scene) splits.push_back(entry.path().filename().string());
  }
  std::sort(splits.begin(), splits.end());
  return splits;
}

std::vector<int> BopDataset::SceneIds(const std::string& split) const {
  const fs::path folder = dir_ / split;
  if (!fs::is_directory(folder)) throw core::Error::BadInput(folder.string(), "is not a folder");
  std::vector<int> ids;
  for (const auto& entry : fs::directory_iterator(folder)) {
    const std::string name = entry.path().filename().string();
    if (!entry.is_directory() || name.size() != 6) continue;
    if (const auto id = ParseId(name)) ids.push_back(*id);
  }
  std::sort(ids.begin(), ids.end());
  return ids;
}

BopScene BopDataset::OpenScene(const std::string& split, int scene_id) const {
  char name[32];
  BopScene scene;
  scene.scene_id_ = scene_id;
  scene.dir_ = dir_ / split / SixDigits(name, scene_id);
  const fs::path camera_path = scene.dir_ / "scene_camera.json";
  if (!fs::exists(camera_path)) throw core::Error::BadInput(camera_path.string(), "missing");
  const core::Json cameras = core::ReadJsonFile(camera_path);
  for (const auto& [im_id, value] : PerImage(cameras, camera_path, false)) {
    const std::string key = std::to_string(im_id);
    BopImageCamera c;
    c.K = RowMajor3(Member(*value, "cam_K", camera_path, key), camera_path, key + ".cam_K");
    if (value->contains("depth_scale"))
      c.depth_scale = Number(value->at("depth_scale"), camera_path, key + ".depth_scale");
    if (value->contains("cam_R_w2c"))
      c.R_w2c = RowMajor3(value->at("cam_R_w2c"), camera_path, key + ".cam_R_w2c");
    if (value->contains("cam_t_w2c"))
      c.t_w2c_mm = Vector3(value->at("cam_t_w2c"), camera_path, key + ".cam_t_w2c");
    scene.cameras_[im_id] = c;
  }
  const fs::path gt_path = scene.dir_ / "scene_gt.json";
  if (fs::exists(gt_path)) {
    const core::Json gt = core::ReadJsonFile(gt_path);
    for (const auto& [im_id, list] : PerImage(gt, gt_path, true)) {
      std::vector<BopGtPose>& poses = scene.gt_[im_id];
      for (size_t i = 0; i < list->size(); ++i) {
        const std::string key = core::StrCat(im_id, "[", i, "]");
        const core::Json& item = (*list)[i];
        BopGtPose pose;
        pose.obj_id =
            Integer(Number(Member(item, "obj_id", gt_path, key), gt_path, key + ".obj_id"), gt_path,
                    key + ".obj_id");
        pose.R_m2c =
            RowMajor3(Member(item, "cam_R_m2c", gt_path, key), gt_path, key + ".cam_R_m2c");
        pose.t_m2c_mm =
            Vector3(Member(item, "cam_t_m2c", gt_path, key), gt_path, key + ".cam_t_m2c");
        poses.push_back(pose);
      }
    }
  }
  const fs::path info_path = scene.dir_ / "scene_gt_info.json";
  if (fs::exists(info_path)) {
    const core::Json info = core::ReadJsonFile(info_path);
    for (const auto& [im_id, list] : PerImage(info, info_path, true)) {
      std::vector<BopGtInfo>& infos = scene.gt_info_[im_id];
      for (size_t i = 0; i < list->size(); ++i) {
        const std::string key = core::StrCat(im_id, "[", i, "]");
        const core::Json& item = (*list)[i];
        BopGtInfo g;
        g.bbox_obj = Box(Member(item, "bbox_obj", info_path, key), info_path, key + ".bbox_obj");
        g.bbox_visib =
            Box(Member(item, "bbox_visib", info_path, key), info_path, key + ".bbox_visib");
        auto count = [&](const char* field) {
          return static_cast<int64_t>(
              Number(Member(item, field, info_path, key), info_path, key + "." + field));
        };
        g.px_count_all = count("px_count_all");
        g.px_count_valid = count("px_count_valid");
        g.px_count_visib = count("px_count_visib");
        g.visib_fract =
            Number(Member(item, "visib_fract", info_path, key), info_path, key + ".visib_fract");
        infos.push_back(g);
      }
    }
  }
  return scene;
}

}  // namespace posebench::scenes
