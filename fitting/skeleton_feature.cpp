#include "fitting/skeleton_feature.h"

namespace posebench::fitting {

Eigen::Vector3d BoneDirection(const Eigen::Vector3d& from, const Eigen::Vector3d& to) {
  const Eigen::Vector3d d = to - from;
  const double length = d.norm();
  return length > 0.0 ? Eigen::Vector3d(d / length) : Eigen::Vector3d::UnitY();
}

BoneDirections SkeletonFeature(const JointPositions& s) {
  BoneDirections h;
  for (int b = 0; b < kNumBones; ++b) {
    const int j = BoneChild(b);
    h.row(b) = BoneDirection(s.row(bodymodels::JointParent(j)).transpose(), s.row(j).transpose())
                   .transpose();
  }
  return h;
}

double SkeletonScale(const JointPositions& s) {
  double scale = 0.0;
  for (int b = 0; b < kNumBones; ++b) {
    const int j = BoneChild(b);
    scale += (s.row(j) - s.row(bodymodels::JointParent(j))).norm();
  }
  return scale;
}

double CosineSimilarity(const BoneDirections& a, const BoneDirections& b) {
  return a.cwiseProduct(b).sum() / kNumBones;
}

}  // namespace posebench::fitting
