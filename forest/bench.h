// The forest benchmark behind `posebench bench forest`: training speed and accuracy against
// OpenCV's cv::ml::RTrees on the same dense task measured in the same run, depth-feature
// throughput, MSIG versus Shannon cost, and whole-image inference. Its depth images are procedural
// (a ray-cast figure of ten capsules), not made by the renderer (render/), and the JSON says so.
#pragma once

#include <cstdint>
#include <string>

#include "core/json.h"

namespace posebench::forest {

struct BenchOptions {
  int64_t dense_train_samples = 150000;
  int64_t dense_test_samples = 50000;
  int dense_features = 64;
  int dense_classes = 10;
  int dense_trees = 10;
  int dense_depth = 20;
  int dense_candidates = 8;
  int dense_thresholds = 128;
  int dense_min_samples_split = 10;
  bool run_opencv = true;
  bool run_sklearn = true;  // scikit-learn, when Debian's python3 has it (sklearn_reference.h).
  // Parts to run (all by default); smaller runs for profiling and quick comparisons.
  bool run_dense = true;
  bool run_dense_one_thread = true;  // The dense training again on one thread (vs OpenCV's one).
  bool run_shannon = true;           // Depth-feature training with Shannon (PARTS).
  bool run_msig = true;              // The same with MSIG.
  bool run_inference = true;
  int depth_images = 60;  // Procedural 320 x 240 depth images for training.
  int depth_pixels_per_image = 2000;
  int depth_candidates = 100;
  int depth_thresholds = 32;
  int depth_depth = 20;
  int msig_points = 500;  // V' for the MSIG comparison.
  int parts = 31;         // Shannon (PARTS) classes on the same data.
  int inference_trees = 3;
  int inference_frames = 20;
  uint64_t seed = 1;
  std::string save_model;  // When set, the inference forest is saved there (model_file.h).
};

// Runs every part and returns one JSON object (see docs/forest.md for the fields).
core::Json RunForestBenchmark(const BenchOptions& options);

}  // namespace posebench::forest
