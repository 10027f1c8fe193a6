#include "scenes/skeleton_pairs.h"

#include <cmath>
#include <map>
#include <memory>
#include <mutex>

#include "bodymodels/body_model.h"
#include "bodymodels/lbs.h"
#include "bodymodels/pose_sampler.h"
#include "bodymodels/retarget.h"
#include "bodymodels/shapes.h"
#include "core/error.h"
#include "core/png.h"
#include "core/strings.h"
#include "core/thread_pool.h"
#include "render/renderer.h"

namespace posebench::scenes {
namespace {

constexpr int kNumJoints = bodymodels::kNumJoints;
constexpr double kPi = 3.14159265358979323846;
constexpr int kFormatVersion = 1;

core::Json Vec3Json(const Eigen::Vector3d& v) {
  return core::Json::array({v.x(), v.y(), v.z()});
}

core::Json SkeletonJson(const Skeleton& s) {
  core::Json rows = core::Json::array();
  for (const auto& joint : s) rows.push_back(Vec3Json(joint));
  return rows;
}

Skeleton SkeletonFromJson(const core::Json& rows, const std::string& where) {
  if (!rows.is_array() || rows.size() != kNumJoints) {
    throw core::Error::BadInput(where, core::StrCat("expected ", kNumJoints, " joints"));
  }
  Skeleton s;
  for (int j = 0; j < kNumJoints; ++j) {
    const auto& row = rows[static_cast<size_t>(j)];
    if (!row.is_array() || row.size() != 3) {
      throw core::Error::BadInput(where, core::StrCat("joint ", j, ": expected [x, y, z]"));
    }
    s[static_cast<size_t>(j)] = {row[0].get<double>(), row[1].get<double>(), row[2].get<double>()};
  }
  return s;
}

// Left/right limb joints, paired.
const std::vector<std::pair<int, int>>& LeftRightPairs() {
  using bodymodels::Index;
  using bodymodels::Joint;
  static const std::vector<std::pair<int, int>> pairs = {
      {Index(Joint::kShoulderLeft), Index(Joint::kShoulderRight)},
      {Index(Joint::kElbowLeft), Index(Joint::kElbowRight)},
      {Index(Joint::kWristLeft), Index(Joint::kWristRight)},
      {Index(Joint::kHandLeft), Index(Joint::kHandRight)},
      {Index(Joint::kHipLeft), Index(Joint::kHipRight)},
      {Index(Joint::kKneeLeft), Index(Joint::kKneeRight)},
      {Index(Joint::kAnkleLeft), Index(Joint::kAnkleRight)},
      {Index(Joint::kFootLeft), Index(Joint::kFootRight)},
  };
  return pairs;
}

Eigen::Vector3d Noise(core::Rng& rng, double sigma) {
  const double x = rng.Normal(), y = rng.Normal(), z = rng.Normal();
  return sigma * Eigen::Vector3d(x, y, z);
}

}  // namespace

core::Json SkeletonEstimatorSimulatorOptions::ToJson() const {
  return core::Json{{"occlusion_margin_m", occlusion_margin_m},
                    {"occluded_push_back_m", occluded_push_back_m},
                    {"sigma_occluded_m", sigma_occluded_m},
                    {"visible_bias_toward_camera_m", visible_bias_toward_camera_m},
                    {"sigma_visible_m", sigma_visible_m},
                    {"shrink_toward_parent", shrink_toward_parent},
                    {"swap_probability_from_behind", swap_probability_from_behind}};
}

SimulatedEstimate SimulateSkeletonEstimate(const SkeletonEstimatorSimulatorOptions& options,
                                           const Skeleton& gt_camera_m,
                                           const core::PinholeIntrinsics& intrinsics,
                                           const core::Image<float>& depth_m,
                                           const Eigen::Vector3d& facing_camera, core::Rng& rng) {
  SimulatedEstimate out;
  for (int j = 0; j < kNumJoints; ++j) {
    const Eigen::Vector3d& x = gt_camera_m[static_cast<size_t>(j)];
    const Eigen::Vector3d ray = x.normalized();  // The camera centre is the origin.
    // 3. Limbs shrink towards their parents (on the GS bone).
    Eigen::Vector3d base = x;
    const int parent = bodymodels::JointParent(j);
    if (parent >= 0)
      base += options.shrink_toward_parent * (gt_camera_m[static_cast<size_t>(parent)] - x);
    // 1. Self-occlusion seen in the rendered depth at the joint's pixel.
    bool occluded = false;
    Eigen::Vector3d surface = Eigen::Vector3d::Zero();
    if (x.z() > 0.0) {
      const Eigen::Vector2d px = intrinsics.Project(x);
      if (intrinsics.InImage(px) && !depth_m.empty()) {
        const int u = static_cast<int>(std::lround(px.x()));
        const int v = static_cast<int>(std::lround(px.y()));
        const float d = depth_m(u, v);
        if (d > 0.0f && d < x.z() - options.occlusion_margin_m) {
          occluded = true;
          surface = intrinsics.Unproject(px, d);
        }
      }
    }
    out.occluded[static_cast<size_t>(j)] = occluded;
    Eigen::Vector3d estimate;
    if (occluded) {
      estimate = surface + options.occluded_push_back_m * ray + (base - x);
      estimate += Noise(rng, options.sigma_occluded_m);
    } else {
      // 2. Visible joints are pulled towards the camera.
      estimate = base - options.visible_bias_toward_camera_m * ray;
      estimate += Noise(rng, options.sigma_visible_m);
    }
    out.estimate_camera_m[static_cast<size_t>(j)] = estimate;
  }
  // 4. Left/right confusion when the camera sees the body from behind. The direction to the
  // camera from the body is -(pelvis position).
  const Eigen::Vector3d to_camera = -gt_camera_m[0].normalized();
  const double cos_view = facing_camera.normalized().dot(to_camera);
  const double p_swap = options.swap_probability_from_behind * std::max(0.0, -cos_view);
  if (rng.Bernoulli(p_swap)) {
    out.left_right_swapped = true;
    for (const auto& [l, r] : LeftRightPairs()) {
      std::swap(out.estimate_camera_m[static_cast<size_t>(l)],
                out.estimate_camera_m[static_cast<size_t>(r)]);
    }
  }
  return out;
}

namespace {

struct CameraOptions {
  int width = 320;
  int height = 240;
  double horizontal_fov_deg = 58.5;
  double min_distance_m = 2.0;
  double max_distance_m = 4.0;
  double min_height_m = 0.8;
  double max_height_m = 1.6;
  double max_yaw_deg = 180.0;  // Camera azimuth around the body, +- from frontal.
};

class SkeletonPairsGenerator final : public KindGenerator {
 public:
  SkeletonPairsGenerator(GeneratorConfig& config, const GeneratorContext& context)
      : seed_(context.seed) {
    camera_.width = config.GetInRange<int>("camera.width", camera_.width, 16, 4096);
    camera_.height = config.GetInRange<int>("camera.height", camera_.height, 16, 4096);
    camera_.horizontal_fov_deg = config.GetInRange<double>("camera.horizontal_fov_deg",
                                                           camera_.horizontal_fov_deg, 10.0, 150.0);
    camera_.min_distance_m =
        config.GetInRange<double>("camera.min_distance_m", camera_.min_distance_m, 0.5, 20.0);
    camera_.max_distance_m = config.GetInRange<double>(
        "camera.max_distance_m", camera_.max_distance_m, camera_.min_distance_m, 20.0);
    camera_.min_height_m =
        config.GetInRange<double>("camera.min_height_m", camera_.min_height_m, 0.1, 3.0);
    camera_.max_height_m = config.GetInRange<double>("camera.max_height_m", camera_.max_height_m,
                                                     camera_.min_height_m, 3.0);
    camera_.max_yaw_deg =
        config.GetInRange<double>("camera.max_yaw_deg", camera_.max_yaw_deg, 0.0, 180.0);

    const std::vector<std::string>& known_clips = bodymodels::MocapClipIds();
    clip_ids_ = config.Get<std::vector<std::string>>("motion.clips", known_clips);
    if (clip_ids_.empty()) throw core::Error::BadInput(config.Where("motion.clips"), "is empty");
    for (const auto& id : clip_ids_) {
      if (std::find(known_clips.begin(), known_clips.end(), id) == known_clips.end()) {
        throw core::Error::BadInput(
            config.Where("motion.clips"),
            core::StrCat("unknown clip '", id, "'; known: ", core::StrJoin(known_clips, ", ")));
      }
    }
    stride_ = config.GetInRange<int>("motion.frame_stride", 4, 1, 1000);
    sequence_frames_ = config.GetInRange<int64_t>("motion.sequence_frames", 30, 1, 1000000);
    // motion.frame_range: only the clip frames f with begin <= f / num_frames < end
    // (bodymodels::InFrameRange), so that a training and a test set of disjoint ranges share no
    // mocap frame. Recorded only when not [0, 1], so datasets made before the key stay
    // byte-identical.
    {
      constexpr std::string_view kKey = "motion.frame_range";
      const auto range = config.node().Get<std::vector<double>>(kKey, {0.0, 1.0});
      if (range.size() != 2 || !(range[0] >= 0.0) || !(range[0] < range[1]) || !(range[1] <= 1.0)) {
        throw core::Error::BadInput(config.Where(kKey),
                                    "must be [begin, end] with 0 <= begin < end <= 1");
      }
      frame_begin_ = range[0];
      frame_end_ = range[1];
      if (range[0] != 0.0 || range[1] != 1.0) config.Record(kKey, core::Json(range));
    }

    const auto& shapes = bodymodels::StandardBodyShapes();
    std::vector<int> all_shapes;
    for (int i = 0; i < static_cast<int>(shapes.size()); ++i) all_shapes.push_back(i);
    shape_ids_ = config.Get<std::vector<int>>("body.shapes", all_shapes);
    if (shape_ids_.empty()) throw core::Error::BadInput(config.Where("body.shapes"), "is empty");
    for (const int id : shape_ids_) {
      if (id < 0 || id >= static_cast<int>(shapes.size())) {
        throw core::Error::BadInput(
            config.Where("body.shapes"),
            core::StrCat("shape ", id, " out of range [0, ", shapes.size() - 1, "]"));
      }
    }

    config.GetChoice("estimator.name", "simulator", {"simulator"});
    auto& sim = simulator_;
    sim.occlusion_margin_m =
        config.GetInRange("estimator.occlusion_margin_m", sim.occlusion_margin_m, 0.0, 1.0);
    sim.occluded_push_back_m =
        config.GetInRange("estimator.occluded_push_back_m", sim.occluded_push_back_m, 0.0, 0.5);
    sim.sigma_occluded_m =
        config.GetInRange("estimator.sigma_occluded_m", sim.sigma_occluded_m, 0.0, 1.0);
    sim.visible_bias_toward_camera_m = config.GetInRange(
        "estimator.visible_bias_toward_camera_m", sim.visible_bias_toward_camera_m, -0.5, 0.5);
    sim.sigma_visible_m =
        config.GetInRange("estimator.sigma_visible_m", sim.sigma_visible_m, 0.0, 1.0);
    sim.shrink_toward_parent =
        config.GetInRange("estimator.shrink_toward_parent", sim.shrink_toward_parent, -0.5, 0.5);
    sim.swap_probability_from_behind = config.GetInRange(
        "estimator.swap_probability_from_behind", sim.swap_probability_from_behind, 0.0, 1.0);
    write_depth_ = config.Get<bool>("output.write_depth", true);

    // Data files last: every key has been checked before the (slower) loading starts.
    base_ = bodymodels::LoadMakeHumanBody();
    for (const int id : shape_ids_) {
      bodies_.emplace(id, bodymodels::ApplyBodyShape(base_, shapes[static_cast<size_t>(id)]));
    }
    for (size_t c = 0; c < clip_ids_.size(); ++c) {
      clips_.push_back(bodymodels::LoadMocapClip(clip_ids_[c], base_.rig));
      const size_t clip_frames = clips_.back().poses.size();
      for (size_t f = 0; f < clip_frames; f += static_cast<size_t>(stride_)) {
        if (bodymodels::InFrameRange(static_cast<int>(f), clip_frames, frame_begin_, frame_end_))
          schedule_.emplace_back(static_cast<int>(c), static_cast<int>(f));
      }
    }
    if (schedule_.empty()) {
      throw core::Error::BadInput(
          config.Where("motion.frame_range"),
          core::StrCat("[", frame_begin_, ", ", frame_end_, "] selects no frame of the clips"));
    }
    intrinsics_ = core::PinholeIntrinsics::FromHorizontalFov(camera_.width, camera_.height,
                                                             camera_.horizontal_fov_deg);
  }

  std::vector<OutputFile> DatasetFiles() const override {
    core::Json joints = core::Json::array(), parents = core::Json::array();
    for (int j = 0; j < kNumJoints; ++j) {
      joints.push_back(std::string(bodymodels::JointName(j)));
      parents.push_back(bodymodels::JointParent(j));
    }
    core::Json info = {
        {"format", "posebench.skeleton_pairs"},
        {"version", kFormatVersion},
        {"joints", joints},
        {"joint_parents", parents},
        {"frames_camera", "OpenCV camera frame (x right, y down, z forward), metres"},
        {"frames_world", "body frame of bodymodels (y up, floor at y = 0), metres"},
        {"image", {{"width", camera_.width}, {"height", camera_.height}}},
        {"estimator", EstimatorJson()},
    };
    return {{"skeleton_pairs.json", info.dump(2) + "\n"}};
  }

  std::vector<OutputFile> GenerateFrame(int64_t frame) const override {
    const int64_t sequence = frame / sequence_frames_;
    const auto schedule_size = static_cast<int64_t>(schedule_.size());
    const auto [clip_index, mocap_frame] = schedule_[static_cast<size_t>(frame % schedule_size)];
    const auto [first_clip, first_frame] =
        schedule_[static_cast<size_t>((sequence * sequence_frames_) % schedule_size)];
    const bodymodels::MotionClip& clip = clips_[static_cast<size_t>(clip_index)];

    // Per sequence: body shape and camera, around the sequence's first pose.
    core::Rng rng =
        core::Rng::ForItem(seed_, core::RngStream::kSceneFrame, static_cast<uint64_t>(sequence));
    const int shape_id = shape_ids_[rng.UniformInt(static_cast<uint32_t>(shape_ids_.size()))];
    const double yaw_rad = rng.Uniform(-camera_.max_yaw_deg, camera_.max_yaw_deg) * kPi / 180.0;
    const double distance_m = rng.Uniform(camera_.min_distance_m, camera_.max_distance_m);
    const double height_m = rng.Uniform(camera_.min_height_m, camera_.max_height_m);
    const bodymodels::BodyModel& body = bodies_.at(shape_id);

    const auto anchor_joints = bodymodels::PoseJoints(
        body.rig, clips_[static_cast<size_t>(first_clip)].poses[static_cast<size_t>(first_frame)]);
    const Eigen::Vector3d up(0.0, 1.0, 0.0);
    const Eigen::Vector3d anchor = anchor_joints[0];
    const Eigen::Vector3d anchor_facing = Facing(anchor_joints);
    const Eigen::Vector3d view_dir =
        Eigen::AngleAxisd(yaw_rad, up) *
        Eigen::Vector3d(anchor_facing.x(), 0.0, anchor_facing.z()).normalized();
    const Eigen::Vector3d camera_position(anchor.x() + distance_m * view_dir.x(), height_m,
                                          anchor.z() + distance_m * view_dir.z());
    core::Camera camera;
    camera.intrinsics = intrinsics_;
    camera.T_world_from_camera = LookAt(camera_position, anchor);

    // The pose of this frame, skinned, rendered.
    const bodymodels::PoseVector& theta = clip.poses[static_cast<size_t>(mocap_frame)];
    const auto joints_world = bodymodels::PoseJoints(body.rig, theta);
    const std::vector<Eigen::Vector3f> vertices =
        bodymodels::PoseVertices(body.rest_mesh.positions, body.rig, theta);
    render::GBuffer gbuffer;
    {
      render::Renderer& renderer = ThreadRenderer();
      renderer.UpdatePositions(0, vertices);
      render::RenderRequest request;
      request.buffers.triangle_id = false;
      renderer.Render(camera, request, gbuffer);
    }

    Skeleton gt_camera, gt_world;
    for (int j = 0; j < kNumJoints; ++j) {
      gt_world[static_cast<size_t>(j)] = joints_world[static_cast<size_t>(j)];
      gt_camera[static_cast<size_t>(j)] =
          camera.CameraFromWorld(joints_world[static_cast<size_t>(j)]);
    }
    const Eigen::Vector3d facing_camera =
        camera.T_world_from_camera.linear().transpose() * Facing(joints_world);
    core::Rng noise_rng = core::Rng::ForItem(seed_, core::RngStream::kEstimatorSimulator,
                                             static_cast<uint64_t>(frame));
    const SimulatedEstimate estimate = SimulateSkeletonEstimate(
        simulator_, gt_camera, intrinsics_, gbuffer.depth_m, facing_camera, noise_rng);
    Skeleton estimate_world;
    for (int j = 0; j < kNumJoints; ++j) {
      estimate_world[static_cast<size_t>(j)] =
          camera.WorldFromCamera(estimate.estimate_camera_m[static_cast<size_t>(j)]);
    }
    const Eigen::Vector3d to_camera = -gt_camera[0].normalized();
    const double view_angle_deg =
        std::acos(std::clamp(facing_camera.normalized().dot(to_camera), -1.0, 1.0)) * 180.0 / kPi;

    core::Json occluded = core::Json::array();
    for (const bool o : estimate.occluded) occluded.push_back(o);
    core::Json pose = core::Json::array();
    for (int i = 0; i < bodymodels::kNumPoseParameters; ++i) pose.push_back(theta[i]);
    core::Json T = core::Json::array();
    const Eigen::Matrix4d M = camera.T_world_from_camera.matrix();
    for (int r = 0; r < 4; ++r) {
      for (int c = 0; c < 4; ++c) T.push_back(M(r, c));
    }
    const Eigen::Matrix3d K = intrinsics_.K();
    core::Json k_json = core::Json::array();
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) k_json.push_back(K(r, c));
    }
    core::Json record = {
        {"frame", frame},
        {"sequence", sequence},
        {"mocap", {{"clip", clip.name}, {"frame", mocap_frame}}},
        {"shape_id", shape_id},
        {"camera",
         {{"width", camera_.width},
          {"height", camera_.height},
          {"K", k_json},
          {"T_world_from_camera", T}}},
        {"view_angle_deg", view_angle_deg},
        {"estimator", "simulator"},
        {"gt_camera_m", SkeletonJson(gt_camera)},
        {"estimate_camera_m", SkeletonJson(estimate.estimate_camera_m)},
        {"gt_world_m", SkeletonJson(gt_world)},
        {"estimate_world_m", SkeletonJson(estimate_world)},
        {"occluded", occluded},
        {"left_right_swapped", estimate.left_right_swapped},
        {"theta", pose},
    };
    const std::string stem = core::StrCat("frames/", FrameName(frame));
    std::vector<OutputFile> files;
    files.push_back({stem + ".json", record.dump(1) + "\n"});
    if (write_depth_) {
      core::Image<uint16_t> depth_mm(camera_.width, camera_.height, 1, 0);
      for (int y = 0; y < camera_.height; ++y) {
        for (int x = 0; x < camera_.width; ++x) {
          const double mm = std::round(static_cast<double>(gbuffer.depth_m(x, y)) * 1000.0);
          depth_mm(x, y) = static_cast<uint16_t>(std::clamp(mm, 0.0, 65535.0));
        }
      }
      files.push_back({stem + "_depth.png", core::EncodePng(depth_mm.view())});
    }
    return files;
  }

 private:
  static std::string FrameName(int64_t frame) {
    char name[32];
    std::snprintf(name, sizeof(name), "%06lld", static_cast<long long>(frame));
    return name;
  }

  // The body's facing direction: (left hip - right hip) x up, in the joints' frame.
  static Eigen::Vector3d Facing(const std::array<Eigen::Vector3d, kNumJoints>& joints) {
    using bodymodels::Index;
    using bodymodels::Joint;
    const Eigen::Vector3d left = joints[Index(Joint::kHipLeft)] - joints[Index(Joint::kHipRight)] +
                                 joints[Index(Joint::kShoulderLeft)] -
                                 joints[Index(Joint::kShoulderRight)];
    Eigen::Vector3d facing = left.cross(Eigen::Vector3d(0.0, 1.0, 0.0));
    if (facing.norm() < 1e-9) return Eigen::Vector3d(0.0, 0.0, 1.0);
    return facing.normalized();
  }

  // OpenCV camera at `eye` looking at `target` with the world's y up.
  static Eigen::Isometry3d LookAt(const Eigen::Vector3d& eye, const Eigen::Vector3d& target) {
    const Eigen::Vector3d forward = (target - eye).normalized();
    const Eigen::Vector3d right = forward.cross(Eigen::Vector3d(0.0, 1.0, 0.0)).normalized();
    const Eigen::Vector3d down = forward.cross(right);
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear().col(0) = right;
    T.linear().col(1) = down;
    T.linear().col(2) = forward;
    T.translation() = eye;
    return T;
  }

  core::Json EstimatorJson() const {
    return {{"name", "simulator"},
            {"version", 1},
            {"description",
             "systematic-error simulator of a depth-based skeleton estimator "
             "(scenes/skeleton_pairs.h): "
             "occlusion seen in the rendered depth, bias toward the camera, limb shrinkage, "
             "left/right swaps seen from behind, Gaussian noise"},
            {"parameters", simulator_.ToJson()}};
  }

  render::Renderer& ThreadRenderer() const {
    const int index = core::ThreadPool::CurrentThreadIndex();
    std::lock_guard<std::mutex> lock(renderers_mutex_);
    auto& renderer = renderers_[index];
    if (renderer == nullptr) {
      renderer = render::CreateRenderer("embree");
      renderer->SetScene(std::span<const core::TriangleMesh>(&base_.rest_mesh, 1));
    }
    return *renderer;
  }

  uint64_t seed_ = 0;
  CameraOptions camera_;
  std::vector<std::string> clip_ids_;
  int stride_ = 4;
  int64_t sequence_frames_ = 30;
  double frame_begin_ = 0.0;
  double frame_end_ = 1.0;
  std::vector<int> shape_ids_;
  SkeletonEstimatorSimulatorOptions simulator_;
  bool write_depth_ = true;

  bodymodels::BodyModel base_;
  std::map<int, bodymodels::BodyModel> bodies_;
  std::vector<bodymodels::MotionClip> clips_;
  std::vector<std::pair<int, int>> schedule_;  // (clip, mocap frame) in sequence order.
  core::PinholeIntrinsics intrinsics_;

  mutable std::mutex renderers_mutex_;
  mutable std::map<int, std::unique_ptr<render::Renderer>> renderers_;
};

}  // namespace

std::unique_ptr<KindGenerator> CreateSkeletonPairsGenerator(GeneratorConfig& config,
                                                            const GeneratorContext& context) {
  return std::make_unique<SkeletonPairsGenerator>(config, context);
}

SkeletonPairsDataset SkeletonPairsDataset::Open(const std::filesystem::path& dir) {
  SkeletonPairsDataset out;
  out.dataset_ = Dataset::Open(dir);
  if (out.dataset_.kind() != "skeleton_pairs") {
    throw core::Error::BadInput(
        (dir / "manifest.json").string(),
        core::StrCat("kind is '", out.dataset_.kind(), "', expected 'skeleton_pairs'"));
  }
  const core::Json info = core::ReadJsonFile(out.dataset_.Path("skeleton_pairs.json"));
  if (!info.contains("estimator") || info.value("version", 0) != kFormatVersion) {
    throw core::Error::BadInput(
        out.dataset_.Path("skeleton_pairs.json").string(),
        core::StrCat("not a version ", kFormatVersion, " skeleton_pairs.json"));
  }
  out.estimator_ = info.at("estimator");
  return out;
}

SkeletonPair SkeletonPairsDataset::Read(int64_t frame) const {
  if (frame < 0 || frame >= frames()) {
    throw core::Error::BadInput(dataset_.dir().string(),
                                core::StrCat("frame ", frame, " out of range [0, ", frames(), ")"));
  }
  char name[48];
  std::snprintf(name, sizeof(name), "frames/%06lld.json", static_cast<long long>(frame));
  const std::filesystem::path path = dataset_.Path(name);
  const std::string where = path.string();
  const core::Json j = core::ReadJsonFile(path);
  try {
    SkeletonPair pair;
    pair.frame = j.at("frame").get<int64_t>();
    pair.sequence = j.at("sequence").get<int64_t>();
    pair.mocap_clip = j.at("mocap").at("clip").get<std::string>();
    pair.mocap_frame = j.at("mocap").at("frame").get<int64_t>();
    pair.shape_id = j.at("shape_id").get<int>();
    const auto& cam = j.at("camera");
    const auto K = cam.at("K").get<std::vector<double>>();
    const auto T = cam.at("T_world_from_camera").get<std::vector<double>>();
    if (K.size() != 9 || T.size() != 16) throw core::Error::BadInput(where, "bad camera");
    pair.camera.intrinsics.width = cam.at("width").get<int>();
    pair.camera.intrinsics.height = cam.at("height").get<int>();
    pair.camera.intrinsics.fx = K[0];
    pair.camera.intrinsics.cx = K[2];
    pair.camera.intrinsics.fy = K[4];
    pair.camera.intrinsics.cy = K[5];
    Eigen::Matrix4d M;
    for (int r = 0; r < 4; ++r) {
      for (int c = 0; c < 4; ++c) M(r, c) = T[static_cast<size_t>(4 * r + c)];
    }
    pair.camera.T_world_from_camera.matrix() = M;
    pair.gt_camera_m = SkeletonFromJson(j.at("gt_camera_m"), where + ": gt_camera_m");
    pair.estimate_camera_m =
        SkeletonFromJson(j.at("estimate_camera_m"), where + ": estimate_camera_m");
    pair.gt_world_m = SkeletonFromJson(j.at("gt_world_m"), where + ": gt_world_m");
    pair.estimate_world_m =
        SkeletonFromJson(j.at("estimate_world_m"), where + ": estimate_world_m");
    const auto occluded = j.at("occluded").get<std::vector<bool>>();
    if (occluded.size() != kNumJoints)
      throw core::Error::BadInput(where, "occluded: 20 entries expected");
    for (int i = 0; i < kNumJoints; ++i)
      pair.occluded[static_cast<size_t>(i)] = occluded[static_cast<size_t>(i)];
    pair.left_right_swapped = j.at("left_right_swapped").get<bool>();
    pair.view_angle_deg = j.at("view_angle_deg").get<double>();
    return pair;
  } catch (const core::Json::exception& e) {
    throw core::Error::BadInput(where, e.what());
  }
}

}  // namespace posebench::scenes
