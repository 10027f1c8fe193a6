// The contract of `posebench render` and `posebench bench render`, checked on the real binary.
#include <cstdlib>
#include <string>

#include <gtest/gtest.h>
#include <sys/wait.h>

#include "core/exr.h"
#include "core/json.h"
#include "core/temp_dir.h"

namespace posebench::cli {
namespace {

int RunQuietly(const std::string& arguments) {
  const std::string command =
      std::string(POSEBENCH_CLI_PATH) + " --quiet " + arguments + " >/dev/null 2>&1";
  const int status = std::system(command.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

const char* kHuman = "/usr/share/assimp/models/Collada/human.zae";

TEST(RenderCommand, EveryBackendWritesMetricDepthInChannelYAndMeta) {
  for (const std::string backend : {"embree", "osmesa", "egl"}) {
    core::ScopedTempDir dir;
    const std::string out = (dir.path() / "view").string();
    ASSERT_EQ(RunQuietly("render --mesh " + std::string(kHuman) + " --backend " + backend +
                         " --width 320 --height 240 --out " + out),
              0)
        << backend;
    const core::Image<float> depth = core::ReadExrFloatChannel(out + "/depth.exr", "Y");
    ASSERT_EQ(depth.width(), 320);
    ASSERT_EQ(depth.height(), 240);
    int covered = 0;
    for (float z : depth.pixels()) {
      ASSERT_TRUE(z == 0.0f || (z > 1.0f && z < 4.0f)) << z;
      covered += z > 0;
    }
    EXPECT_GT(covered, 1000) << backend;
    const core::Json meta = core::ReadJsonFile(out + "/meta.json");
    EXPECT_EQ(meta["backend"], backend);
    EXPECT_EQ(meta["camera"]["intrinsics"]["width"], 320);
    EXPECT_EQ(meta["sensor"]["name"], "ideal");
    for (const char* file : {"depth.png", "triangle_id.exr", "rgb.png", "normal.exr"})
      EXPECT_TRUE(std::filesystem::exists(out + "/" + file)) << file;
  }
}

TEST(RenderCommand, SensorsWriteTheirOutputsDeterministically) {
  core::ScopedTempDir dir;
  const std::string base = " --mesh " + std::string(kHuman) + " --width 160 --height 120";
  ASSERT_EQ(RunQuietly("render" + base + " --sensor kinect_v1 --seed 3 --out " +
                       (dir.path() / "a").string()),
            0);
  ASSERT_EQ(RunQuietly("--threads 1 render" + base + " --sensor kinect_v1 --seed 3 --out " +
                       (dir.path() / "b").string()),
            0);
  const core::Image<float> a = core::ReadExrFloatChannel(dir.path() / "a/depth.exr", "Y");
  const core::Image<float> b = core::ReadExrFloatChannel(dir.path() / "b/depth.exr", "Y");
  EXPECT_TRUE(core::SameContents<float>(a.view(), b.view()));
  ASSERT_EQ(RunQuietly("render" + base + " --sensor stereo --out " + (dir.path() / "s").string()),
            0);
  EXPECT_TRUE(std::filesystem::exists(dir.path() / "s/left.png"));
  EXPECT_TRUE(std::filesystem::exists(dir.path() / "s/true_disparity.exr"));
}

TEST(RenderCommand, BadInputExitsWithStatusTwo) {
  core::ScopedTempDir dir;
  const std::string out = " --out " + (dir.path() / "x").string();
  EXPECT_EQ(RunQuietly("render --mesh /nonexistent.obj" + out), 2);
  EXPECT_EQ(RunQuietly("render --mesh " + std::string(kHuman) + " --backend vulkan" + out), 2);
  EXPECT_EQ(RunQuietly("render --mesh " + std::string(kHuman) + " --sensor lidar" + out), 2);
  EXPECT_EQ(RunQuietly("render --mesh " + std::string(kHuman)), 2);  // --out is required.
}

TEST(BenchRenderCommand, WritesTheContractFields) {
  core::ScopedTempDir dir;
  const std::string json = (dir.path() / "bench.json").string();
  ASSERT_EQ(RunQuietly("bench render --backends embree --threads-list 1 2 --min-time 0.01 --json " +
                       json),
            0);
  const core::Json results = core::ReadJsonFile(json);
  // 320x240 and 640x480; one thread: image_split only; two: frame_parallel and image_split.
  ASSERT_EQ(results["cases"].size(), 6u);
  int frame_parallel = 0;
  for (const auto& c : results["cases"]) {
    const auto parallelism = c["parallelism"].get<std::string>();
    frame_parallel += parallelism == "frame_parallel";
    EXPECT_TRUE(parallelism == "image_split" || parallelism == "frame_parallel") << parallelism;
    if (c["threads"].get<int>() == 1) {
      EXPECT_EQ(parallelism, "image_split");
    }
    for (const char* key :
         {"backend", "width", "height", "threads", "images_per_s", "raw_raycast_images_per_s"})
      EXPECT_TRUE(c.contains(key)) << key;
    EXPECT_GT(c["images_per_s"].get<double>(), 0);
    EXPECT_NEAR(c["coverage"].get<double>(), 1.0 / 3.0, 0.05);
  }
  EXPECT_EQ(frame_parallel, 2);
  EXPECT_TRUE(results.contains("machine"));
  EXPECT_EQ(RunQuietly("bench"), 2);  // A suite is required.
}

}  // namespace
}  // namespace posebench::cli
