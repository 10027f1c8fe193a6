// `posebench render`: renders one view of a mesh file with a chosen backend and sensor model and
// writes the G-buffer and its description to a folder:
//   depth.exr        sensor depth, float32 metres in channel "Y", 0 = no measurement
//   depth.png        the same in uint16 millimetres (clamped to 65535)
//   depth_preview.png  a colour picture of the depth for people (Turbo, near = red)
//   triangle_id.exr  uint32 channel "Y": 1 + triangle index, 0 = background
//   rgb.png          Lambert + ambient shading with the mesh's colours and textures
//   normal.exr       camera-frame unit normals in channels "X", "Y", "Z"
//   meta.json        camera, backend, sensor and its parameters, seed, timings
// and for the stereo sensor left.png, right.png, disparity.exr and true_disparity.exr (pixels).
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>

#include <CLI/CLI.hpp>

#include "cli/cli.h"
#include "core/config.h"
#include "core/error.h"
#include "core/exr.h"
#include "core/json.h"
#include "core/mesh_io.h"
#include "core/png.h"
#include "core/timing.h"
#include "render/renderer.h"
#include "render/sensors.h"
#include "render/shapes.h"
#include "render/visualize.h"

namespace posebench::cli {
namespace {

struct RenderArgs {
  std::string mesh;
  std::string backend = "embree";
  int width = 640;
  int height = 480;
  double fx = 0;  // 0: 525 * width / 640 (Kinect v1's focal length, scaled).
  double fy = 0;
  double cx = -1;  // < 0: the image centre.
  double cy = -1;
  double distance_m = 0;  // 0: fit the mesh's bounding sphere into the frame.
  double yaw_deg = 0;
  std::string sensor = "ideal";
  std::string sensor_config;
  uint64_t seed = 0;
  std::string out;
};

core::Image<uint16_t> Millimetres(const core::Image<float>& depth_m) {
  core::Image<uint16_t> mm(depth_m.width(), depth_m.height());
  for (size_t i = 0; i < depth_m.size(); ++i) {
    mm.data()[i] =
        static_cast<uint16_t>(std::clamp<long>(std::lround(1000.0 * depth_m.data()[i]), 0, 65535));
  }
  return mm;
}

double MinPositive(const core::Image<float>& image) {
  float lo = 0;
  for (float v : image.pixels()) {
    if (v > 0 && (lo == 0 || v < lo)) lo = v;
  }
  return lo;
}

double MaxOf(const core::Image<float>& image) {
  float hi = 0;
  for (float v : image.pixels()) hi = std::max(hi, v);
  return hi;
}

int RunRender(const RenderArgs& args) {
  using Clock = core::SteadyClock;
  const std::filesystem::path out(args.out);
  std::error_code ec;
  std::filesystem::create_directories(out, ec);
  if (ec) throw core::Error::BadInput(args.out, "cannot create the output folder: " + ec.message());

  const auto t_load = Clock::now();
  const core::TriangleMesh mesh = core::LoadMesh(args.mesh);
  const double load_s = core::SecondsSince(t_load);

  core::PinholeIntrinsics k;
  k.width = args.width;
  k.height = args.height;
  k.fx = args.fx > 0 ? args.fx : 525.0 * args.width / 640.0;
  k.fy = args.fy > 0 ? args.fy : k.fx;
  k.cx = args.cx >= 0 ? args.cx : 0.5 * (args.width - 1);
  k.cy = args.cy >= 0 ? args.cy : 0.5 * (args.height - 1);
  k.Validate("--width/--height/--fx/--fy");

  const Eigen::AlignedBox3f bounds = mesh.Bounds();
  const Eigen::Vector3d centre = bounds.center().cast<double>();
  double distance_m = args.distance_m;
  if (distance_m <= 0) {
    const double radius = 0.5 * bounds.diagonal().norm();
    const double half_fov =
        std::min(std::atan(0.5 * k.width / k.fx), std::atan(0.5 * k.height / k.fy));
    distance_m = 1.05 * radius / std::sin(half_fov);
  }
  const core::Camera camera = render::OrbitCamera(k, centre, distance_m, args.yaw_deg);

  std::unique_ptr<render::Sensor> sensor;
  if (args.sensor_config.empty()) {
    sensor = render::CreateSensor(args.sensor);
  } else {
    const core::ConfigNode config = core::LoadYamlConfig(args.sensor_config);
    sensor = render::CreateSensor(args.sensor, &config);
  }

  std::unique_ptr<render::Renderer> renderer = render::CreateRenderer(args.backend);
  renderer->SetScene({&mesh, 1});
  const auto t_render = Clock::now();
  render::RenderRequest request;
  request.buffers.normal = true;
  request.buffers.rgb = true;
  render::GBuffer g;
  renderer->Render(camera, request, g);
  const double render_s = core::SecondsSince(t_render);
  const auto t_sensor = Clock::now();
  render::SensorFrame frame = sensor->Capture(*renderer, camera, args.seed, 0);
  const double sensor_s = core::SecondsSince(t_sensor);

  const auto t_write = Clock::now();
  core::WriteExr(out / "depth.exr", "Y", frame.depth_m.view());
  core::WritePng(out / "depth.png", Millimetres(frame.depth_m).view());
  // The preview's colour range comes from the ideal depth, so the noisy and ideal pictures of one
  // view compare colour for colour.
  core::WritePng(out / "depth_preview.png",
                 render::ColourizeDepth(frame.depth_m.view(), MinPositive(frame.ideal_depth_m),
                                        MaxOf(frame.ideal_depth_m))
                     .view());
  const core::ExrChannelView id_channel{"Y", core::ExrPixelType::kUint, {}, g.triangle_id.view()};
  core::WriteExr(out / "triangle_id.exr", k.width, k.height, {&id_channel, 1});
  core::WritePng(out / "rgb.png", g.rgb.view());
  core::Image<float> normal_channels[3];
  std::vector<core::ExrChannelView> normal_views;
  for (int c = 0; c < 3; ++c) {
    normal_channels[c] = core::Image<float>(k.width, k.height);
    for (size_t i = 0; i < normal_channels[c].size(); ++i)
      normal_channels[c].data()[i] = g.normal_camera.data()[3 * i + c];
    normal_views.push_back(
        {std::string(1, "XYZ"[c]), core::ExrPixelType::kFloat, normal_channels[c].view(), {}});
  }
  core::WriteExr(out / "normal.exr", k.width, k.height, normal_views);
  if (!frame.left_rgb.empty()) {
    core::WritePng(out / "left.png", frame.left_rgb.view());
    core::WritePng(out / "right.png", frame.right_rgb.view());
    core::WriteExr(out / "disparity.exr", "Y", frame.disparity_px.view());
    core::WriteExr(out / "true_disparity.exr", "Y", frame.true_disparity_px.view());
  }
  int covered = 0;
  int valid = 0;
  for (size_t i = 0; i < frame.depth_m.size(); ++i) {
    covered += frame.ideal_depth_m.data()[i] > 0;
    valid += frame.depth_m.data()[i] > 0;
  }
  const core::Json meta = {
      {"mesh", args.mesh},
      {"num_vertices", mesh.num_vertices()},
      {"num_triangles", mesh.num_triangles()},
      {"camera",
       {{"intrinsics", core::IntrinsicsToJson(k)},
        {"T_world_from_camera", core::IsometryToJson(camera.T_world_from_camera)},
        {"distance_m", distance_m},
        {"yaw_deg", args.yaw_deg}}},
      {"backend", renderer->backend()},
      {"backend_description", renderer->Describe()},
      {"sensor", {{"name", sensor->name()}, {"parameters", sensor->Parameters()}}},
      {"seed", args.seed},
      {"coverage", static_cast<double>(covered) / static_cast<double>(frame.depth_m.size())},
      {"valid_fraction", static_cast<double>(valid) / static_cast<double>(frame.depth_m.size())},
      {"depth", {{"file", "depth.exr"}, {"channel", "Y"}, {"unit", "m"}, {"invalid", 0}}},
      {"timings_s",
       {{"load", load_s},
        {"render", render_s},
        {"sensor", sensor_s},
        {"write", core::SecondsSince(t_write)}}}};
  core::WriteJsonFile(out / "meta.json", meta);
  return 0;
}

void AddRenderCommand(CLI::App& app, CommandRegistry& registry, const GlobalOptions& /*globals*/) {
  auto args = std::make_shared<RenderArgs>();
  CLI::App* command = app.add_subcommand(
      "render", "Render one view of a mesh file: depth, triangle ids, normals, RGB, sensor noise");
  command->add_option("--mesh", args->mesh, "Mesh file (any format assimp reads)")
      ->required()
      ->check(CLI::ExistingFile);
  command->add_option("--backend", args->backend, "embree, osmesa or egl")->capture_default_str();
  command->add_option("--width", args->width, "Image width in pixels")
      ->capture_default_str()
      ->check(CLI::Range(1, 16384));
  command->add_option("--height", args->height, "Image height in pixels")
      ->capture_default_str()
      ->check(CLI::Range(1, 16384));
  command->add_option("--fx", args->fx, "Focal length in pixels (default 525 * width / 640)");
  command->add_option("--fy", args->fy, "Vertical focal length (default fx)");
  command->add_option("--cx", args->cx, "Principal point x (default (width - 1) / 2)");
  command->add_option("--cy", args->cy, "Principal point y (default (height - 1) / 2)");
  command->add_option("--distance", args->distance_m,
                      "Camera distance from the mesh centre in metres (default: fit the mesh)");
  command->add_option("--yaw", args->yaw_deg,
                      "Camera position around the vertical axis in degrees (0: on the +z side)");
  command->add_option("--sensor", args->sensor, "ideal, kinect_v1, tof or stereo")
      ->capture_default_str();
  command
      ->add_option("--sensor-config", args->sensor_config,
                   "YAML file with the sensor's parameters (see docs/render.md)")
      ->check(CLI::ExistingFile);
  command->add_option("--seed", args->seed, "Noise seed")->capture_default_str();
  command->add_option("--out", args->out, "Output folder (created if missing)")->required();
  registry.Add(command, [args] { return RunRender(*args); });
}

POSEBENCH_REGISTER_COMMAND(30, AddRenderCommand);

}  // namespace
}  // namespace posebench::cli
