// Train/test pose leakage: how close each test pose comes to the nearest training pose. A benchmark
// whose test poses repeat its training poses rewards memorising them; the suites and `posebench
// eval` report this distribution per run (docs/benchmarks.md, "Protocol").
#pragma once

#include <cstdint>
#include <span>
#include <vector>

namespace posebench::metrics {

// Poses are flat arrays: frame after frame, joint after joint, x y z in metres (frames x joints x 3
// values), all in one frame convention (the suites use the world frame, docs/benchmarks.md).
struct PoseDistanceOptions {
  int num_joints = 20;
  int root_joint = 0;  // HipCenter in bodymodels' joint order.
};

// For each test pose, min over training poses of the mean joint distance after root alignment:
// d(a, b) = (1/J) sum_j |(a_j - a_root) - (b_j - b_root)|. Only the root translation is aligned,
// not the rotation, so the same body configuration facing another way counts as a different pose.
// Brute force over all pairs (threads; a pair is abandoned once its partial sum exceeds the best).
// No training pose: +inf for every test pose.
std::vector<double> NearestPoseDistances(std::span<const double> train,
                                         std::span<const double> test,
                                         const PoseDistanceOptions& options = {});

struct LeakageSummary {
  int64_t train_poses = 0;
  int64_t test_poses = 0;
  // Percentiles of the nearest-training-pose distances (linear interpolation between order
  // statistics); NaN without test poses.
  double p5_m = 0.0, p50_m = 0.0, p95_m = 0.0;
  double min_m = 0.0, mean_m = 0.0;
  double within_m = 0.01;        // The flag's threshold.
  double fraction_within = 0.0;  // Test poses whose nearest training pose is <= within_m.
  bool flagged = false;          // Any test pose within within_m of a training pose.
};

LeakageSummary SummariseLeakage(std::span<const double> nearest_m, int64_t train_poses,
                                double within_m = 0.01);

// The q-quantile (q in [0, 1]) with linear interpolation between order statistics (Hyndman and
// Fan's type 7, numpy's default); NaN for an empty input.
double Quantile(std::vector<double> values, double q);

}  // namespace posebench::metrics
