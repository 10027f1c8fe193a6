#include "metrics/correspondence_metrics.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/error.h"
#include "core/strings.h"

namespace posebench::metrics {
namespace {

// Per frame, the errors sorted ascending, so that counts at thresholds are binary searches.
std::vector<std::vector<float>> Sorted(std::span<const std::vector<float>> per_frame) {
  std::vector<std::vector<float>> sorted(per_frame.begin(), per_frame.end());
  for (auto& errors : sorted) {
    for (float& e : errors)
      if (std::isnan(e)) e = std::numeric_limits<float>::infinity();
    std::sort(errors.begin(), errors.end());
  }
  return sorted;
}

int64_t CountAtOrBelow(const std::vector<float>& sorted, double threshold_m) {
  return std::upper_bound(sorted.begin(), sorted.end(), threshold_m,
                          [](double t, float e) { return t < static_cast<double>(e); }) -
         sorted.begin();
}

double PooledFraction(const std::vector<std::vector<float>>& sorted,
                      std::span<const int64_t> frames, double threshold_m) {
  int64_t hits = 0, total = 0;
  for (int64_t f : frames) {
    const auto& errors = sorted[static_cast<size_t>(f)];
    hits += CountAtOrBelow(errors, threshold_m);
    total += static_cast<int64_t>(errors.size());
  }
  return total > 0 ? static_cast<double>(hits) / static_cast<double>(total) : 0.0;
}

}  // namespace

std::vector<float> CorrespondenceErrors(std::span<const uint32_t> truth_points,
                                        std::span<const uint32_t> predicted_points,
                                        const GeodesicTable& table, std::string_view where) {
  if (truth_points.size() != predicted_points.size())
    throw core::Error::BadInput(where, core::StrCat(predicted_points.size(), " pixels predicted, ",
                                                    truth_points.size(), " in the ground truth"));
  std::vector<float> errors(truth_points.size());
  const auto n = static_cast<uint64_t>(table.num_points);
  for (size_t i = 0; i < truth_points.size(); ++i) {
    const uint32_t t = truth_points[i];
    const uint32_t p = predicted_points[i];
    if (t >= n)
      throw core::Error::BadInput("ground truth",
                                  core::StrCat("discretisation point ", t, " outside 0..", n - 1));
    if (p == kNoCorrespondencePoint) {
      errors[i] = std::numeric_limits<float>::infinity();
      continue;
    }
    if (p >= n)
      throw core::Error::BadInput(where,
                                  core::StrCat("discretisation point ", p, " outside 0..", n - 1));
    errors[i] = table.Distance_m(p, t);
  }
  return errors;
}

std::vector<double> CorrespondenceCurve(std::span<const std::vector<float>> per_frame,
                                        std::span<const double> thresholds_m) {
  const auto sorted = Sorted(per_frame);
  std::vector<int64_t> all(sorted.size());
  for (size_t f = 0; f < all.size(); ++f) all[f] = static_cast<int64_t>(f);
  std::vector<double> curve;
  for (double t : thresholds_m) curve.push_back(PooledFraction(sorted, all, t));
  return curve;
}

Estimate CorrespondenceAccuracy(std::span<const std::vector<float>> per_frame, double threshold_m,
                                const BootstrapOptions& bootstrap) {
  const auto sorted = Sorted(per_frame);
  return Bootstrap(
      static_cast<int64_t>(sorted.size()),
      [&](std::span<const int64_t> frames) { return PooledFraction(sorted, frames, threshold_m); },
      bootstrap);
}

Estimate CorrespondenceCurveMean(std::span<const std::vector<float>> per_frame,
                                 std::span<const double> thresholds_m,
                                 const BootstrapOptions& bootstrap) {
  if (thresholds_m.empty()) throw core::Error::Internal("CorrespondenceCurveMean: no thresholds");
  const auto sorted = Sorted(per_frame);
  return Bootstrap(
      static_cast<int64_t>(sorted.size()),
      [&](std::span<const int64_t> frames) {
        double sum = 0.0;
        for (double t : thresholds_m) sum += PooledFraction(sorted, frames, t);
        return sum / static_cast<double>(thresholds_m.size());
      },
      bootstrap);
}

Estimate MeanCorrespondenceError(std::span<const std::vector<float>> per_frame,
                                 const BootstrapOptions& bootstrap) {
  // Per frame the sum and count of finite errors (summed in pixel order: deterministic).
  std::vector<double> sums(per_frame.size(), 0.0);
  std::vector<int64_t> counts(per_frame.size(), 0);
  for (size_t f = 0; f < per_frame.size(); ++f) {
    for (float e : per_frame[f]) {
      if (!std::isfinite(e)) continue;
      sums[f] += static_cast<double>(e);
      ++counts[f];
    }
  }
  return Bootstrap(
      static_cast<int64_t>(per_frame.size()),
      [&](std::span<const int64_t> frames) {
        double sum = 0.0;
        int64_t count = 0;
        for (int64_t f : frames) {
          sum += sums[static_cast<size_t>(f)];
          count += counts[static_cast<size_t>(f)];
        }
        return count > 0 ? sum / static_cast<double>(count)
                         : std::numeric_limits<double>::quiet_NaN();
      },
      bootstrap);
}

}  // namespace posebench::metrics
