#include "scenes/dataset_writer.h"

#include <atomic>
#include <stdexcept>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/error.h"
#include "core/file.h"
#include "core/json.h"
#include "core/rng.h"
#include "core/temp_dir.h"
#include "core/thread_pool.h"
#include "scenes/dataset.h"
#include "scenes/manifest.h"

namespace posebench::scenes {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

// A kind whose frames are random bytes drawn from the frame's own RNG stream; optionally fails at
// one frame, as a killed process would stop.
class NoiseGenerator : public FrameGenerator {
 public:
  explicit NoiseGenerator(uint64_t seed, int64_t fail_at = -1) : seed_(seed), fail_at_(fail_at) {}
  std::string kind() const override { return "test_noise"; }
  uint64_t seed() const override { return seed_; }
  std::string ResolvedConfigYaml() const override {
    return core::StrCat("kind: test_noise\nseed: ", seed_, "\n");
  }
  std::vector<OutputFile> DatasetFiles() const override {
    return {{"camera.json", "{\"fx\": 500}\n"}};
  }
  std::vector<OutputFile> GenerateFrame(int64_t frame) const override {
    if (frame == fail_at_) throw std::runtime_error("killed");
    core::Rng rng =
        core::Rng::ForItem(seed_, core::RngStream::kSceneFrame, static_cast<uint64_t>(frame));
    std::string bytes(64 + rng.UniformInt(64u), '\0');
    for (char& c : bytes) c = static_cast<char>(rng.NextU32());
    char folder[32];
    std::snprintf(folder, sizeof(folder), "frames/%06lld/", static_cast<long long>(frame));
    return {{std::string(folder) + "noise.bin", bytes},
            {std::string(folder) + "meta.json", core::StrCat("{\"frame\": ", frame, "}\n")}};
  }

 private:
  uint64_t seed_;
  int64_t fail_at_;
};

GenerateOptions Options(int64_t frames, Shard shard = {}, bool resume = false) {
  GenerateOptions options;
  options.frames = frames;
  options.shard = shard;
  options.resume = resume;
  options.progress.mode = core::ProgressMode::kSilent;
  return options;
}

// Every data file and the manifest, as bytes, keyed by relative path.
std::map<std::string, std::string> Contents(const fs::path& dir) {
  std::map<std::string, std::string> contents;
  for (const auto& entry : fs::recursive_directory_iterator(dir)) {
    if (!entry.is_regular_file()) continue;
    const std::string relative = fs::relative(entry.path(), dir).generic_string();
    if (relative.starts_with(".posebench/")) continue;
    contents[relative] = core::ReadFileToString(entry.path());
  }
  return contents;
}

std::string ErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const core::Error& e) {
    EXPECT_EQ(e.kind(), core::ErrorKind::kBadInput);
    return e.what();
  }
  ADD_FAILURE() << "no error";
  return "";
}

TEST(GenerateDataset, WritesFramesAndACompleteManifest) {
  core::ScopedTempDir dir;
  const GenerateSummary summary = GenerateDataset(NoiseGenerator(1), dir / "d", Options(10));
  EXPECT_EQ(summary.frames_generated, 10);
  const Manifest m = ReadManifest(dir / "d");
  EXPECT_EQ(m.kind, "test_noise");
  EXPECT_EQ(m.frames, 10);
  EXPECT_TRUE(m.complete);
  EXPECT_EQ(m.files.size(), 2u + 2u * 10u);  // config.yaml, camera.json, two files per frame.
  EXPECT_EQ(m.files.count("frames/000009/noise.bin"), 1u);
  EXPECT_TRUE(VerifyDataset(dir / "d").ok());
  const Dataset dataset = Dataset::Open(dir / "d");
  EXPECT_EQ(dataset.FrameFiles(3),
            (std::vector<std::string>{"frames/000003/meta.json", "frames/000003/noise.bin"}));
}

TEST(GenerateDataset, BytesAreIdenticalForAnyThreadCount) {
  core::ScopedTempDir dir;
  core::SetDefaultThreadCount(1);
  GenerateDataset(NoiseGenerator(7), dir / "one", Options(25));
  core::SetDefaultThreadCount(2);
  GenerateDataset(NoiseGenerator(7), dir / "two", Options(25));
  EXPECT_EQ(Contents(dir / "one"), Contents(dir / "two"));
  core::ScopedTempDir other;
  GenerateDataset(NoiseGenerator(8), other / "seed8", Options(25));
  EXPECT_NE(Contents(dir / "one"), Contents(other / "seed8"));
}

TEST(MergeDatasets, ThreeShardsMergeToTheUnshardedDatasetByteForByte) {
  core::ScopedTempDir dir;
  GenerateDataset(NoiseGenerator(3), dir / "whole", Options(20));
  std::vector<fs::path> shards;
  for (int i = 0; i < 3; ++i) {
    shards.push_back(dir / core::StrCat("shard", i));
    GenerateDataset(NoiseGenerator(3), shards.back(), Options(20, Shard{i, 3}));
    EXPECT_TRUE(ReadManifest(shards.back()).shard.has_value());
  }
  MergeDatasets(shards, dir / "merged");
  EXPECT_EQ(Contents(dir / "whole"), Contents(dir / "merged"));
  EXPECT_TRUE(VerifyDataset(dir / "merged").ok());
  // Missing or repeated shards are refused.
  EXPECT_THAT(ErrorOf([&] {
                MergeDatasets({shards[0], shards[1]}, dir / "partial");
              }),
              HasSubstr("13 of 20 frames"));
  EXPECT_THAT(ErrorOf([&] {
                MergeDatasets({shards[0], shards[0]}, dir / "twice");
              }),
              HasSubstr("in two shards"));
  EXPECT_THAT(ErrorOf([&] { MergeDatasets(shards, dir / "merged"); }), HasSubstr("not empty"));
  EXPECT_FALSE(fs::exists(dir / "partial")) << "a refused merge must not leave a folder behind";
}

TEST(GenerateDataset, ResumeAfterAnInterruptedRunRedoesOnlyMissingFrames) {
  core::ScopedTempDir dir;
  GenerateDataset(NoiseGenerator(5), dir / "clean", Options(30));
  // A run that dies at frame 17 (on two threads, other frames may or may not have finished).
  core::SetDefaultThreadCount(2);
  EXPECT_THROW(GenerateDataset(NoiseGenerator(5, 17), dir / "d", Options(30)), std::runtime_error);
  EXPECT_FALSE(ReadManifest(dir / "d").complete);
  // A temporary file as a SIGKILL during a write would leave, and a frame whose record was lost.
  core::WriteFileAtomically(dir / "d" / "frames" / ".noise.bin.posebench-tmp.abc123", "partial");
  fs::remove(FrameRecordPath(dir / "d", 2));
  const GenerateSummary summary =
      GenerateDataset(NoiseGenerator(5), dir / "d", Options(30, {}, /*resume=*/true));
  EXPECT_GT(summary.frames_skipped, 0);
  EXPECT_LT(summary.frames_skipped, 30);
  EXPECT_EQ(summary.frames_skipped + summary.frames_generated, 30);
  EXPECT_EQ(Contents(dir / "clean"), Contents(dir / "d"));
  // Resuming a complete dataset does nothing.
  EXPECT_EQ(GenerateDataset(NoiseGenerator(5), dir / "d", Options(30, {}, true)).frames_generated,
            0);
}

TEST(GenerateDataset, ResumeRedoesFramesWhoseFilesDoNotMatchTheirRecord) {
  // Frame files are renamed into place without an fsync each; after a power loss a recorded
  // file may hold other bytes. Resume re-hashes and regenerates such frames.
  core::ScopedTempDir dir;
  GenerateDataset(NoiseGenerator(6), dir / "clean", Options(8));
  core::SetDefaultThreadCount(1);  // Frames 0-6 are recorded before frame 7 fails.
  EXPECT_THROW(GenerateDataset(NoiseGenerator(6, 7), dir / "d", Options(8)), std::runtime_error);
  core::SetDefaultThreadCount(2);
  core::WriteFileAtomically(dir / "d" / "frames" / "000003" / "noise.bin", "zeros after a crash");
  const GenerateSummary summary =
      GenerateDataset(NoiseGenerator(6), dir / "d", Options(8, {}, /*resume=*/true));
  EXPECT_EQ(summary.frames_generated, 2);  // Frame 7 and the damaged frame 3.
  EXPECT_EQ(Contents(dir / "clean"), Contents(dir / "d"));
}

TEST(GenerateDataset, ExistingOutputIsNeverDamaged) {
  core::ScopedTempDir dir;
  GenerateDataset(NoiseGenerator(9), dir / "d", Options(5));
  const auto before = Contents(dir / "d");
  EXPECT_THAT(ErrorOf([&] { GenerateDataset(NoiseGenerator(9), dir / "d", Options(5)); }),
              HasSubstr("--resume"));
  EXPECT_THAT(
      ErrorOf([&] { GenerateDataset(NoiseGenerator(10), dir / "d", Options(5, {}, true)); }),
      HasSubstr("different config"));
  EXPECT_THAT(ErrorOf([&] { GenerateDataset(NoiseGenerator(9), dir / "d", Options(6, {}, true)); }),
              HasSubstr("different config"));
  EXPECT_EQ(before, Contents(dir / "d"));
  fs::create_directories(dir / "other");
  core::WriteFileAtomically(dir / "other" / "notes.txt", "mine");
  EXPECT_THAT(ErrorOf([&] { GenerateDataset(NoiseGenerator(9), dir / "other", Options(5)); }),
              HasSubstr("not empty"));
  EXPECT_EQ(core::ReadFileToString(dir / "other" / "notes.txt"), "mine");
}

TEST(VerifyDataset, NamesMissingCorruptAndExtraFiles) {
  core::ScopedTempDir dir;
  GenerateDataset(NoiseGenerator(4), dir / "d", Options(6));
  std::string bytes = core::ReadFileToString(dir / "d" / "frames/000001/noise.bin");
  bytes[10] ^= 1;
  core::WriteFileAtomically(dir / "d" / "frames/000001/noise.bin", bytes);
  fs::remove(dir / "d" / "frames/000004/meta.json");
  core::WriteFileAtomically(dir / "d" / "stray.txt", "x");
  const VerifySummary summary = VerifyDataset(dir / "d");
  EXPECT_FALSE(summary.ok());
  EXPECT_EQ(summary.corrupt, (std::vector<std::string>{"frames/000001/noise.bin"}));
  EXPECT_EQ(summary.missing, (std::vector<std::string>{"frames/000004/meta.json"}));
  EXPECT_EQ(summary.extra, (std::vector<std::string>{"stray.txt"}));
  EXPECT_THAT(ErrorOf([&] { VerifyDataset(dir / "nothing"); }),
              HasSubstr("no such dataset folder"));
}

TEST(ParseShard, AcceptsIOverNAndRefusesTheRest) {
  EXPECT_EQ(ParseShard("2/3"), (Shard{2, 3}));
  for (const char* bad : {"3/3", "-1/3", "1", "a/b", "1/0", "1/3x"})
    EXPECT_THROW(ParseShard(bad), core::Error) << bad;
  EXPECT_EQ(ShardFrames(10, {0, 3}), (std::pair<int64_t, int64_t>{0, 3}));
  EXPECT_EQ(ShardFrames(10, {2, 3}), (std::pair<int64_t, int64_t>{6, 10}));
}

}  // namespace
}  // namespace posebench::scenes
