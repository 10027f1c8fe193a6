#include "bodymodels/shapes.h"

#include <algorithm>

#include "core/error.h"

namespace posebench::bodymodels {
namespace {

enum class Segment { kLeg, kArm, kTorso, kHead };

Segment SegmentOf(int joint) {
  switch (static_cast<Joint>(joint)) {
    case Joint::kHipLeft:
    case Joint::kKneeLeft:
    case Joint::kAnkleLeft:
    case Joint::kFootLeft:
    case Joint::kHipRight:
    case Joint::kKneeRight:
    case Joint::kAnkleRight:
    case Joint::kFootRight:
      return Segment::kLeg;
    case Joint::kShoulderLeft:
    case Joint::kElbowLeft:
    case Joint::kWristLeft:
    case Joint::kHandLeft:
    case Joint::kShoulderRight:
    case Joint::kElbowRight:
    case Joint::kWristRight:
    case Joint::kHandRight:
      return Segment::kArm;
    case Joint::kShoulderCenter:
    case Joint::kHead:
      return Segment::kHead;
    default:
      return Segment::kTorso;
  }
}

double LengthScale(const BodyShape& shape, Segment segment) {
  switch (segment) {
    case Segment::kLeg:
      return shape.leg_scale;
    case Segment::kArm:
      return shape.arm_scale;
    case Segment::kHead:
      return shape.head_scale;
    default:
      return shape.torso_scale;
  }
}

}  // namespace

const std::vector<BodyShape>& StandardBodyShapes() {
  static const std::vector<BodyShape> shapes = [] {
    std::vector<BodyShape> out;
    constexpr int kCount = 15;
    const double girths[3] = {0.92, 1.0, 1.12};
    for (int k = 0; k < kCount; ++k) {
      const double t = static_cast<double>(k) / (kCount - 1);  // 0: child, 1: tall adult.
      BodyShape s;
      s.name = core::StrCat("shape", k < 10 ? "0" : "", k);
      s.height_m = 1.0 + t;
      // A child's head is relatively larger and its legs relatively shorter (proportions relative
      // to the adult base body); they approach adult proportions by t ~ 0.6.
      const double child = std::max(0.0, 1.0 - t / 0.6);
      s.head_scale = 1.0 + 0.35 * child;
      s.leg_scale = 1.0 - 0.12 * child + 0.03 * t;
      s.arm_scale = 1.0 - 0.06 * child + 0.02 * t;
      s.torso_scale = 1.0;
      s.girth = girths[k % 3] * (1.0 - 0.05 * child);
      out.push_back(s);
    }
    return out;
  }();
  return shapes;
}

BodyModel ApplyBodyShape(const BodyModel& base, const BodyShape& shape) {
  const Rig& rig = base.rig;
  std::array<double, kNumJoints> scale;  // Length factor of the bone ending at joint j.
  std::array<Eigen::Vector3d, kNumJoints> joints, tips, axis;
  std::array<double, kNumJoints> limb_scale;  // Length factor of limb l's own bone.
  for (int j = 0; j < kNumJoints; ++j)
    scale[static_cast<size_t>(j)] = LengthScale(shape, SegmentOf(j));
  for (int j = 0; j < kNumJoints; ++j) {
    const auto sj = static_cast<size_t>(j);
    const int p = JointParent(j);
    const Eigen::Vector3d rest = rig.joints_m[sj].cast<double>();
    joints[sj] =
        p < 0 ? rest
              : Eigen::Vector3d(joints[static_cast<size_t>(p)] +
                                scale[sj] *
                                    (rest - rig.joints_m[static_cast<size_t>(p)].cast<double>()));
  }
  for (int l = 0; l < kNumJoints; ++l) {
    const auto sl = static_cast<size_t>(l);
    // The limb's own bone: to its tip for a leaf, to its first child otherwise (the spine for the
    // root, the neck for ShoulderCenter).
    Eigen::Vector3d end = rig.tips_m[sl].cast<double>();
    limb_scale[sl] = scale[sl];
    for (int c = 0; c < kNumJoints; ++c) {
      if (JointParent(c) == l) {
        end = rig.joints_m[static_cast<size_t>(c)].cast<double>();
        limb_scale[sl] = scale[static_cast<size_t>(c)];
        break;
      }
    }
    const Eigen::Vector3d d = end - rig.joints_m[sl].cast<double>();
    axis[sl] = d.norm() > 1e-9 ? Eigen::Vector3d(d.normalized()) : Eigen::Vector3d::UnitY();
    tips[sl] = joints[sl] +
               limb_scale[sl] * (rig.tips_m[sl].cast<double>() - rig.joints_m[sl].cast<double>());
  }
  std::array<Eigen::Matrix3d, kNumJoints> a;
  for (int l = 0; l < kNumJoints; ++l) {
    const auto sl = static_cast<size_t>(l);
    a[sl] = shape.girth * Eigen::Matrix3d::Identity() +
            (limb_scale[sl] - shape.girth) * axis[sl] * axis[sl].transpose();
  }
  BodyModel out;
  out.name = core::StrCat(base.name, "/", shape.name);
  out.rest_mesh = base.rest_mesh;
  for (size_t v = 0; v < out.rest_mesh.num_vertices(); ++v) {
    const Eigen::Vector3d p = base.rest_mesh.positions[v].cast<double>();
    Eigen::Vector3d q = Eigen::Vector3d::Zero();
    const VertexWeights& w = rig.weights[v];
    for (int k = 0; k < kMaxInfluences; ++k) {
      const int l = w.joints[static_cast<size_t>(k)];
      if (l < 0) continue;
      const auto sl = static_cast<size_t>(l);
      q += static_cast<double>(w.weights[static_cast<size_t>(k)]) *
           (joints[sl] + a[sl] * (p - rig.joints_m[sl].cast<double>()));
    }
    out.rest_mesh.positions[v] = q.cast<float>();
  }
  // Exact height: scale about the lowest point, then stand on y = 0.
  const Eigen::AlignedBox3f box = out.rest_mesh.Bounds();
  const double factor = shape.height_m / static_cast<double>(box.sizes().y());
  const Eigen::Vector3d origin(0.0, box.min().y(), 0.0);
  auto fit = [&](const Eigen::Vector3d& p) {
    return Eigen::Vector3f(((p - origin) * factor).cast<float>());
  };
  for (auto& p : out.rest_mesh.positions) p = fit(p.cast<double>());
  out.rig.weights = rig.weights;
  for (int j = 0; j < kNumJoints; ++j) {
    out.rig.joints_m[static_cast<size_t>(j)] = fit(joints[static_cast<size_t>(j)]);
    out.rig.tips_m[static_cast<size_t>(j)] = fit(tips[static_cast<size_t>(j)]);
  }
  return out;
}

}  // namespace posebench::bodymodels
