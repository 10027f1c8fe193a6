#include "forest/model_file.h"

#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/file.h"
#include "core/rng.h"
#include "core/temp_dir.h"
#include "forest/features.h"
#include "forest/leaves.h"
#include "forest/objectives.h"
#include "forest/train.h"

namespace posebench::forest {
namespace {

struct Fixture {
  std::vector<float> columns;
  std::vector<int32_t> labels;
  int64_t n = 500;
  Forest<AxisAlignedFeature::Params> forest;
};

Fixture Trained() {
  Fixture f;
  core::Rng rng = core::Rng::ForItem(1, core::RngStream::kTest, 0);
  std::vector<float> rows;
  for (int64_t i = 0; i < f.n; ++i) {
    for (int d = 0; d < 3; ++d) rows.push_back(static_cast<float>(rng.Uniform()));
    f.labels.push_back(static_cast<int32_t>(rows[static_cast<size_t>(i * 3)] * 3));
  }
  f.columns = ToColumnMajor(rows, f.n, 3);
  const AxisAlignedFeature feature(f.columns, f.n, 3);
  TrainOptions options;
  options.num_trees = 2;
  options.max_depth = 5;
  f.forest =
      Train(feature, ShannonObjective(f.labels, 3), ClassHistogramLeaf(f.labels, 3), f.n, options);
  f.forest.metadata = R"({"classes":3})";
  return f;
}

ForestTags ExpectedTags() {
  return {kAxisAlignedTag, kShannonTag, kClassHistogramTag};
}

template <typename Fn>
std::string BadInputMessage(const Fn& fn) {
  try {
    fn();
  } catch (const core::Error& e) {
    EXPECT_EQ(e.kind(), core::ErrorKind::kBadInput) << e.what();
    return e.what();
  }
  ADD_FAILURE() << "no error";
  return "";
}

TEST(ModelFile, SaveLoadRoundTripGivesIdenticalPredictions) {
  const Fixture f = Trained();
  core::ScopedTempDir dir;
  const auto path = dir.path() / "model.pbforest";
  SaveForest(path, f.forest);
  const AxisAlignedFeature feature(f.columns, f.n, 3);
  const auto loaded = LoadForest<AxisAlignedFeature::Params>(
      path, ExpectedTags(), [&](const auto& p) { return feature.Validate(p); });
  EXPECT_EQ(EncodeModel(ToRawModel(loaded)), EncodeModel(ToRawModel(f.forest)));
  EXPECT_EQ(loaded.metadata, f.forest.metadata);
  std::vector<float> a(static_cast<size_t>(f.n * 3)), b(a.size());
  PredictAverage(f.forest, feature, f.n, a);
  PredictAverage(loaded, feature, f.n, b);
  EXPECT_EQ(a, b);
  const ModelInfo info = ReadModelInfo(path);
  EXPECT_EQ(info.feature_name, "axis-aligned");
  EXPECT_EQ(info.objective_name, "shannon");
  EXPECT_EQ(info.leaf_name, "class-histogram");
  ASSERT_EQ(info.trees.size(), 2u);
  EXPECT_EQ(info.trees[0].nodes, static_cast<int64_t>(f.forest.trees[0].nodes.size()));
  EXPECT_LE(info.trees[0].depth, 5);
  EXPECT_GT(info.trees[0].depth, 0);
}

TEST(ModelFile, EveryTruncationIsRefused) {
  const std::string bytes = EncodeModel(ToRawModel(Trained().forest));
  for (size_t size = 0; size < bytes.size(); size += 1 + size / 50) {
    const std::string message =
        BadInputMessage([&] { DecodeModel(std::string_view(bytes).substr(0, size), "m.bin"); });
    EXPECT_EQ(message.rfind("m.bin: ", 0), 0u) << message;
  }
}

TEST(ModelFile, EveryFlippedByteIsRefused) {
  const std::string bytes = EncodeModel(ToRawModel(Trained().forest));
  for (size_t i = 0; i < bytes.size(); i += 1 + i / 40) {
    std::string corrupt = bytes;
    corrupt[i] = static_cast<char>(corrupt[i] ^ 0x5a);
    BadInputMessage([&] { DecodeModel(corrupt, "m.bin"); });
  }
}

TEST(ModelFile, ChecksumCatchesPayloadCorruption) {
  std::string bytes = EncodeModel(ToRawModel(Trained().forest));
  bytes[bytes.size() - 20] ^= 1;  // A leaf value.
  EXPECT_NE(BadInputMessage([&] { DecodeModel(bytes, "m.bin"); }).find("checksum"),
            std::string::npos);
}

TEST(ModelFile, WrongMagicVersionAndTypeAreRefusedClearly) {
  const Fixture f = Trained();
  std::string bytes = EncodeModel(ToRawModel(f.forest));
  std::string magic = bytes;
  magic[0] = 'X';
  EXPECT_NE(BadInputMessage([&] { DecodeModel(magic, "m.bin"); }).find("bad magic"),
            std::string::npos);
  RawModel raw = ToRawModel(f.forest);
  raw.version = 99;
  EXPECT_NE(BadInputMessage([&] { DecodeModel(EncodeModel(raw), "m.bin"); }).find("version 99"),
            std::string::npos);
  const RawModel good = DecodeModel(bytes, "m.bin");
  const std::string message = BadInputMessage([&] {
    FromRawModel<AxisAlignedFeature::Params>(
        good, {kDepthComparisonTag, kShannonTag, kClassHistogramTag}, {}, "m.bin");
  });
  EXPECT_NE(message.find("expected depth-comparison"), std::string::npos) << message;
  // Parameters the feature cannot evaluate (index beyond its dimension) are refused too.
  EXPECT_NE(BadInputMessage([&] {
              FromRawModel<AxisAlignedFeature::Params>(
                  good, ExpectedTags(), [](const auto& /*p*/) { return false; }, "m.bin");
            }).find("out of range"),
            std::string::npos);
}

TEST(ModelFile, ChildIndicesThatLoopBackAreRefused) {
  RawModel raw = ToRawModel(Trained().forest);
  ASSERT_GE(raw.trees[0].children.size(), 3u);
  raw.trees[0].children[0] = 0;  // The root pointing at itself would loop forever.
  EXPECT_NE(
      BadInputMessage([&] { DecodeModel(EncodeModel(raw), "m.bin"); }).find("outside the tree"),
      std::string::npos);
}

TEST(ModelFile, MissingFileIsBadInput) {
  core::ScopedTempDir dir;
  BadInputMessage([&] { ReadModelInfo(dir.path() / "absent.pbforest"); });
}

}  // namespace
}  // namespace posebench::forest
