// `posebench body info [--json]`, `posebench body rig`, `posebench body pose --bvh FILE --frame N
// --shape K --out mesh.ply|obj` and `posebench body pictures --out DIR`: the rigged body of
// bodymodels/, its caches (rig, geodesic kernel) and posed meshes.
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>

#include <CLI/CLI.hpp>

#include "bodymodels/base_mesh.h"
#include "bodymodels/body_model.h"
#include "bodymodels/bvh.h"
#include "bodymodels/cache.h"
#include "bodymodels/capsule_body.h"
#include "bodymodels/geodesics.h"
#include "bodymodels/lbs.h"
#include "bodymodels/parts.h"
#include "bodymodels/pictures.h"
#include "bodymodels/retarget.h"
#include "bodymodels/shapes.h"
#include "cli/cli.h"
#include "core/data_paths.h"
#include "core/error.h"
#include "core/json.h"
#include "core/mesh_io.h"
#include "core/timing.h"

namespace posebench::cli {
namespace {

using Clock = core::SteadyClock;

bodymodels::BodyModel LoadBody(const std::string& name, bool rebuild,
                               bodymodels::BodyLoadSummary* summary) {
  if (name == "capsule") return bodymodels::MakeCapsuleBody();
  bodymodels::BodyLoadOptions options;
  options.rebuild_rig = rebuild;
  return bodymodels::LoadMakeHumanBody(options, summary);
}

core::Json InfoJson(const std::string& body_name) {
  bodymodels::BodyLoadSummary load;
  const bodymodels::BodyModel body = LoadBody(body_name, false, &load);
  bool kernel_cached = false;
  const bodymodels::GeodesicKernel kernel =
      bodymodels::LoadOrBuildGeodesicKernel(body.rest_mesh, body.name, {}, false, &kernel_cached);
  core::Json mocap = core::Json::object();
  for (const std::string& id : bodymodels::MocapClipIds()) {
    const auto path = core::FindDataFile(core::GetDataFile(id));
    mocap[id] =
        path ? core::Json(bodymodels::ReadBvhFile(*path).frames.size()) : core::Json(nullptr);
  }
  const std::vector<int32_t> parts = bodymodels::LabelBodyParts(body.rest_mesh, body.rig);
  std::vector<int> per_part(bodymodels::kNumBodyParts, 0);
  for (int32_t p : parts) ++per_part[static_cast<size_t>(p)];
  int parts_used = 0;
  for (int count : per_part) parts_used += count > 0 ? 1 : 0;
  const Eigen::AlignedBox3f box = body.rest_mesh.Bounds();
  return {{"body", body.name},
          {"vertices", body.rest_mesh.num_vertices()},
          {"triangles", body.rest_mesh.num_triangles()},
          {"height_m", box.sizes().y()},
          {"joints", bodymodels::kNumJoints},
          {"parts", parts_used},
          {"shapes", bodymodels::StandardBodyShapes().size()},
          {"mocap_frames", mocap},
          {"discretisation_points", kernel.num_points()},
          {"kernel_nonzeros", kernel.num_nonzeros()},
          {"kernel_sigma_m", kernel.options.sigma_m},
          {"kernel_cutoff_m", kernel.options.sigma_m * kernel.options.cutoff_sigmas},
          {"pose_parameters", bodymodels::kNumPoseParameters},
          {"rig_from_cache", load.rig_from_cache},
          {"kernel_from_cache", kernel_cached},
          {"cache_dir", bodymodels::CacheDirectory().string()}};
}

void AddBodyCommand(CLI::App& app, CommandRegistry& registry, const GlobalOptions& /*globals*/) {
  auto* body = app.add_subcommand("body", "The rigged human body: info, rig caches, posed meshes");
  body->require_subcommand(1);
  auto body_name = std::make_shared<std::string>("makehuman");
  auto add_body_option = [&](CLI::App* command) {
    command->add_option("--body", *body_name, "makehuman (Debian data) or capsule (procedural)")
        ->check(CLI::IsMember({"makehuman", "capsule"}));
  };

  auto* info =
      body->add_subcommand("info", "Print the body's sizes, parts, shapes, mocap and kernel");
  auto json = std::make_shared<bool>(false);
  info->add_flag("--json", *json, "Print one JSON object instead of text");
  add_body_option(info);
  registry.Add(info, [json, body_name] {
    const core::Json data = InfoJson(*body_name);
    if (*json) {
      std::cout << data.dump(2) << '\n';
      return 0;
    }
    std::cout << "body " << data["body"].get<std::string>() << ": " << data["vertices"]
              << " vertices, " << data["triangles"] << " triangles, height "
              << data["height_m"].get<double>() << " m\n  joints " << data["joints"] << ", parts "
              << data["parts"] << ", shapes " << data["shapes"] << ", pose parameters "
              << data["pose_parameters"] << "\n  mocap frames";
    for (const auto& [id, frames] : data["mocap_frames"].items())
      std::cout << ' ' << id << '=' << frames;
    std::cout << "\n  kernel " << data["discretisation_points"] << " points, "
              << data["kernel_nonzeros"] << " non-zeros\n  cache "
              << data["cache_dir"].get<std::string>() << '\n';
    return 0;
  });

  auto* rig = body->add_subcommand("rig", "Rebuild the cached rig and geodesic kernel");
  add_body_option(rig);
  registry.Add(rig, [body_name] {
    const auto start = Clock::now();
    bodymodels::BodyLoadSummary load;
    const bodymodels::BodyModel model = LoadBody(*body_name, true, &load);
    const auto rigged = Clock::now();
    const bodymodels::GeodesicKernel kernel =
        bodymodels::LoadOrBuildGeodesicKernel(model.rest_mesh, model.name, {}, true);
    const auto done = Clock::now();
    std::cout << "rig of " << model.name << " (" << model.rest_mesh.num_vertices()
              << " vertices) in " << core::Seconds(start, rigged) << " s";
    if (!load.rig_cache_file.empty()) std::cout << " -> " << load.rig_cache_file.string();
    std::cout << "\ngeodesic kernel (" << kernel.num_points() << " points, "
              << kernel.num_nonzeros() << " non-zeros) in " << core::Seconds(rigged, done)
              << " s -> " << bodymodels::CacheDirectory().string() << '\n';
    return 0;
  });

  auto* pose =
      body->add_subcommand("pose", "Write the body in one mocap frame and shape as PLY or OBJ");
  auto bvh = std::make_shared<std::string>();
  auto frame = std::make_shared<int>(0);
  auto shape = std::make_shared<int>(-1);
  auto out = std::make_shared<std::string>();
  pose->add_option("--bvh", *bvh, "BVH file, or a data id: bvh_01_01, bvh_01_03, bvh_boxing_toes")
      ->required();
  pose->add_option("--frame", *frame, "Frame index (0-based)");
  pose->add_option("--shape", *shape, "Body shape 0..14 (default: the base body)");
  pose->add_option("--out", *out, "Output mesh, .ply or .obj")->required();
  add_body_option(pose);
  registry.Add(pose, [bvh, frame, shape, out, body_name] {
    const std::filesystem::path out_path(*out);
    const std::string ext = out_path.extension().string();
    if (ext != ".ply" && ext != ".obj")
      throw core::Error::BadInput("--out", "must end in .ply or .obj");
    const auto& shapes = bodymodels::StandardBodyShapes();
    if (*shape < -1 || *shape >= static_cast<int>(shapes.size()))
      throw core::Error::BadInput("--shape",
                                  core::StrCat("must be in [0, ", shapes.size() - 1, "]"));
    bodymodels::BodyModel model = LoadBody(*body_name, false, nullptr);
    if (*shape >= 0) model = bodymodels::ApplyBodyShape(model, shapes[static_cast<size_t>(*shape)]);
    bool is_id = false;
    for (const auto& id : bodymodels::MocapClipIds()) is_id |= id == *bvh;
    const std::filesystem::path bvh_path =
        is_id ? core::RequireDataFile(*bvh) : std::filesystem::path(*bvh);
    const bodymodels::BvhMotion motion = bodymodels::ReadBvhFile(bvh_path);
    if (*frame < 0 || *frame >= static_cast<int>(motion.frames.size()))
      throw core::Error::BadInput(
          "--frame",
          core::StrCat("must be in [0, ", motion.frames.size() - 1, "] for ", bvh_path.string()));
    const bodymodels::MotionClip clip = bodymodels::Retarget(
        motion, bodymodels::DetectRetargetMap(motion), model.rig, bvh_path.stem().string());
    core::TriangleMesh mesh = model.rest_mesh;
    mesh.positions = bodymodels::PoseVertices(model.rest_mesh.positions, model.rig,
                                              clip.poses[static_cast<size_t>(*frame)]);
    mesh.vertex_int_attributes["part"] = bodymodels::LabelBodyParts(model.rest_mesh, model.rig);
    mesh.ComputeVertexNormals();
    if (ext == ".ply")
      core::WriteMeshPly(out_path, mesh);
    else
      core::WriteMeshObj(out_path, mesh);
    std::cout << "wrote " << out_path.string() << " (" << mesh.num_vertices() << " vertices, frame "
              << *frame << " of " << bvh_path.filename().string() << ")\n";
    return 0;
  });

  auto* pictures = body->add_subcommand("pictures", "Write the pictures of docs/bodymodels.md");
  auto folder = std::make_shared<std::string>("docs/images/bodymodels");
  pictures->add_option("--out", *folder, "Output folder");
  registry.Add(pictures, [folder] {
    for (const auto& file : bodymodels::WriteBodyPictures(*folder))
      std::cout << file.string() << '\n';
    return 0;
  });
}

POSEBENCH_REGISTER_COMMAND(20, AddBodyCommand);

}  // namespace
}  // namespace posebench::cli
