// Fuzz target: BOP results CSV files (metrics/prediction_files.h). Seeds are files written by
// WriteBopResults (docs/fuzzing.md).
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "core/internal/fuzz_target.h"
#include "metrics/prediction_files.h"

namespace core = posebench::core;
namespace metrics = posebench::metrics;

POSEBENCH_FUZZ_TARGET(bop_results_fuzz, data) {
  const auto path = core::internal::WriteFuzzFile("results.csv", data);
  core::internal::ExpectSuccessOrBadInput([&] { metrics::ReadBopResults(path); });
}

POSEBENCH_FUZZ_SEEDS(bop_results_fuzz) {
  std::vector<metrics::BopResult> results(3);
  for (int i = 0; i < 3; ++i) {
    metrics::BopResult& r = results[static_cast<size_t>(i)];
    r.scene_id = 1;
    r.im_id = i;
    r.obj_id = 2 + i;
    r.score = 0.9 - 0.1 * i;
    r.pose.R = Eigen::AngleAxisd(0.3 * i, Eigen::Vector3d::UnitY()).toRotationMatrix();
    r.pose.t_m = {0.01 * i, -0.02, 0.6};
    r.time_s = i == 2 ? -1.0 : 0.125;
  }
  const auto path = core::internal::FuzzScratchDir() / "seeds" / "results.csv";
  std::filesystem::create_directories(path.parent_path());
  metrics::WriteBopResults(path, results);
  return {core::internal::ReadFuzzFile(path)};
}
