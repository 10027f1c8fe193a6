// Writing datasets in the BOP layout, the writing side of scenes/bop_dataset.h (whose types it
// takes): the text of every BOP JSON file laid out as bop_toolkit writes it, and the names of the
// scene folders, images, masks and models. Callers write the files (object_rgbd hands them to the
// dataset writer, so that every file has one writer).
//
//   files.push_back({BopSceneDir("train", 3) + "/scene_gt.json", BopSceneGtJson(gt)});
#pragma once

#include <cstdint>
#include <map>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "scenes/bop_dataset.h"

namespace posebench::scenes {

// camera.json: cx, cy, depth_scale, fx, fy, height, width (the intrinsics' size and focal
// lengths), indented by two spaces.
std::string BopCameraJson(const BopCameraInfo& camera);

// models/models_info.json: per model (in the order given, by obj_id) diameter, min_x/y/z,
// size_x/y/z in millimetres, then symmetries_discrete (row-major 4x4, translation in millimetres)
// and symmetries_continuous ({axis, offset}) when the model has any.
std::string BopModelsInfoJson(std::span<const BopModelInfo> models);
// models/models_names.json (posebench's, beside models_info.json): obj_id -> name.
std::string BopModelsNamesJson(std::span<const std::pair<int, std::string>> names);

// A scene's three files, keyed by image id: scene_camera.json (cam_K, cam_R_w2c and cam_t_w2c
// when set, depth_scale), scene_gt.json (cam_R_m2c, cam_t_m2c, obj_id per instance, in gt_id
// order) and scene_gt_info.json (bbox_obj, bbox_visib, px_count_all, px_count_valid,
// px_count_visib, visib_fract).
std::string BopSceneCameraJson(const std::map<int, BopImageCamera>& cameras);
std::string BopSceneGtJson(const std::map<int, std::vector<BopGtPose>>& gt);
std::string BopSceneGtInfoJson(const std::map<int, std::vector<BopGtInfo>>& gt_info);

// A model file (models/obj_<obj_id:06d>.ply) of `mesh_m` (metres): binary little-endian PLY in
// millimetres with normals and 8-bit vertex colours, as bop_toolkit's load_ply reads it (x y z
// nx ny nz red green blue, "vertex_indices" faces), with the header line "comment <comment>".
// A vertex takes the colour of the first triangle that uses it: its material's diffuse colour
// times its texture's mean; vertices of no material's triangle are 0.8 grey.
std::string BopModelPly(const core::TriangleMesh& mesh_m, std::string_view comment);

// "<split>/<scene_id:06d>": a scene's folder, relative to the dataset.
std::string BopSceneDir(std::string_view split, int64_t scene_id);
// "<im_id:06d>.png", in the scene's rgb/ and depth/ folders.
std::string BopImageFileName(int im_id);
// "<im_id:06d>_<gt_id:06d>.png", in the scene's mask/ and mask_visib/ folders.
std::string BopMaskFileName(int im_id, int gt_id);
// "models/obj_<obj_id:06d>.ply", relative to the dataset.
std::string BopModelPath(int obj_id);

}  // namespace posebench::scenes
