#include "bodymodels/spheres.h"

#include <algorithm>
#include <cmath>

namespace posebench::bodymodels {

std::vector<IntersectionSphere> LegIntersectionSpheres(const core::TriangleMesh& mesh,
                                                       const Rig& rig,
                                                       const SphereOptions& options) {
  std::vector<IntersectionSphere> spheres;
  const Joint legs[2][3] = {{Joint::kHipLeft, Joint::kKneeLeft, Joint::kAnkleLeft},
                            {Joint::kHipRight, Joint::kKneeRight, Joint::kAnkleRight}};
  for (int leg = 0; leg < 2; ++leg) {
    const Eigen::Vector3d hip =
        rig.joints_m[static_cast<size_t>(Index(legs[leg][0]))].cast<double>();
    const Eigen::Vector3d knee =
        rig.joints_m[static_cast<size_t>(Index(legs[leg][1]))].cast<double>();
    const Eigen::Vector3d ankle =
        rig.joints_m[static_cast<size_t>(Index(legs[leg][2]))].cast<double>();
    const double thigh = (knee - hip).norm(), shin = (ankle - knee).norm();
    for (int i = 0; i < kSpheresPerLeg; ++i) {
      // Equal arc-length steps along hip -> knee -> ankle.
      const double s = (thigh + shin) * i / (kSpheresPerLeg - 1);
      IntersectionSphere sphere;
      Eigen::Vector3d c;
      if (s < thigh) {
        c = hip + (knee - hip) * (s / thigh);
        sphere.limb = Index(legs[leg][0]);
      } else {
        c = knee + (ankle - knee) * std::min(1.0, (s - thigh) / shin);
        sphere.limb = Index(legs[leg][1]);
      }
      double nearest = 1e300;
      for (const auto& p : mesh.positions)
        nearest = std::min(nearest, (p.cast<double>() - c).norm());
      sphere.center_m = c.cast<float>();
      sphere.radius_m = static_cast<float>(options.radius_fraction * nearest);
      sphere.leg = leg;
      spheres.push_back(sphere);
    }
  }
  return spheres;
}

}  // namespace posebench::bodymodels
