// The object_rgbd dataset kind (Hough-forest paper, Sec. III): tabletop scenes of 3-8 zoo objects
// (scenes/object_zoo.h) resting on a textured table without interpenetration, with unannotated
// distractors, random lighting and colours, seen by an RGB-D camera on a hemisphere, written in
// the BOP layout (scenes/bop_writer.h) so that bop_toolkit and scenes/bop_dataset.h read it.
//
// One dataset frame is one BOP scene: frame k writes DIR/<split>/<k:06d>/ with images_per_scene
// camera views of one table arrangement and the scene's three JSON files, so every file has one
// writer and frames stay independent (sharding, resume). camera.json and models/ are dataset
// files. docs/datasets.md ("object_rgbd") documents every file and config key.
#pragma once

#include <memory>

#include "scenes/generators.h"

namespace posebench::scenes {

// Reads the object_rgbd keys of `config` (recording each), loads the zoo objects and returns the
// generator; bad keys, names or missing mesh files throw bad-input Errors naming them.
std::unique_ptr<KindGenerator> CreateObjectRgbdGenerator(GeneratorConfig& config,
                                                         const GeneratorContext& context);

}  // namespace posebench::scenes
