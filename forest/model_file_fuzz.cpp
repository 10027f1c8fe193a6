// Fuzz target: forest model files (forest/model_file.h) through ReadModelInfo, which decodes and
// walks every tree as `posebench forest info` does. With the first byte odd the target rewrites the
// trailing FNV-1a 64 checksum to match the mutated bytes, so that the fuzzer reaches the structure
// checks behind it instead of stopping at "checksum mismatch". Seeds are small forests encoded by
// EncodeModel (docs/fuzzing.md).
#include <cstring>
#include <string>
#include <vector>

#include "core/internal/fuzz_target.h"
#include "forest/features.h"
#include "forest/leaves.h"
#include "forest/model_file.h"
#include "forest/objectives.h"

namespace {

// The file format's checksum (forest/model_file.cpp): FNV-1a 64 over every byte before it.
uint64_t Fnv1a64(const std::string& bytes, size_t size) {
  uint64_t h = 0xcbf29ce484222325ull;
  for (size_t i = 0; i < size; ++i) {
    h ^= static_cast<uint8_t>(bytes[i]);
    h *= 0x100000001b3ull;
  }
  return h;
}

}  // namespace

POSEBENCH_FUZZ_TARGET(model_file_fuzz, data) {
  if (data.empty()) return;
  std::string bytes(reinterpret_cast<const char*>(data.data()) + 1, data.size() - 1);
  if ((data[0] & 1) != 0 && bytes.size() >= sizeof(uint64_t)) {
    const uint64_t checksum = Fnv1a64(bytes, bytes.size() - sizeof(uint64_t));
    std::memcpy(bytes.data() + bytes.size() - sizeof(uint64_t), &checksum, sizeof(checksum));
  }
  const auto path = posebench::core::internal::WriteFuzzFile("model.pbf", bytes);
  posebench::core::internal::ExpectSuccessOrBadInput(
      [&] { posebench::forest::ReadModelInfo(path); });
}

POSEBENCH_FUZZ_SEEDS(model_file_fuzz) {
  namespace forest = posebench::forest;
  std::vector<std::string> seeds;
  for (uint32_t trees = 1; trees <= 2; ++trees) {
    forest::RawModel model;
    model.tags = {forest::kDepthComparisonTag, forest::kShannonTag, forest::kClassHistogramTag};
    model.params_size = 8;
    model.leaf_size = 3;
    model.metadata = R"({"classes": 3, "trained_by": "fuzz seed"})";
    for (uint32_t t = 0; t < trees; ++t) {
      forest::RawTree& tree = model.trees.emplace_back();
      // Root splits into node 1 (a split into leaves 0 and 1) and leaf 2.
      tree.children = {1, 3, -3, -1, -2};
      tree.thresholds = {0.25f, -1.5f, 0.0f, 0.0f, 0.0f};
      tree.params.resize(tree.children.size() * model.params_size);
      for (size_t i = 0; i < tree.params.size(); ++i) tree.params[i] = static_cast<uint8_t>(i * 5);
      tree.leaf_data = {0.5f, 0.25f, 0.25f, 1.0f, 0.0f, 0.0f, 0.0f, 0.1f, 0.9f};
    }
    const std::string bytes = forest::EncodeModel(model);
    seeds.push_back(std::string(1, '\0') + bytes);
    seeds.push_back(std::string(1, '\1') + bytes);
  }
  return seeds;
}
