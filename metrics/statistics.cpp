#include "metrics/statistics.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/error.h"
#include "core/rng.h"
#include "core/thread_pool.h"

namespace posebench::metrics {

Estimate Bootstrap(int64_t num_frames,
                   const std::function<double(std::span<const int64_t>)>& statistic,
                   const BootstrapOptions& options) {
  if (num_frames <= 0) throw core::Error::BadInput("metrics", "no frames to score");
  if (options.num_resamples < 0 || !(options.confidence > 0.0 && options.confidence < 1.0)) {
    throw core::Error::Internal("Bootstrap: bad options");
  }
  std::vector<int64_t> all(static_cast<size_t>(num_frames));
  for (int64_t i = 0; i < num_frames; ++i) all[static_cast<size_t>(i)] = i;
  Estimate estimate;
  estimate.value = statistic(all);
  estimate.ci_low = estimate.ci_high = estimate.value;
  if (options.num_resamples == 0) return estimate;

  std::vector<double> resampled(static_cast<size_t>(options.num_resamples));
  core::ParallelFor(0, options.num_resamples, 16, [&](int64_t begin, int64_t end) {
    std::vector<int64_t> indices(static_cast<size_t>(num_frames));
    for (int64_t r = begin; r < end; ++r) {
      core::Rng rng =
          core::Rng::ForItem(options.seed, core::RngStream::kBootstrap, static_cast<uint64_t>(r));
      for (auto& index : indices) index = rng.UniformInt(int64_t{0}, num_frames - 1);
      resampled[static_cast<size_t>(r)] = statistic(indices);
    }
  });
  std::sort(resampled.begin(), resampled.end());
  // Percentile interval with linear interpolation between order statistics.
  auto quantile = [&](double q) {
    const double position = q * static_cast<double>(resampled.size() - 1);
    const auto lower = static_cast<size_t>(std::floor(position));
    const size_t upper = std::min(lower + 1, resampled.size() - 1);
    const double fraction = position - static_cast<double>(lower);
    return resampled[lower] + fraction * (resampled[upper] - resampled[lower]);
  };
  const double tail = 0.5 * (1.0 - options.confidence);
  estimate.ci_low = quantile(tail);
  estimate.ci_high = quantile(1.0 - tail);
  return estimate;
}

Estimate BootstrapMean(std::span<const double> per_frame, const BootstrapOptions& options) {
  return Bootstrap(
      static_cast<int64_t>(per_frame.size()),
      [&](std::span<const int64_t> frames) {
        double sum = 0.0;
        for (int64_t frame : frames) sum += per_frame[static_cast<size_t>(frame)];
        return sum / static_cast<double>(frames.size());
      },
      options);
}

std::vector<double> FractionAtOrBelow(std::span<const double> values,
                                      std::span<const double> thresholds) {
  std::vector<double> sorted;
  sorted.reserve(values.size());
  for (double v : values)
    sorted.push_back(std::isnan(v) ? std::numeric_limits<double>::infinity() : v);
  std::sort(sorted.begin(), sorted.end());
  std::vector<double> fractions;
  fractions.reserve(thresholds.size());
  for (double threshold : thresholds) {
    const auto count = std::upper_bound(sorted.begin(), sorted.end(), threshold) - sorted.begin();
    fractions.push_back(
        sorted.empty() ? 0.0 : static_cast<double>(count) / static_cast<double>(sorted.size()));
  }
  return fractions;
}

double Median(std::vector<double> values) {
  if (values.empty()) return std::numeric_limits<double>::quiet_NaN();
  const size_t middle = values.size() / 2;
  std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(middle),
                   values.end());
  const double upper = values[middle];
  if (values.size() % 2 == 1) return upper;
  const double lower =
      *std::max_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(middle));
  return 0.5 * (lower + upper);
}

std::vector<double> Thresholds(double lo, double hi, double step) {
  if (!(step > 0.0) || hi < lo)
    throw core::Error::Internal("Thresholds: need step > 0 and hi >= lo");
  std::vector<double> thresholds;
  const auto n = static_cast<int64_t>(std::floor((hi - lo) / step + 1e-9));
  for (int64_t i = 0; i <= n; ++i) thresholds.push_back(lo + static_cast<double>(i) * step);
  return thresholds;
}

}  // namespace posebench::metrics
