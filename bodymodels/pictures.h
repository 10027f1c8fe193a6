// The pictures of docs/bodymodels.md, drawn with the module's own preview rasteriser (bodymodels
// does not depend on render/). `posebench body pictures --out DIR` regenerates them.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace posebench::bodymodels {

// Writes shapes.png, parts_front_back.png, weights.png, poses.png, geodesic.png, spheres.png and
// capsule.png into `folder` (created if needed); returns the files written.
std::vector<std::filesystem::path> WriteBodyPictures(const std::filesystem::path& folder);

}  // namespace posebench::bodymodels
