// Depth maps as pictures for people: an 8-bit RGB image with Google's Turbo colour map (near =
// red, far = blue), black where there is no depth. For previews and documentation only; datasets
// store metric depth (EXR, uint16 PNG).
#pragma once

#include "core/image.h"

namespace posebench::render {

// Maps depth in [near_m, far_m] onto Turbo; values outside are clamped, 0 stays black. With
// near_m >= far_m the range is taken from the valid pixels.
core::Image<uint8_t> ColourizeDepth(core::ImageView<const float> depth_m, double near_m = 0,
                                    double far_m = 0);

}  // namespace posebench::render
