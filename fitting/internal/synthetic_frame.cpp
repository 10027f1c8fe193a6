#include "fitting/internal/synthetic_frame.h"

#include <numbers>

#include <Eigen/Geometry>

#include "bodymodels/capsule_body.h"
#include "bodymodels/procedural_poses.h"
#include "core/rng.h"
#include "fitting/internal/pose_energy.h"

namespace posebench::fitting::internal {
namespace {

bodymodels::ProceduralPoseOptions ProceduralOptions(const FitBody& body, int num_poses) {
  bodymodels::ProceduralPoseOptions options;
  options.num_poses = num_poses;
  options.leg_spheres = body.spheres();
  return options;
}

}  // namespace

SyntheticFrame MakeSyntheticFrame(const FitBody& body, int64_t item, int num_correspondences,
                                  double outlier_fraction, uint64_t seed, double distance_m) {
  const bodymodels::BodyModel& model = body.body();
  SyntheticFrame frame;
  frame.theta = bodymodels::SampleProceduralPose(model.rig, bodymodels::AnatomicalJointLimits(),
                                                 ProceduralOptions(body, 1), item);
  // Body frame (y up, facing +z) to camera frame (y down, looking along +z): half a turn about x.
  bodymodels::SetGlobalRotation(frame.theta, Eigen::Quaterniond(Eigen::AngleAxisd(
                                                 std::numbers::pi, Eigen::Vector3d::UnitX())));
  frame.theta.segment<3>(bodymodels::kTranslationParameter) = Eigen::Vector3d(0.0, 0.9, distance_m);
  frame.joints_m = bodymodels::PoseJoints(model.rig, frame.theta);

  bodymodels::LimbTransforms<double> limbs;
  bodymodels::ForwardKinematics<double>(model.rig.joints_m, frame.theta.data(), &limbs, nullptr);
  std::vector<uint32_t> facing;
  for (size_t v = 0; v < model.rest_mesh.num_vertices(); ++v) {
    const bodymodels::VertexWeights& vw = model.rig.weights[v];
    const Eigen::Vector3d x = bodymodels::SkinVertex(limbs, model.rest_mesh.positions[v], vw);
    const Eigen::Vector3d m = BlendNormal(limbs, body.rest_normals()[v], vw);
    if (m.normalized().dot(x.normalized()) < -0.1) {
      facing.push_back(static_cast<uint32_t>(v));
      frame.depth_points_m.push_back(x);
    }
  }
  const size_t n = std::min(facing.size(), static_cast<size_t>(num_correspondences));
  core::Rng rng = core::Rng::ForItem(seed, core::RngStream::kTest, static_cast<uint64_t>(item));
  for (size_t k = 0; k < n; ++k) {
    const size_t i = k * facing.size() / n;
    Correspondence c{frame.depth_points_m[i], facing[i], 1.0};
    if (rng.Bernoulli(outlier_fraction))
      c.vertex = rng.UniformInt(static_cast<uint32_t>(model.rest_mesh.num_vertices()));
    frame.correspondences.push_back(c);
  }
  return frame;
}

const FitBody& TestCapsuleBody() {
  static const bodymodels::BodyModel model = bodymodels::MakeCapsuleBody();
  static const FitBody body(model);
  return body;
}

GaussianPosePrior ProceduralPosePrior(const FitBody& body, int num_poses) {
  const auto samples = bodymodels::SampleProceduralPoses(
      body.body().rig, bodymodels::AnatomicalJointLimits(), ProceduralOptions(body, num_poses));
  std::vector<bodymodels::PoseVector> poses;
  for (const auto& s : samples) poses.push_back(s.theta);
  return GaussianPosePrior::Learn(std::span<const bodymodels::PoseVector>(poses));
}

}  // namespace posebench::fitting::internal
