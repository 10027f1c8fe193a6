// Fuzz target: the JSON files of a BOP dataset (scenes/bop_dataset.h). The first byte picks which
// file the rest of the input becomes (camera.json, models/models_info.json, or the scene's
// scene_camera.json, scene_gt.json, scene_gt_info.json); the other files are small valid ones, so
// that BopDataset::Open and OpenScene reach the fuzzed file. Every image's camera, poses and GT
// info and every model's entry are then read (docs/fuzzing.md).
#include <array>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "core/internal/fuzz_target.h"
#include "scenes/bop_dataset.h"

namespace {

struct BopFile {
  const char* path;
  const char* valid;  // What the file holds when it is not the fuzzed one ("" = absent).
};

constexpr std::array<BopFile, 5> kFiles = {{
    {"camera.json", R"({"cx": 160.0, "cy": 120.0, "depth_scale": 1.0, "fx": 300.0, "fy": 300.0, )"
                    R"("height": 240, "width": 320})"},
    {"models/models_info.json",
     R"({"1": {"diameter": 100.0, "min_x": -50.0, "min_y": -50.0, "min_z": -50.0, )"
     R"("size_x": 100.0, "size_y": 100.0, "size_z": 100.0}})"},
    {"test/000000/scene_camera.json",
     R"({"0": {"cam_K": [300.0, 0.0, 160.0, 0.0, 300.0, 120.0, 0.0, 0.0, 1.0], )"
     R"("depth_scale": 1.0}})"},
    {"test/000000/scene_gt.json",
     R"({"0": [{"cam_R_m2c": [1, 0, 0, 0, 1, 0, 0, 0, 1], "cam_t_m2c": [0, 0, 500], )"
     R"("obj_id": 1}]})"},
    {"test/000000/scene_gt_info.json", ""},
}};

}  // namespace

POSEBENCH_FUZZ_TARGET(bop_json_fuzz, data) {
  namespace core = posebench::core;
  namespace scenes = posebench::scenes;
  if (data.empty()) return;
  const size_t fuzzed = data[0] % kFiles.size();
  const std::filesystem::path root = core::internal::FuzzScratchDir() / "bop";
  std::filesystem::remove_all(root);
  for (size_t i = 0; i < kFiles.size(); ++i) {
    if (i == fuzzed)
      core::internal::WriteFuzzFile(std::filesystem::path("bop") / kFiles[i].path, data.subspan(1));
    else if (*kFiles[i].valid != '\0')
      core::internal::WriteFuzzFile(std::filesystem::path("bop") / kFiles[i].path,
                                    std::string_view(kFiles[i].valid));
  }
  core::internal::ExpectSuccessOrBadInput([&] {
    const scenes::BopDataset bop = scenes::BopDataset::Open(root);
    for (const auto& [obj_id, info] : bop.models()) {
      bop.Model(obj_id).SymmetriesDiscrete_m();
      (void)info.symmetric();
    }
    for (const std::string& split : bop.Splits()) {
      for (int scene_id : bop.SceneIds(split)) {
        const scenes::BopScene scene = bop.OpenScene(split, scene_id);
        for (int im_id : scene.ImageIds()) {
          scene.Camera(im_id);
          for (const scenes::BopGtPose& gt : scene.Gt(im_id)) gt.T_camera_from_model_m();
          scene.GtInfo(im_id);
        }
      }
    }
  });
}

// A seed: the file selector byte, then the file's text. Built by append, not `char + string`,
// whose inlined copy gcc 12 reports at -O3 as out of bounds (-Warray-bounds, a false positive).
namespace {
std::string Seed(size_t file, std::string_view json) {
  std::string seed(1, static_cast<char>(file));
  seed.append(json);
  return seed;
}
}  // namespace

POSEBENCH_FUZZ_SEEDS(bop_json_fuzz) {
  std::vector<std::string> seeds;
  for (size_t i = 0; i < kFiles.size(); ++i) {
    if (*kFiles[i].valid != '\0') seeds.push_back(Seed(i, kFiles[i].valid));
  }
  // What bop_toolkit and BlenderProc write beyond the minimum: symmetries, world poses, GT info.
  seeds.push_back(Seed(1,
                       R"({"1": {"diameter": 102.1, "min_x": -37.9, "min_y": -38.8, )"
                       R"("min_z": -45.9, "size_x": 75.9, "size_y": 77.6, "size_z": 91.8, )"
                       R"("symmetries_discrete": [[-1, 0, 0, 0, 0, -1, 0, 0, 0, 0, 1, 0, )"
                       R"(0, 0, 0, 1]]}, "2": {"diameter": 60.0, "min_x": -30, "min_y": -30, )"
                       R"("min_z": -10, "size_x": 60, "size_y": 60, "size_z": 20, )"
                       R"("symmetries_continuous": [{"axis": [0, 0, 1], "offset": [0, 0, 0]}]}})"));
  seeds.push_back(Seed(2, R"({"0": {"cam_K": [572.4, 0.0, 325.3, 0.0, 573.6, 242.0, 0.0, 0.0, )"
                          R"(1.0], "cam_R_w2c": [1, 0, 0, 0, 1, 0, 0, 0, 1], "cam_t_w2c": )"
                          R"([0, 0, 0], "depth_scale": 0.1}, "3": {"cam_K": [572.4, 0.0, 325.3, )"
                          R"(0.0, 573.6, 242.0, 0.0, 0.0, 1.0], "depth_scale": 1.0}})"));
  seeds.push_back(Seed(4, R"({"0": [{"bbox_obj": [10, 20, 30, 40], "bbox_visib": [12, 20, 28, )"
                          R"(40], "px_count_all": 1200, "px_count_valid": 1100, )"
                          R"("px_count_visib": 1000, "visib_fract": 0.83}]})"));
  return seeds;
}
