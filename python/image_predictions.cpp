// Per-pixel prediction folders from numpy (metrics/image_predictions.h, docs/formats.md): body-part
// label images and dense correspondence images, written the way posebench's own methods write
// them, so that a Python method is scored by evaluate(..., task="human_parts" or
// "human_correspondences") exactly as ours are.
#include "metrics/image_predictions.h"

#include <cstdint>
#include <filesystem>
#include <map>
#include <string>

#include <pybind11/numpy.h>
#include <pybind11/stl/filesystem.h>

#include "core/error.h"
#include "core/image.h"
#include "core/strings.h"
#include "python/bindings.h"

namespace posebench::python {
namespace {

namespace fs = std::filesystem;

// A dict frame -> array, or an array whose first axis is the frame (row k = frame k), as a map of
// (frame, array of `ndim` dimensions); errors name `what`.
template <typename T>
std::map<int64_t, py::array_t<T, py::array::c_style | py::array::forcecast>> Frames(
    const py::object& value, int ndim, const std::string& what, const std::string& shape) {
  using Array = py::array_t<T, py::array::c_style | py::array::forcecast>;
  std::map<int64_t, Array> frames;
  const auto check = [&](const Array& a, const std::string& where) {
    if (!a || a.ndim() != ndim)
      throw core::Error::BadInput(where, core::StrCat("must be a ", shape, " array"));
    if (ndim == 3 && a.shape(2) != 3)
      throw core::Error::BadInput(where, core::StrCat("must be a ", shape, " array"));
  };
  if (py::isinstance<py::dict>(value)) {
    for (const auto& [key, item] : value.cast<py::dict>()) {
      const auto frame = key.template cast<int64_t>();
      if (frame < 0) throw core::Error::BadInput(what, "frame indices must be >= 0");
      const std::string where = core::StrCat(what, "[", frame, "]");
      Array a = Array::ensure(item);
      check(a, where);
      frames.emplace(frame, std::move(a));
    }
    return frames;
  }
  const Array all = Array::ensure(value);
  if (!all || all.ndim() != ndim + 1)
    throw core::Error::BadInput(what, core::StrCat("must be a (frames, ", shape.substr(1),
                                                   " array or a dict frame -> ", shape, " array"));
  for (py::ssize_t f = 0; f < all.shape(0); ++f) {
    Array a = Array::ensure(all[py::int_(f)]);
    check(a, core::StrCat(what, "[", f, "]"));
    frames.emplace(f, std::move(a));
  }
  return frames;
}

void WritePartsPredictions(const fs::path& path, const py::object& parts) {
  const auto frames = Frames<uint8_t>(parts, 2, "parts", "(H, W)");
  metrics::PredictionFolderWriter writer(path, metrics::kPartsFormat, metrics::kPartsFormatVersion);
  for (const auto& [frame, a] : frames) {
    for (py::ssize_t i = 0; i < a.size(); ++i)
      if (a.data()[i] > 30 && a.data()[i] != metrics::kNoPartPredicted)
        throw core::Error::BadInput(
            core::StrCat("parts[", frame, "]"),
            core::StrCat("label ", int{a.data()[i]}, " is neither a part 0..30 nor 255 (none)"));
    writer.WriteParts(frame, core::ImageView<const uint8_t>(a.data(), static_cast<int>(a.shape(1)),
                                                            static_cast<int>(a.shape(0))));
  }
  py::gil_scoped_release release;
  writer.Commit();
}

void WriteCorrespondencePredictions(const fs::path& path, const py::object& points,
                                    const py::object& vertex_index) {
  const auto frames = Frames<float>(points, 3, "points", "(H, W, 3)");
  std::map<int64_t, py::array_t<uint32_t, py::array::c_style | py::array::forcecast>> vertices;
  if (!vertex_index.is_none()) {
    vertices = Frames<uint32_t>(vertex_index, 2, "vertex_index", "(H, W)");
    for (const auto& [frame, v] : vertices) {
      const auto p = frames.find(frame);
      if (p == frames.end())
        throw core::Error::BadInput(core::StrCat("vertex_index[", frame, "]"),
                                    "has no points of that frame");
      if (v.shape(0) != p->second.shape(0) || v.shape(1) != p->second.shape(1))
        throw core::Error::BadInput(core::StrCat("vertex_index[", frame, "]"),
                                    "must have the size of points of that frame");
    }
    if (vertices.size() != frames.size())
      throw core::Error::BadInput("vertex_index", "must give every frame that points gives");
  }
  metrics::PredictionFolderWriter writer(path, metrics::kCorrespondencesFormat,
                                         metrics::kCorrespondencesFormatVersion);
  for (const auto& [frame, a] : frames) {
    const int width = static_cast<int>(a.shape(1)), height = static_cast<int>(a.shape(0));
    metrics::CorrespondenceImage image;
    image.canonical_m =
        core::Image<float>::CopyOf(core::ImageView<const float>(a.data(), width, height, 3));
    if (const auto v = vertices.find(frame); v != vertices.end())
      image.vertex_index = core::Image<uint32_t>::CopyOf(
          core::ImageView<const uint32_t>(v->second.data(), width, height));
    writer.WriteCorrespondences(frame, image);
  }
  py::gil_scoped_release release;
  writer.Commit();
}

}  // namespace

void BindImagePredictions(py::module_& m) {
  m.def("write_parts_predictions", &WritePartsPredictions, py::arg("path"), py::arg("parts"),
        R"doc(
Writes a body-part prediction folder (docs/formats.md) for evaluate(..., task="human_parts"):
parts is a (frames, H, W) uint8 array (row k = frame k) or a dict frame -> (H, W) array, a part
0..30 per pixel and 255 where none is predicted; a frame left out counts as not predicted. The
folder replaces `path` only once every frame is written.)doc");
  m.def("write_correspondence_predictions", &WriteCorrespondencePredictions, py::arg("path"),
        py::arg("points"), py::kw_only(), py::arg("vertex_index") = py::none(),
        R"doc(
Writes a correspondence prediction folder (docs/formats.md) for evaluate(...,
task="human_correspondences"): points is a (frames, H, W, 3) float32 array or a dict frame ->
(H, W, 3), the predicted point on the canonical (Vitruvian) body in metres, NaN where none is
predicted; vertex_index (same frames, (H, W) uint32, 0xFFFFFFFF = none), when given, names the
predicted base-mesh vertex and is scored instead of the point. The folder replaces `path` only once
every frame is written.)doc");
}

}  // namespace posebench::python
