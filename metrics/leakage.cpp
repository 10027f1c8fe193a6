#include "metrics/leakage.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/error.h"
#include "core/strings.h"
#include "core/thread_pool.h"

namespace posebench::metrics {
namespace {

// Root-aligned copy: every joint minus the pose's root joint.
std::vector<double> RootAligned(std::span<const double> poses, const PoseDistanceOptions& o,
                                const char* which) {
  const auto stride = static_cast<size_t>(3 * o.num_joints);
  if (o.num_joints <= 0 || o.root_joint < 0 || o.root_joint >= o.num_joints)
    throw core::Error::BadInput("leakage", "root joint outside the joints");
  if (poses.size() % stride != 0)
    throw core::Error::BadInput(
        "leakage", core::StrCat(which, " poses: ", poses.size(), " values are not frames x ",
                                o.num_joints, " joints x 3"));
  std::vector<double> aligned(poses.begin(), poses.end());
  for (size_t f = 0; f < aligned.size(); f += stride) {
    const size_t r = f + static_cast<size_t>(3 * o.root_joint);
    const double rx = poses[r], ry = poses[r + 1], rz = poses[r + 2];
    for (size_t v = f; v < f + stride; v += 3) {
      aligned[v] -= rx;
      aligned[v + 1] -= ry;
      aligned[v + 2] -= rz;
    }
  }
  return aligned;
}

}  // namespace

std::vector<double> NearestPoseDistances(std::span<const double> train,
                                         std::span<const double> test,
                                         const PoseDistanceOptions& options) {
  const std::vector<double> a = RootAligned(train, options, "training");
  const std::vector<double> b = RootAligned(test, options, "test");
  const int joints = options.num_joints;
  const auto stride = static_cast<size_t>(3 * joints);
  const auto num_train = static_cast<int64_t>(a.size() / stride);
  const auto num_test = static_cast<int64_t>(b.size() / stride);
  std::vector<double> nearest(static_cast<size_t>(num_test),
                              std::numeric_limits<double>::infinity());
  core::ParallelFor(0, num_test, 4, [&](int64_t begin, int64_t end) {
    for (int64_t t = begin; t < end; ++t) {
      const double* q = b.data() + static_cast<size_t>(t) * stride;
      // Compared as sums (J times the mean) so that a pair stops once it cannot win.
      double best_sum = std::numeric_limits<double>::infinity();
      for (int64_t n = 0; n < num_train; ++n) {
        const double* p = a.data() + static_cast<size_t>(n) * stride;
        double sum = 0.0;
        for (int j = 0; j < joints && sum < best_sum; ++j) {
          const double dx = p[3 * j] - q[3 * j], dy = p[3 * j + 1] - q[3 * j + 1],
                       dz = p[3 * j + 2] - q[3 * j + 2];
          sum += std::sqrt(dx * dx + dy * dy + dz * dz);
        }
        best_sum = std::min(best_sum, sum);
      }
      nearest[static_cast<size_t>(t)] = best_sum / joints;
    }
  });
  return nearest;
}

double Quantile(std::vector<double> values, double q) {
  if (values.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(values.begin(), values.end());
  const double position = std::clamp(q, 0.0, 1.0) * static_cast<double>(values.size() - 1);
  const auto low = static_cast<size_t>(std::floor(position));
  const size_t high = std::min(low + 1, values.size() - 1);
  const double w = position - static_cast<double>(low);
  // Infinite order statistics (no training poses) stay infinite instead of becoming NaN.
  if (w == 0.0 || values[low] == values[high]) return values[low];
  return values[low] + w * (values[high] - values[low]);
}

LeakageSummary SummariseLeakage(std::span<const double> nearest_m, int64_t train_poses,
                                double within_m) {
  LeakageSummary s;
  s.train_poses = train_poses;
  s.test_poses = static_cast<int64_t>(nearest_m.size());
  s.within_m = within_m;
  const std::vector<double> values(nearest_m.begin(), nearest_m.end());
  s.p5_m = Quantile(values, 0.05);
  s.p50_m = Quantile(values, 0.50);
  s.p95_m = Quantile(values, 0.95);
  if (values.empty()) {
    s.min_m = s.mean_m = std::numeric_limits<double>::quiet_NaN();
    return s;
  }
  s.min_m = *std::min_element(values.begin(), values.end());
  double sum = 0.0;
  int64_t within = 0;
  for (double v : values) {
    sum += v;
    if (v <= within_m) ++within;
  }
  s.mean_m = sum / static_cast<double>(values.size());
  s.fraction_within = static_cast<double>(within) / static_cast<double>(values.size());
  s.flagged = within > 0;
  return s;
}

}  // namespace posebench::metrics
