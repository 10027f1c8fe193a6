#include "render/visualize.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace posebench::render {
namespace {

// Turbo (Mikhailov 2019), polynomial approximation of the published table; t in [0, 1].
void Turbo(double t, uint8_t* rgb) {
  const double r =
      0.13572138 +
      t * (4.61539260 +
           t * (-42.66032258 + t * (132.13108234 + t * (-152.94239396 + t * 59.28637943))));
  const double g =
      0.09140261 +
      t * (2.19418839 + t * (4.84296658 + t * (-14.18503333 + t * (4.27729857 + t * 2.82956604))));
  const double b =
      0.10667330 +
      t * (12.64194608 +
           t * (-60.58204836 + t * (110.36276771 + t * (-89.90310912 + t * 27.34824973))));
  rgb[0] = static_cast<uint8_t>(std::lround(255.0 * std::clamp(r, 0.0, 1.0)));
  rgb[1] = static_cast<uint8_t>(std::lround(255.0 * std::clamp(g, 0.0, 1.0)));
  rgb[2] = static_cast<uint8_t>(std::lround(255.0 * std::clamp(b, 0.0, 1.0)));
}

}  // namespace

core::Image<uint8_t> ColourizeDepth(core::ImageView<const float> depth_m, double near_m,
                                    double far_m) {
  if (near_m >= far_m) {
    near_m = std::numeric_limits<double>::infinity();
    far_m = 0;
    for (int y = 0; y < depth_m.height(); ++y) {
      for (int x = 0; x < depth_m.width(); ++x) {
        const float z = depth_m(x, y);
        if (z > 0) {
          near_m = std::min<double>(near_m, z);
          far_m = std::max<double>(far_m, z);
        }
      }
    }
    if (!(far_m > near_m)) far_m = near_m + 1.0;
  }
  core::Image<uint8_t> rgb(depth_m.width(), depth_m.height(), 3);
  for (int y = 0; y < depth_m.height(); ++y) {
    for (int x = 0; x < depth_m.width(); ++x) {
      const float z = depth_m(x, y);
      // Near is red (t = 1), far is blue (t = 0.1; Turbo's first tenth fades to black, which
      // would read as "no depth").
      const double s = std::clamp((z - near_m) / (far_m - near_m), 0.0, 1.0);
      if (z > 0) Turbo(1.0 - 0.9 * s, &rgb(x, y));
    }
  }
  return rgb;
}

}  // namespace posebench::render
