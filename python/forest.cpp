// posebench.Forest: a depth-comparison forest model file (forest/model_file.h; e.g. the one
// `posebench train --method shotton_parts` writes) run over whole depth images with
// forest/depth_inference.h, the evaluator the methods use.
#include <cmath>
#include <memory>
#include <span>
#include <string>

#include <pybind11/numpy.h>
#include <pybind11/stl/filesystem.h>

#include "core/error.h"
#include "core/json.h"
#include "core/strings.h"
#include "forest/depth_inference.h"
#include "forest/features.h"
#include "forest/model_file.h"
#include "python/bindings.h"

namespace posebench::python {
namespace {

namespace fs = std::filesystem;
using Params = forest::DepthComparisonFeature::Params;

class PyForest {
 public:
  // Any objective and leaf model; the feature must be depth comparison. The background depth is
  // the metadata's "background_depth_m" when it has one, else the feature's default (1000 m, what
  // shotton_parts trains with).
  static std::unique_ptr<PyForest> Load(const fs::path& path) {
    const forest::RawModel raw = forest::ReadRawModel(path);
    const std::string where = path.string();
    const forest::ForestTags expected = {forest::DepthComparisonFeature::kTag, 0, raw.tags.leaf};
    auto f = std::unique_ptr<PyForest>(new PyForest());
    f->forest_ = forest::FromRawModel<Params>(
        raw, expected,
        [](const Params& p) {
          return std::isfinite(p.u_x) && std::isfinite(p.u_y) && std::isfinite(p.v_x) &&
                 std::isfinite(p.v_y);
        },
        where);
    if (f->forest_.trees.empty()) throw core::Error::BadInput(where, "holds no trees");
    if (f->forest_.leaf_size <= 0) throw core::Error::BadInput(where, "leaves hold no outputs");
    forest::DepthComparisonFeature::Options options;
    // Metadata is free-form; only a JSON object can set the background depth.
    const core::Json meta = core::Json::parse(f->forest_.metadata, nullptr, false);
    if (!meta.is_discarded() && meta.is_object() && meta.contains("background_depth_m")) {
      if (!meta["background_depth_m"].is_number())
        throw core::Error::BadInput(where, "metadata: background_depth_m must be a number");
      options.background_depth_m = meta["background_depth_m"].get<float>();
    }
    f->background_depth_m_ = options.background_depth_m;
    f->evaluator_ = std::make_unique<forest::DepthForestEvaluator>(f->forest_, options);
    f->path_ = path;
    return f;
  }

  // depth_m: (H, W) float32 metres -> (H, W, leaf_size) float32, the average over trees of the
  // leaf outputs (P(c | x) for class histograms); background pixels 0 when skip_background.
  py::array_t<float> Predict(py::array_t<float, py::array::c_style | py::array::forcecast> depth_m,
                             bool skip_background) const {
    if (depth_m.ndim() != 2)
      throw core::Error::BadInput("depth", core::StrCat("must be a (height, width) array, got ",
                                                        depth_m.ndim(), " dimension(s)"));
    const auto h = depth_m.shape(0), w = depth_m.shape(1);
    const auto size = static_cast<py::ssize_t>(forest_.leaf_size);
    py::array_t<float> out({h, w, size});
    const core::ImageView<const float> view(depth_m.data(), static_cast<int>(w),
                                            static_cast<int>(h));
    std::span<float> span(out.mutable_data(), static_cast<size_t>(h * w * size));
    forest::DepthInferenceOptions options;
    options.skip_background = skip_background;
    {
      py::gil_scoped_release release;
      evaluator_->PredictAverage(view, span, options);
    }
    return out;
  }

  const forest::Forest<Params>& forest() const { return forest_; }
  const fs::path& path() const { return path_; }
  float background_depth_m() const { return background_depth_m_; }

 private:
  PyForest() = default;

  forest::Forest<Params> forest_;  // The evaluator points into its leaves: never moved.
  std::unique_ptr<forest::DepthForestEvaluator> evaluator_;
  fs::path path_;
  float background_depth_m_ = 0.0f;
};

}  // namespace

void BindForest(py::module_& m) {
  py::class_<PyForest>(m, "Forest", R"doc(
A per-pixel depth-comparison forest (Shotton et al. 2011 features) loaded from a model file, e.g.
the one `posebench train --method shotton_parts` writes. predict() runs every pixel of a depth
image through every tree (forest/depth_inference.h, the evaluator the methods use).)doc")
      .def_static("load", &PyForest::Load, py::arg("path"),
                  "Loads a model file; bad or foreign files raise posebench.BadInputError")
      .def("predict", &PyForest::Predict, py::arg("depth"), py::kw_only(),
           py::arg("skip_background") = true,
           "depth: (H, W) float32 metres -> (H, W, leaf_size) float32: per pixel the average "
           "over trees of the leaf outputs (class histograms: P(part | pixel)). Pixels without "
           "a surface (0, non-finite, >= background_depth_m) get zeros when skip_background.")
      .def_property_readonly("leaf_size", [](const PyForest& f) { return f.forest().leaf_size; })
      .def_property_readonly("num_trees", [](const PyForest& f) { return f.forest().trees.size(); })
      .def_property_readonly("background_depth_m", &PyForest::background_depth_m)
      .def_property_readonly("path", &PyForest::path)
      .def_property_readonly(
          "tags",
          [](const PyForest& f) {
            py::dict d;
            d["feature"] = forest::FeatureName(f.forest().tags.feature);
            d["objective"] = forest::ObjectiveName(f.forest().tags.objective);
            d["leaf"] = forest::LeafName(f.forest().tags.leaf);
            return d;
          },
          "dict feature, objective, leaf: the model's type names")
      .def_property_readonly(
          "metadata",
          [](const PyForest& f) -> py::object {
            const std::string& text = f.forest().metadata;
            if (text.empty()) return py::none();
            if (core::Json::parse(text, nullptr, false).is_discarded()) return py::str(text);
            return py::module_::import("json").attr("loads")(text);
          },
          "the model's metadata: JSON as Python objects, other text as str, None when empty")
      .def("__repr__", [](const PyForest& f) {
        return core::StrCat("<posebench.Forest ", f.path().string(), ": ", f.forest().trees.size(),
                            " tree(s), ", f.forest().leaf_size, " output(s) per leaf>");
      });
}

}  // namespace posebench::python
