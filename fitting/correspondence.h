// A dense correspondence between an observed 3-D point and a vertex of the body model (the MSIG
// paper's pair (x_i, u_i) of Eq. 17), as a correspondence forest predicts one per foreground pixel.
#pragma once

#include <cstdint>
#include <limits>

#include <Eigen/Core>

namespace posebench::fitting {

struct Correspondence {
  Eigen::Vector3d point_m;  // Observed point, camera frame (the camera looks along +z), metres.
  uint32_t vertex = 0;      // Rest-mesh vertex index of the body being fitted.
  double weight = 1.0;      // Confidence; multiplies the depth weight z² of Eq. 17. <= 0: unused.
};

// Whether the fitter uses a correspondence: a finite point in front of the camera (z > 0) with a
// finite positive weight. The vertex index is checked separately (an error, not a skip).
inline bool IsUsable(const Correspondence& c) {
  return c.point_m.allFinite() && c.point_m.z() > 0.0 && c.weight > 0.0 &&
         c.weight < std::numeric_limits<double>::infinity();
}

}  // namespace posebench::fitting
