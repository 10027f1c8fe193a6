// Summaries shared by every metric: a value with its bootstrap 95% confidence interval, curves of
// the fraction of values at or below thresholds, and medians. Bootstrap resamples are drawn from
// core::Rng streams keyed by (seed, resample index), so intervals are identical for any thread
// count.
#pragma once

#include <cstdint>
#include <functional>
#include <span>
#include <vector>

namespace posebench::metrics {

// A metric's value and its confidence interval (both bounds equal the value when not bootstrapped).
struct Estimate {
  double value = 0.0;
  double ci_low = 0.0;
  double ci_high = 0.0;
};

struct BootstrapOptions {
  int num_resamples = 1000;
  double confidence = 0.95;  // Two-sided percentile interval.
  uint64_t seed = 0;
};

// statistic(frame_indices) computes the metric on a multiset of frames (indices into the caller's
// frames, with repetitions). Returns statistic(0..num_frames-1) and the percentile interval over
// num_resamples resamples of num_frames frames drawn with replacement (Efron's percentile
// bootstrap).
Estimate Bootstrap(int64_t num_frames,
                   const std::function<double(std::span<const int64_t>)>& statistic,
                   const BootstrapOptions& options = {});

// Mean of per-frame values with its bootstrap interval.
Estimate BootstrapMean(std::span<const double> per_frame, const BootstrapOptions& options = {});

// Fraction of `values` that are <= each threshold (NaN counts as above every threshold). Thresholds
// need not be sorted. Empty values give zeros.
std::vector<double> FractionAtOrBelow(std::span<const double> values,
                                      std::span<const double> thresholds);

// Median (mean of the two middle values for an even count); NaN for an empty input.
double Median(std::vector<double> values);

// Evenly spaced thresholds lo, lo + step, ..., up to and including hi (within rounding).
std::vector<double> Thresholds(double lo, double hi, double step);

}  // namespace posebench::metrics
