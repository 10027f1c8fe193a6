// Scores of dense body-surface correspondences (MSIG paper §5.1.3 and Fig. 8): the correspondence
// error of a foreground pixel is the geodesic distance on the canonical body between the predicted
// and the true model location. The body surface is represented by a discretisation of V' points
// (bodymodels/geodesics.h: farthest-point sampling, alpha maps every vertex to its nearest point),
// and distances between points come from a V' x V' table of geodesic distances, so errors are
// resolved to the discretisation's covering radius (about 2 cm at 3,000 points on the MakeHuman
// body). Distances are metres.
#pragma once

#include <cstdint>
#include <span>
#include <string_view>
#include <vector>

#include "metrics/statistics.h"

namespace posebench::metrics {

inline constexpr uint32_t kNoCorrespondencePoint = 0xFFFFFFFFu;

// Geodesic distances between the V' discretisation points, row-major, metres (float: the table of
// 3,000 points is 36 MB). Symmetric with a zero diagonal; +inf between disconnected components.
struct GeodesicTable {
  int64_t num_points = 0;
  std::vector<float> distances_m;  // num_points * num_points.

  float Distance_m(uint32_t a, uint32_t b) const {
    return distances_m[static_cast<size_t>(a) * static_cast<size_t>(num_points) + b];
  }
};

// Per pixel the geodesic error D(predicted, truth) in metres; +inf where the prediction is
// kNoCorrespondencePoint (not predicted). Throws a bad-input Error (naming `where`) for a point
// index outside the table or mismatched lengths; truth must not be kNoCorrespondencePoint.
std::vector<float> CorrespondenceErrors(std::span<const uint32_t> truth_points,
                                        std::span<const uint32_t> predicted_points,
                                        const GeodesicTable& table,
                                        std::string_view where = "predictions");

// The correspondence error curve (MSIG Fig. 8): for each threshold d, the fraction of all
// foreground pixels (pooled over frames) whose error is <= d. per_frame[f] holds the errors of
// frame f's foreground pixels.
std::vector<double> CorrespondenceCurve(std::span<const std::vector<float>> per_frame,
                                        std::span<const double> thresholds_m);

// The pooled fraction of pixels with error <= threshold_m, bootstrapped over frames (a resample
// pools the pixels of the frames it draws).
Estimate CorrespondenceAccuracy(std::span<const std::vector<float>> per_frame, double threshold_m,
                                const BootstrapOptions& bootstrap = {});

// The mean of the curve over the thresholds (the normalised area under it: 1 when every pixel is
// exact, 0 when none is within the largest threshold), bootstrapped over frames.
Estimate CorrespondenceCurveMean(std::span<const std::vector<float>> per_frame,
                                 std::span<const double> thresholds_m,
                                 const BootstrapOptions& bootstrap = {});

// Mean geodesic error in metres over the pixels that have a prediction (finite error), pooled
// over frames and bootstrapped over frames; NaN when no pixel has one. Unpredicted pixels are
// counted by the curve, not here.
Estimate MeanCorrespondenceError(std::span<const std::vector<float>> per_frame,
                                 const BootstrapOptions& bootstrap = {});

}  // namespace posebench::metrics
