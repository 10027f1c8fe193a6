// posebench.Dataset, posebench.HumanFrame and posebench.ObjectFrame: the scenes/ readers
// (HumanDataset for human_depth / human_stereo, BopDataset for object_rgbd and any BOP folder)
// with their buffers exposed as numpy arrays that view the frame's memory.
#include <algorithm>
#include <array>
#include <cstring>
#include <memory>
#include <optional>
#include <string>
#include <system_error>
#include <vector>

#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include "core/error.h"
#include "core/strings.h"
#include "python/arrays.h"
#include "python/bindings.h"
#include "scenes/bop_dataset.h"
#include "scenes/dataset.h"
#include "scenes/human_dataset.h"

namespace posebench::python {
namespace {

namespace fs = std::filesystem;

// One image of a BOP dataset with its ground truth: p_camera_mm = R_m2c p_model_mm + t_m2c_mm.
struct ObjectFrame {
  std::string split;
  int scene_id = 0;
  int im_id = 0;
  core::Image<uint8_t> rgb;    // H x W x 3.
  core::Image<float> depth_m;  // 0 = invalid.
  std::array<double, 9> K{};   // Row-major 3x3.
  double depth_scale = 1.0;
  std::vector<int32_t> obj_ids;     // N.
  std::vector<double> R_m2c;        // N x 3 x 3, row-major.
  std::vector<double> t_m2c_m;      // N x 3, metres.
  std::vector<double> visib_fract;  // N, when scene_gt_info.json exists.
  int mask_width = 0, mask_height = 0;
  std::vector<uint8_t> masks;        // N x H x W, 1 inside the instance's full silhouette.
  std::vector<uint8_t> masks_visib;  // N x H x W, 1 where the instance is visible.
  bool has_masks = false;
};

struct ReadRequest {
  bool depth = true;
  bool parts = true;
  bool mask = true;
  std::optional<bool> correspondences;  // None: when the dataset has them.
  std::optional<bool> stereo;           // None: for human_stereo datasets.
  bool rgb = true;
};

py::array_t<double> RowMajor(const Eigen::MatrixXd& m) {
  py::array_t<double> out({static_cast<py::ssize_t>(m.rows()), static_cast<py::ssize_t>(m.cols())});
  auto r = out.mutable_unchecked<2>();
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    for (Eigen::Index j = 0; j < m.cols(); ++j) r(i, j) = m(i, j);
  }
  return out;
}

class PyDataset {
 public:
  PyDataset(const fs::path& dir, std::optional<bool> correspondences, std::optional<bool> stereo,
            std::optional<std::string> split) {
    defaults_.correspondences = correspondences;
    defaults_.stereo = stereo;
    std::error_code ec;
    const bool has_manifest = fs::is_regular_file(dir / "manifest.json", ec);
    std::string kind;
    if (has_manifest) {
      kind = scenes::Dataset::Open(dir).kind();
    } else if (fs::is_directory(dir, ec) && !scenes::BopDataset::Open(dir).Splits().empty()) {
      kind = "bop";  // A BOP folder written by other tools (no posebench manifest).
    } else {
      scenes::Dataset::Open(dir);  // Throws the reader's error naming manifest.json.
    }
    if (kind == "human_depth" || kind == "human_stereo") {
      human_.emplace(scenes::HumanDataset::Open(dir));
      if (split) throw core::Error::BadInput("split", "applies to BOP datasets only");
    } else if (kind == "object_rgbd" || kind == "bop") {
      bop_.emplace(scenes::BopDataset::Open(dir));
      const std::vector<std::string> splits = bop_->Splits();
      if (split && std::find(splits.begin(), splits.end(), *split) == splits.end())
        throw core::Error::BadInput(dir.string(), core::StrCat("no split '", *split, "' (",
                                                               core::StrJoin(splits, ", "), ")"));
      for (const std::string& s : splits) {
        if (split && s != *split) continue;
        for (int scene_id : bop_->SceneIds(s)) {
          const int scene_index = static_cast<int>(scenes_.size());
          scenes_.push_back({s, bop_->OpenScene(s, scene_id)});
          for (int im_id : scenes_.back().scene.ImageIds()) images_.push_back({scene_index, im_id});
        }
      }
    } else {
      throw core::Error::BadInput(
          dir.string(), core::StrCat("kind '", kind,
                                     "' cannot be read by posebench.Dataset (human_depth, "
                                     "human_stereo, object_rgbd or a BOP folder)"));
    }
    dir_ = dir;
    kind_ = kind;
  }

  const std::string& kind() const { return kind_; }
  const fs::path& dir() const { return dir_; }
  int64_t size() const { return human_ ? human_->frames() : static_cast<int64_t>(images_.size()); }
  const ReadRequest& defaults() const { return defaults_; }
  const scenes::HumanDataset* human() const { return human_ ? &*human_ : nullptr; }
  const scenes::BopDataset* bop() const { return bop_ ? &*bop_ : nullptr; }

  // Python-style index (negative from the end) -> frame, IndexError outside.
  int64_t Index(int64_t i) const {
    const int64_t n = size();
    const int64_t k = i < 0 ? i + n : i;
    if (k < 0 || k >= n)
      throw py::index_error(core::StrCat("frame ", i, " outside [0, ", n, ") of ", dir_.string()));
    return k;
  }

  // Thread-safe: called with the GIL released.
  scenes::HumanFrame ReadHuman(int64_t frame, const ReadRequest& request) const {
    scenes::HumanFrameBuffers buffers;
    buffers.depth = request.depth;
    buffers.parts = request.parts;
    buffers.mask = request.mask;
    buffers.correspondences =
        request.correspondences.value_or(human_->dataset().manifest().files.contains(
            scenes::HumanFramePath(frame, "correspondences.exr")));
    buffers.stereo = request.stereo.value_or(human_->stereo());
    return human_->Read(frame, buffers);
  }

  ObjectFrame ReadObject(int64_t index, const ReadRequest& request) const {
    const auto [scene_index, im_id] = images_[static_cast<size_t>(index)];
    const SceneEntry& entry = scenes_[static_cast<size_t>(scene_index)];
    const scenes::BopScene& scene = entry.scene;
    ObjectFrame f;
    f.split = entry.split;
    f.scene_id = scene.scene_id();
    f.im_id = im_id;
    const scenes::BopImageCamera& camera = scene.Camera(im_id);
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) f.K[static_cast<size_t>(r * 3 + c)] = camera.K(r, c);
    }
    f.depth_scale = camera.depth_scale;
    if (request.rgb) f.rgb = scene.ReadRgb(im_id);
    if (request.depth) f.depth_m = scene.ReadDepth_m(im_id);
    const std::vector<scenes::BopGtPose>& gt = scene.Gt(im_id);
    for (const scenes::BopGtPose& pose : gt) {
      f.obj_ids.push_back(pose.obj_id);
      for (int r = 0; r < 3; ++r) {
        for (int c = 0; c < 3; ++c) f.R_m2c.push_back(pose.R_m2c(r, c));
      }
      const Eigen::Vector3d t = pose.t_m2c_m();
      f.t_m2c_m.insert(f.t_m2c_m.end(), {t.x(), t.y(), t.z()});
    }
    const std::vector<scenes::BopGtInfo>& info = scene.GtInfo(im_id);
    if (info.size() == gt.size()) {
      for (const scenes::BopGtInfo& i : info) f.visib_fract.push_back(i.visib_fract);
    }
    if (request.mask) {
      f.has_masks = true;
      f.mask_width = !f.depth_m.empty() ? f.depth_m.width() : f.rgb.width();
      f.mask_height = !f.depth_m.empty() ? f.depth_m.height() : f.rgb.height();
      for (int gt_id = 0; gt_id < static_cast<int>(gt.size()); ++gt_id) {
        for (const bool visib : {false, true}) {
          const core::Image<uint8_t> mask =
              visib ? scene.ReadMaskVisib(im_id, gt_id) : scene.ReadMask(im_id, gt_id);
          if (f.mask_width == 0) {
            f.mask_width = mask.width();
            f.mask_height = mask.height();
          }
          if (mask.width() != f.mask_width || mask.height() != f.mask_height ||
              mask.channels() != 1)
            throw core::Error::BadInput(
                (scene.dir() / (visib ? "mask_visib" : "mask")).string(),
                core::StrCat("image ", im_id, " instance ", gt_id, ": mask is ", mask.width(), "x",
                             mask.height(), ", the image is ", f.mask_width, "x", f.mask_height));
          std::vector<uint8_t>& out = visib ? f.masks_visib : f.masks;
          for (const uint8_t v : mask.pixels()) out.push_back(v != 0 ? 1 : 0);
        }
      }
    }
    return f;
  }

 private:
  struct SceneEntry {
    std::string split;
    scenes::BopScene scene;
  };
  struct ImageEntry {
    int scene_index = 0;
    int im_id = 0;
  };

  fs::path dir_;
  std::string kind_;
  ReadRequest defaults_;
  std::optional<scenes::HumanDataset> human_;
  std::optional<scenes::BopDataset> bop_;
  std::vector<SceneEntry> scenes_;
  std::vector<ImageEntry> images_;
};

py::object Read(const PyDataset& d, int64_t index, const ReadRequest& request) {
  const int64_t k = d.Index(index);
  if (d.human() != nullptr) {
    scenes::HumanFrame frame;
    {
      py::gil_scoped_release release;
      frame = d.ReadHuman(k, request);
    }
    return py::cast(std::move(frame));
  }
  ObjectFrame frame;
  {
    py::gil_scoped_release release;
    frame = d.ReadObject(k, request);
  }
  return py::cast(std::move(frame));
}

struct DatasetIterator {
  std::shared_ptr<PyDataset> dataset;
  int64_t next = 0;
};

// A property returning a view of one image member of a frame.
template <typename Frame, typename T>
auto ImageProperty(core::Image<T> Frame::*member) {
  return [member](py::object self) -> py::object {
    return ImageArray(self.cast<const Frame&>().*member, self);
  };
}

py::array_t<double> Points(const std::vector<Eigen::Vector3d>& points, py::handle owner) {
  static_assert(sizeof(Eigen::Vector3d) == 3 * sizeof(double));
  return BufferArray(points.empty() ? nullptr : points.front().data(),
                     {static_cast<py::ssize_t>(points.size()), 3}, owner);
}

py::array_t<double> Points(const std::vector<Eigen::Vector2d>& points, py::handle owner) {
  static_assert(sizeof(Eigen::Vector2d) == 2 * sizeof(double));
  return BufferArray(points.empty() ? nullptr : points.front().data(),
                     {static_cast<py::ssize_t>(points.size()), 2}, owner);
}

py::array_t<double> Isometry(const Eigen::Isometry3d& t) {
  return RowMajor(t.matrix());
}

}  // namespace

void BindDatasets(py::module_& m) {
  py::class_<scenes::HumanFrame>(m, "HumanFrame", R"doc(
One frame of a human_depth or human_stereo dataset (scenes/human_dataset.h). Image buffers are
numpy arrays viewing the frame's memory (no copy; their base is the frame); a buffer that was not
read is None. Depths are float32 metres (0 = invalid), row-major (height, width).)doc")
      .def_readonly("frame", &scenes::HumanFrame::frame)
      .def_property_readonly(
          "depth", ImageProperty(&scenes::HumanFrame::depth_m),
          "float32 (H, W) metres: what the sensor reports (human_stereo: SGBM), 0 = invalid")
      .def_property_readonly("gt_depth", ImageProperty(&scenes::HumanFrame::gt_depth_m),
                             "float32 (H, W) metres: the noiseless render, 0 = nothing hit")
      .def_property_readonly("parts", ImageProperty(&scenes::HumanFrame::parts),
                             "uint8 (H, W): body part 0..30, 255 off the body")
      .def_property_readonly("mask", ImageProperty(&scenes::HumanFrame::mask),
                             "uint8 (H, W): 1 = body foreground")
      .def_property_readonly("gt_mask", ImageProperty(&scenes::HumanFrame::gt_mask),
                             "uint8 (H, W): 1 = true silhouette")
      .def_property_readonly(
          "correspondences", ImageProperty(&scenes::HumanFrame::correspondence),
          "float32 (H, W, 3): canonical (Vitruvian) xyz in metres, 0 off the body")
      .def_property_readonly("vertex_index", ImageProperty(&scenes::HumanFrame::vertex_index),
                             "uint32 (H, W): nearest base-mesh vertex, 0xFFFFFFFF off the body")
      .def_property_readonly("region_index", ImageProperty(&scenes::HumanFrame::region_index),
                             "uint32 (H, W): MSIG discretisation point, 0xFFFFFFFF off the body")
      .def_property_readonly("left_rgb", ImageProperty(&scenes::HumanFrame::left_rgb),
                             "uint8 (H, W, 3): human_stereo left image")
      .def_property_readonly("right_rgb", ImageProperty(&scenes::HumanFrame::right_rgb),
                             "uint8 (H, W, 3): human_stereo right image")
      .def_property_readonly("disparity", ImageProperty(&scenes::HumanFrame::disparity_px),
                             "float32 (H, W) pixels: SGBM disparity, 0 = invalid")
      .def_property_readonly("gt_disparity", ImageProperty(&scenes::HumanFrame::gt_disparity_px),
                             "float32 (H, W) pixels: true disparity, 0 = no surface")
      .def_property_readonly(
          "joints",
          [](py::object self) {
            return Points(self.cast<const scenes::HumanFrame&>().joints_camera_m, self);
          },
          "float64 (20, 3): joints in camera-frame metres, canonical order (joint_names)")
      .def_property_readonly(
          "joints_px",
          [](py::object self) {
            return Points(self.cast<const scenes::HumanFrame&>().joints_px, self);
          },
          "float64 (20, 2): joints projected into the image (pixels)")
      .def_property_readonly(
          "joint_visible",
          [](const scenes::HumanFrame& f) {
            py::array_t<bool> out(static_cast<py::ssize_t>(f.joint_visible.size()));
            bool* o = out.mutable_data();
            for (size_t j = 0; j < f.joint_visible.size(); ++j) o[j] = f.joint_visible[j] != 0;
            return out;
          },
          "bool (20,): in the image and not self-occluded")
      .def_property_readonly(
          "K", [](const scenes::HumanFrame& f) { return RowMajor(f.camera.intrinsics.K()); },
          "float64 (3, 3): intrinsics")
      .def_property_readonly(
          "intrinsics",
          [](const scenes::HumanFrame& f) {
            const core::PinholeIntrinsics& k = f.camera.intrinsics;
            py::dict d;
            d["fx"] = k.fx;
            d["fy"] = k.fy;
            d["cx"] = k.cx;
            d["cy"] = k.cy;
            d["width"] = k.width;
            d["height"] = k.height;
            return d;
          },
          "dict fx, fy, cx, cy (pixels), width, height")
      .def_property_readonly(
          "T_world_from_camera",
          [](const scenes::HumanFrame& f) { return Isometry(f.camera.T_world_from_camera); },
          "float64 (4, 4): camera pose")
      .def_readonly("shape_id", &scenes::HumanFrame::shape_id)
      .def_property_readonly(
          "theta",
          [](py::object self) {
            const auto& theta = self.cast<const scenes::HumanFrame&>().theta;
            return BufferArray(theta.data(), {static_cast<py::ssize_t>(theta.size())}, self);
          },
          "float64: the pose vector of bodymodels/lbs.h")
      .def_readonly("mocap_source", &scenes::HumanFrame::mocap_source)
      .def_readonly("mocap_frame", &scenes::HumanFrame::mocap_frame)
      .def_readonly("torso_yaw_deg", &scenes::HumanFrame::torso_yaw_deg)
      .def_readonly("baseline_m", &scenes::HumanFrame::baseline_m)
      .def("__repr__", [](const scenes::HumanFrame& f) {
        return core::StrCat("<posebench.HumanFrame ", f.frame, " ", f.camera.intrinsics.width, "x",
                            f.camera.intrinsics.height, ">");
      });

  py::class_<ObjectFrame>(m, "ObjectFrame", R"doc(
One image of a BOP dataset (object_rgbd or any BOP folder; scenes/bop_dataset.h) with its N
annotated instances: p_camera = R_m2c p_model + t_m2c. Images are numpy arrays viewing the frame's
memory; masks are stacked (N, H, W) with 1 inside.)doc")
      .def_readonly("split", &ObjectFrame::split)
      .def_readonly("scene_id", &ObjectFrame::scene_id)
      .def_readonly("im_id", &ObjectFrame::im_id)
      .def_property_readonly("rgb", ImageProperty(&ObjectFrame::rgb), "uint8 (H, W, 3)")
      .def_property_readonly("depth", ImageProperty(&ObjectFrame::depth_m),
                             "float32 (H, W) metres, 0 = invalid")
      .def_property_readonly(
          "K",
          [](py::object self) {
            return BufferArray(self.cast<const ObjectFrame&>().K.data(), {3, 3}, self);
          },
          "float64 (3, 3): intrinsics")
      .def_readonly("depth_scale", &ObjectFrame::depth_scale)
      .def_property_readonly(
          "obj_ids",
          [](py::object self) {
            const auto& ids = self.cast<const ObjectFrame&>().obj_ids;
            return BufferArray(ids.data(), {static_cast<py::ssize_t>(ids.size())}, self);
          },
          "int32 (N,): object id of each instance")
      .def_property_readonly(
          "R_m2c",
          [](py::object self) {
            const auto& f = self.cast<const ObjectFrame&>();
            return BufferArray(f.R_m2c.data(), {static_cast<py::ssize_t>(f.obj_ids.size()), 3, 3},
                               self);
          },
          "float64 (N, 3, 3): model-to-camera rotations")
      .def_property_readonly(
          "t_m2c",
          [](py::object self) {
            const auto& f = self.cast<const ObjectFrame&>();
            return BufferArray(f.t_m2c_m.data(), {static_cast<py::ssize_t>(f.obj_ids.size()), 3},
                               self);
          },
          "float64 (N, 3): model-to-camera translations in metres")
      .def_property_readonly(
          "visib_fract",
          [](py::object self) -> py::object {
            const auto& f = self.cast<const ObjectFrame&>();
            if (f.visib_fract.empty() && !f.obj_ids.empty()) return py::none();
            return BufferArray(f.visib_fract.data(),
                               {static_cast<py::ssize_t>(f.visib_fract.size())}, self);
          },
          "float64 (N,): visible fraction (scene_gt_info.json), None without that file")
      .def_property_readonly(
          "masks",
          [](py::object self) -> py::object {
            const auto& f = self.cast<const ObjectFrame&>();
            if (!f.has_masks) return py::none();
            return BufferArray(
                f.masks.data(),
                {static_cast<py::ssize_t>(f.obj_ids.size()), f.mask_height, f.mask_width}, self);
          },
          "uint8 (N, H, W): 1 inside each instance's full silhouette (mask/)")
      .def_property_readonly(
          "masks_visib",
          [](py::object self) -> py::object {
            const auto& f = self.cast<const ObjectFrame&>();
            if (!f.has_masks) return py::none();
            return BufferArray(
                f.masks_visib.data(),
                {static_cast<py::ssize_t>(f.obj_ids.size()), f.mask_height, f.mask_width}, self);
          },
          "uint8 (N, H, W): 1 where each instance is visible (mask_visib/)")
      .def("__repr__", [](const ObjectFrame& f) {
        return core::StrCat("<posebench.ObjectFrame ", f.split, " scene ", f.scene_id, " image ",
                            f.im_id, ", ", f.obj_ids.size(), " instance(s)>");
      });

  py::class_<DatasetIterator>(m, "_DatasetIterator")
      .def("__iter__", [](py::object self) { return self; })
      .def("__next__", [](DatasetIterator& it) {
        if (it.next >= it.dataset->size()) throw py::stop_iteration();
        return Read(*it.dataset, it.next++, it.dataset->defaults());
      });

  py::class_<PyDataset, std::shared_ptr<PyDataset>>(m, "Dataset", R"doc(
A dataset folder: human_depth or human_stereo (frames are HumanFrame), object_rgbd or any BOP
folder (items are ObjectFrame, one per image, in split / scene / image order). len(), indexing
(negative from the end) and iteration read the default buffers; read() picks them.

correspondences, stereo: read those buffers (None: when the dataset has them).
split: BOP only, one split (e.g. "train"); None: every split.)doc")
      .def(py::init<const fs::path&, std::optional<bool>, std::optional<bool>,
                    std::optional<std::string>>(),
           py::arg("path"), py::kw_only(), py::arg("correspondences") = py::none(),
           py::arg("stereo") = py::none(), py::arg("split") = py::none())
      .def("__len__", &PyDataset::size)
      .def("__getitem__", [](const PyDataset& d, int64_t i) { return Read(d, i, d.defaults()); })
      .def("__iter__",
           [](std::shared_ptr<PyDataset> d) {
             return DatasetIterator{std::move(d), 0};
           })
      .def(
          "read",
          [](const PyDataset& d, int64_t i, bool depth, bool parts, bool mask,
             std::optional<bool> correspondences, std::optional<bool> stereo, bool rgb) {
            ReadRequest request;
            request.depth = depth;
            request.parts = parts;
            request.mask = mask;
            // None: as the Dataset was opened.
            request.correspondences =
                correspondences ? correspondences : d.defaults().correspondences;
            request.stereo = stereo ? stereo : d.defaults().stereo;
            request.rgb = rgb;
            return Read(d, i, request);
          },
          py::arg("index"), py::kw_only(), py::arg("depth") = true, py::arg("parts") = true,
          py::arg("mask") = true, py::arg("correspondences") = py::none(),
          py::arg("stereo") = py::none(), py::arg("rgb") = true,
          "Reads one frame with only the buffers asked for (human: depth, parts, mask, "
          "correspondences, stereo (None: as the Dataset was opened); BOP: rgb, depth, mask = "
          "the instance masks).")
      .def(
          "sample_pixels",
          [](const PyDataset& d, int64_t i, int count) {
            if (d.human() == nullptr)
              throw core::Error::BadInput(d.dir().string(),
                                          "sample_pixels needs a human_depth or human_stereo "
                                          "dataset");
            if (count < 0) throw core::Error::BadInput("count", "must be >= 0");
            const int64_t k = d.Index(i);
            std::vector<scenes::PixelCoord> pixels;
            {
              py::gil_scoped_release release;
              pixels = d.human()->SamplePixels(k, count);
            }
            static_assert(sizeof(scenes::PixelCoord) == 2 * sizeof(int32_t));
            std::vector<int32_t> xy(pixels.size() * 2);
            if (!pixels.empty()) std::memcpy(xy.data(), pixels.data(), xy.size() * sizeof(int32_t));
            return VectorArray(std::move(xy), {static_cast<py::ssize_t>(pixels.size()), 2});
          },
          py::arg("index"), py::arg("count"),
          "int32 (N, 2) columns x, y: up to count distinct foreground pixels drawn "
          "deterministically from (dataset seed, frame) in raster order, as forest training "
          "draws them (scenes/pixel_sampling.h)")
      .def_property_readonly(
          "kind", &PyDataset::kind,
          "human_depth, human_stereo, object_rgbd, or bop (a foreign BOP folder)")
      .def_property_readonly("path", &PyDataset::dir)
      .def_property_readonly("seed",
                             [](const PyDataset& d) -> py::object {
                               if (d.human() == nullptr) return py::none();
                               return py::int_(d.human()->dataset().manifest().seed);
                             })
      .def_property_readonly("width",
                             [](const PyDataset& d) -> py::object {
                               if (d.human() == nullptr) return py::none();
                               return py::int_(d.human()->width());
                             })
      .def_property_readonly("height",
                             [](const PyDataset& d) -> py::object {
                               if (d.human() == nullptr) return py::none();
                               return py::int_(d.human()->height());
                             })
      .def_property_readonly("joint_names",
                             [](const PyDataset& d) {
                               return d.human() != nullptr ? d.human()->joint_names()
                                                           : std::vector<std::string>{};
                             })
      .def_property_readonly("part_names",
                             [](const PyDataset& d) {
                               return d.human() != nullptr ? d.human()->part_names()
                                                           : std::vector<std::string>{};
                             })
      .def_property_readonly(
          "models",
          [](const PyDataset& d) {
            py::dict out;
            if (d.bop() == nullptr) return out;
            for (const auto& [id, info] : d.bop()->models()) {
              py::dict model;
              model["diameter_m"] = info.diameter_m();
              model["symmetric"] = info.symmetric();
              out[py::int_(id)] = model;
            }
            return out;
          },
          "BOP: obj_id -> {diameter_m, symmetric} (models_info.json)")
      .def("__repr__", [](const PyDataset& d) {
        return core::StrCat("<posebench.Dataset ", d.kind(), " ", d.dir().string(), ", ", d.size(),
                            " frame(s)>");
      });
}

}  // namespace posebench::python
