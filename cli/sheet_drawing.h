// Drawing on the 8-bit RGB contact sheets of the picture commands (skeleton-pictures,
// stereo-pictures): thick segments, discs, skeletons, images and labels in a built-in 5x7 pixel
// font, so that a sheet needs no font files. Everything clips at the image border.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <string_view>

#include <Eigen/Core>

#include "core/image.h"

namespace posebench::cli {

using Rgb = std::array<uint8_t, 3>;

// The segment a-b (pixel centres), `radius` pixels either side of it (0: one pixel wide).
void DrawSegment(core::Image<uint8_t>& rgb, const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                 const Rgb& colour, int radius = 0);

// Every pixel within `radius` of `centre`.
void FillDisc(core::Image<uint8_t>& rgb, const Eigen::Vector2d& centre, double radius,
              const Rgb& colour);

// `text` with its top-left corner at (x, y), each font pixel `scale` x `scale` image pixels.
// Letters are drawn as capitals; characters outside the font (A-Z, 0-9, space and . , : - _ = ( )
// / + < > % #) as a box.
void DrawText(core::Image<uint8_t>& rgb, int x, int y, std::string_view text, const Rgb& colour,
              int scale = 2);
// The width in pixels DrawText gives `text` at `scale`; its height is 7 * scale.
int TextWidth(std::string_view text, int scale = 2);

// Copies `image` (1 channel: grey, or 3: RGB) into `rgb` with its top-left corner at (x, y),
// each value times `gain` (below 1 dims it, e.g. under drawings).
void Blit(core::Image<uint8_t>& rgb, int x, int y, core::ImageView<const uint8_t> image,
          double gain = 1.0);

// The 20-joint skeleton (bodymodels/skeleton.h) at image positions `joints_px`: each bone from a
// joint to its parent `radius` pixels either side, each joint a disc of `joint_radius`. Joints
// that are not finite are left out with their bones.
void DrawSkeleton2d(core::Image<uint8_t>& rgb, std::span<const Eigen::Vector2d> joints_px,
                    const Rgb& colour, int radius = 1, double joint_radius = 2.0);

}  // namespace posebench::cli
