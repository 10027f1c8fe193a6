#include "scenes/human_dataset.h"

#include <utility>

#include "core/error.h"
#include "core/exr.h"
#include "core/json.h"
#include "core/png.h"
#include "core/strings.h"

namespace posebench::scenes {
namespace {

// Reads `key` of `json` as T; errors name the file and key.
template <typename T>
T Field(const core::Json& json, std::string_view key, const std::string& where) {
  const auto it = json.find(key);
  if (it == json.end()) throw core::Error::BadInput(where, core::StrCat("missing '", key, "'"));
  try {
    return it->get<T>();
  } catch (const std::exception& e) {
    throw core::Error::BadInput(where, core::StrCat("'", key, "': ", e.what()));
  }
}

Eigen::Isometry3d IsometryFromJson(const core::Json& json, const std::string& where) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  if (!json.is_array() || json.size() != 4)
    throw core::Error::BadInput(where, "'T_world_from_camera' must be a 4x4 array");
  Eigen::Matrix4d m;
  for (int r = 0; r < 4; ++r) {
    const core::Json& row = json[static_cast<size_t>(r)];
    if (!row.is_array() || row.size() != 4)
      throw core::Error::BadInput(where, "'T_world_from_camera' must be a 4x4 array");
    for (int c = 0; c < 4; ++c) m(r, c) = row[static_cast<size_t>(c)].get<double>();
  }
  t.matrix() = m;
  return t;
}

// A 0/255 PNG mask as 0/1.
core::Image<uint8_t> ReadMask(const std::filesystem::path& path) {
  core::Image<uint8_t> mask = core::ReadPng8(path);
  for (uint8_t& v : mask.pixels()) v = v != 0 ? 1 : 0;
  return mask;
}

}  // namespace

HumanDataset HumanDataset::Open(const std::filesystem::path& dir) {
  HumanDataset data(Dataset::Open(dir));
  const std::string& kind = data.dataset_.kind();
  if (kind != "human_depth" && kind != "human_stereo") {
    throw core::Error::BadInput(dir.string(),
                                core::StrCat("kind '", kind,
                                             "' is not a human dataset (human_depth or "
                                             "human_stereo)"));
  }
  const std::filesystem::path path = data.dataset_.Path(kHumanDatasetJson);
  const core::Json json = core::ReadJsonFile(path);
  const std::string where = path.string();
  data.width_ = Field<int>(json, "width", where);
  data.height_ = Field<int>(json, "height", where);
  data.joint_names_ = Field<std::vector<std::string>>(json, "joint_names", where);
  data.part_names_ = Field<std::vector<std::string>>(json, "part_names", where);
  if (data.width_ <= 0 || data.height_ <= 0)
    throw core::Error::BadInput(where, "width and height must be positive");
  return data;
}

HumanFrame HumanDataset::Read(int64_t frame, const HumanFrameBuffers& buffers) const {
  if (frame < 0 || frame >= frames()) {
    throw core::Error::BadInput(dataset_.dir().string(),
                                core::StrCat("frame ", frame, " outside [0, ", frames(), ")"));
  }
  const auto path = [&](std::string_view file) {
    return dataset_.Path(HumanFramePath(frame, file));
  };
  const auto listed = [&](std::string_view file) {
    return dataset_.manifest().files.contains(HumanFramePath(frame, file));
  };
  const auto check_size = [&](const auto& image, std::string_view file) {
    if (image.width() != width_ || image.height() != height_) {
      throw core::Error::BadInput(path(file).string(),
                                  core::StrCat("is ", image.width(), "x", image.height(),
                                               ", dataset.json says ", width_, "x", height_));
    }
  };

  HumanFrame f;
  f.frame = frame;
  const std::filesystem::path json_path = path("frame.json");
  const std::string where = json_path.string();
  const core::Json j = core::ReadJsonFile(json_path);
  f.camera.intrinsics = core::IntrinsicsFromJson(Field<core::Json>(j, "intrinsics", where), where);
  f.camera.T_world_from_camera =
      IsometryFromJson(Field<core::Json>(j, "T_world_from_camera", where), where);
  for (const auto& p : Field<std::vector<std::array<double, 3>>>(j, "joints_camera_m", where))
    f.joints_camera_m.emplace_back(p[0], p[1], p[2]);
  for (const auto& p : Field<std::vector<std::array<double, 2>>>(j, "joints_px", where))
    f.joints_px.emplace_back(p[0], p[1]);
  f.joint_visible = Field<std::vector<uint8_t>>(j, "joint_visible", where);
  // Readers index the three per joint lists together (methods read joint_visible[j]).
  if (f.joints_px.size() != f.joints_camera_m.size() ||
      f.joint_visible.size() != f.joints_camera_m.size()) {
    throw core::Error::BadInput(
        where, core::StrCat("joints_camera_m, joints_px and joint_visible have ",
                            f.joints_camera_m.size(), ", ", f.joints_px.size(), " and ",
                            f.joint_visible.size(), " entries; they must be equal"));
  }
  f.shape_id = Field<int>(j, "shape_id", where);
  f.theta = Field<std::vector<double>>(j, "theta", where);
  f.mocap_source = Field<std::string>(j, "mocap_source", where);
  f.mocap_frame = Field<int64_t>(j, "mocap_frame", where);
  f.torso_yaw_deg = Field<double>(j, "torso_yaw_deg", where);
  if (j.contains("baseline_m")) f.baseline_m = Field<double>(j, "baseline_m", where);

  if (buffers.depth) {
    f.depth_m = core::ReadExrFloatChannel(path("depth.exr"), "Y");
    check_size(f.depth_m, "depth.exr");
    if (listed("gt_depth.exr")) {
      f.gt_depth_m = core::ReadExrFloatChannel(path("gt_depth.exr"), "Y");
      check_size(f.gt_depth_m, "gt_depth.exr");
    } else {
      f.gt_depth_m = f.depth_m.Clone();  // An ideal sensor: what it reports is the render.
    }
  }
  if (buffers.parts) {
    f.parts = core::ReadPng8(path("parts.png"));
    check_size(f.parts, "parts.png");
  }
  if (buffers.mask) {
    f.mask = ReadMask(path("mask.png"));
    check_size(f.mask, "mask.png");
    f.gt_mask = listed("gt_mask.png") ? ReadMask(path("gt_mask.png")) : f.mask.Clone();
    check_size(f.gt_mask, "gt_mask.png");
  }
  if (buffers.correspondences) {
    const std::filesystem::path exr_path = path("correspondences.exr");
    const core::ExrImage exr = core::ReadExr(exr_path);
    if (exr.width != width_ || exr.height != height_)
      throw core::Error::BadInput(exr_path.string(), "has the wrong size");
    f.correspondence = core::Image<float>(width_, height_, 3);
    const char* names[3] = {"canonical.X", "canonical.Y", "canonical.Z"};
    for (int c = 0; c < 3; ++c) {
      const core::ExrChannel* channel = exr.Find(names[c]);
      if (channel == nullptr || channel->type == core::ExrPixelType::kUint)
        throw core::Error::BadInput(exr_path.string(),
                                    core::StrCat("no float channel '", names[c], "'"));
      for (int y = 0; y < height_; ++y) {
        for (int x = 0; x < width_; ++x) f.correspondence(x, y, c) = channel->floats(x, y);
      }
    }
    for (const auto& [name, out] :
         {std::pair{"vertex_index", &f.vertex_index}, std::pair{"region_index", &f.region_index}}) {
      const core::ExrChannel* channel = exr.Find(name);
      if (channel == nullptr || channel->type != core::ExrPixelType::kUint)
        throw core::Error::BadInput(exr_path.string(),
                                    core::StrCat("no uint channel '", name, "'"));
      *out = channel->uints.Clone();
    }
  }
  if (buffers.stereo) {
    if (!stereo()) {
      throw core::Error::BadInput(dataset_.dir().string(),
                                  "stereo buffers asked of a human_depth dataset");
    }
    f.left_rgb = core::ReadPng8(path("left.png"));
    f.right_rgb = core::ReadPng8(path("right.png"));
    check_size(f.left_rgb, "left.png");
    check_size(f.right_rgb, "right.png");
    f.disparity_px = core::ReadExrFloatChannel(path("disparity.exr"), "Y");
    f.gt_disparity_px = core::ReadExrFloatChannel(path("gt_disparity.exr"), "Y");
    check_size(f.disparity_px, "disparity.exr");
    check_size(f.gt_disparity_px, "gt_disparity.exr");
    if (f.gt_depth_m.empty()) f.gt_depth_m = core::ReadExrFloatChannel(path("gt_depth.exr"), "Y");
  }
  return f;
}

std::vector<PixelCoord> HumanDataset::SamplePixels(int64_t frame, int count) const {
  if (frame < 0 || frame >= frames()) {
    throw core::Error::BadInput(dataset_.dir().string(),
                                core::StrCat("frame ", frame, " outside [0, ", frames(), ")"));
  }
  const core::Image<uint8_t> mask = ReadMask(dataset_.Path(HumanFramePath(frame, "mask.png")));
  return SampleForegroundPixels(mask.view(), count, dataset_.manifest().seed, frame);
}

}  // namespace posebench::scenes
