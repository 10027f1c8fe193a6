// `posebench bench forest` through the real binary, dense part only (--quick): the keys of its
// results. The headline speedup_vs_opencv is like for like (posebench on OpenCV's one thread),
// the whole-machine ratio has its own name, and scikit-learn runs as posebench does.
#include <gtest/gtest.h>

#include "cli/cli_testing.h"
#include "core/json.h"
#include "core/temp_dir.h"

namespace posebench::cli {
namespace {

using testing::Quote;
using testing::RunPosebenchCommand;

// `posebench --quiet GLOBALS bench forest --quick --skip shannon msig inference MORE`: MORE may
// name further parts to skip, then flags.
core::Json RunDenseBench(const std::string& globals, const std::string& more = "") {
  core::ScopedTempDir temp("posebench-bench-forest-test");
  const auto path = temp.path() / "result.json";
  const auto result =
      RunPosebenchCommand("--quiet " + globals + " bench forest --quick --skip shannon msig " +
                          "inference " + more + " --json " + Quote(path));
  EXPECT_EQ(result.exit_code, 0) << result.error;
  if (result.exit_code != 0) return core::Json::object();
  return core::ReadJsonFile(path);
}

TEST(BenchForestCommand, SpeedupsAreLikeForLikeAndTheAllThreadsOneIsNamed) {
  const core::Json r = RunDenseBench("--threads 2");
  ASSERT_TRUE(r.contains("machine"));
  EXPECT_EQ(r.at("posebench_threads").get<int>(), 2);
  EXPECT_EQ(r.at("opencv_threads").get<int>(), 1);
  const double opencv_s = r.at("opencv_train_s").get<double>();
  EXPECT_DOUBLE_EQ(r.at("speedup_vs_opencv").get<double>(),
                   opencv_s / r.at("posebench_train_s_1_thread").get<double>());
  EXPECT_DOUBLE_EQ(r.at("speedup_vs_opencv_all_threads").get<double>(),
                   opencv_s / r.at("posebench_train_s").get<double>());
  EXPECT_FALSE(r.contains("speedup_vs_opencv_1_thread"));
  for (const char* note : {"comparison", "threads", "split_search", "timers", "depth_images"})
    EXPECT_TRUE(r.at("notes").contains(note)) << note;
  if (!r.at("sklearn_available").get<bool>()) GTEST_SKIP() << r.at("sklearn_unavailable_reason");
  EXPECT_EQ(r.at("sklearn_criterion").get<std::string>(), "entropy");
  EXPECT_EQ(r.at("sklearn_n_jobs").get<int>(), 2);
  EXPECT_DOUBLE_EQ(r.at("speedup_vs_sklearn").get<double>(),
                   r.at("sklearn_train_s").get<double>() / r.at("posebench_train_s").get<double>());
}

// Without the one-thread rerun, one thread still gives the like-for-like ratio (the main run is
// on one thread); more threads give only the named whole-machine one.
TEST(BenchForestCommand, WithoutTheOneThreadRunTheHeadlineNeedsOneThread) {
  const core::Json one = RunDenseBench("--threads 1", "dense-1-thread --no-sklearn");
  EXPECT_DOUBLE_EQ(one.at("speedup_vs_opencv").get<double>(),
                   one.at("speedup_vs_opencv_all_threads").get<double>());
  const core::Json two = RunDenseBench("--threads 2", "dense-1-thread --no-sklearn");
  EXPECT_FALSE(two.contains("speedup_vs_opencv"));
  EXPECT_TRUE(two.contains("speedup_vs_opencv_all_threads"));
}

}  // namespace
}  // namespace posebench::cli
