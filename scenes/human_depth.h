// Dataset kind human_depth (MSIG, Shotton et al. 2011): random bodies (shape, mocap pose) seen by a
// depth sensor from a random viewpoint, with per-pixel part labels, MSIG correspondences (the
// canonical Vitruvian embedding, nearest vertex and discretisation point), the foreground mask and
// the 20 joints. Config keys and files: docs/datasets.md, section human_depth.
#pragma once

#include <memory>

#include "scenes/generators.h"

namespace posebench::scenes {

std::unique_ptr<KindGenerator> CreateHumanDepthGenerator(GeneratorConfig& config,
                                                         const GeneratorContext& context);

}  // namespace posebench::scenes
