// Versioned binary model files for forests: magic "PBFOREST", format version, endianness marker,
// feature / objective / leaf type tags, sizes, per-tree flat node arrays and leaf outputs, and an
// FNV-1a 64 checksum over everything before it. Readers refuse truncated, corrupted, foreign or
// wrong-type files with a one-line core::Error::BadInput naming the file; never undefined
// behaviour.
#pragma once

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "core/error.h"
#include "forest/forest.h"

namespace posebench::forest {

constexpr uint32_t kModelFileVersion = 1;

// A model file's contents without knowing the feature's parameter type.
struct RawTree {
  std::vector<uint8_t> params;  // num_nodes * params_size bytes.
  std::vector<float> thresholds;
  std::vector<int32_t> children;
  std::vector<float> leaf_data;
};
struct RawModel {
  uint32_t version = kModelFileVersion;
  ForestTags tags;
  uint32_t params_size = 0;
  uint32_t leaf_size = 0;
  std::string metadata;
  std::vector<RawTree> trees;
};

// Encodes / decodes the file bytes. Decode validates the structure: every internal node's children
// come after it and exist, every leaf index exists. `source` names the file in errors.
std::string EncodeModel(const RawModel& model);
RawModel DecodeModel(std::string_view bytes, std::string_view source);

// Summary of a model file for `posebench forest info`.
struct ModelInfo {
  uint32_t version = 0;
  ForestTags tags;
  std::string feature_name, objective_name, leaf_name;
  uint32_t params_size = 0;
  uint32_t leaf_size = 0;
  std::string metadata;
  struct TreeInfo {
    int64_t nodes = 0;
    int64_t leaves = 0;
    int depth = 0;
  };
  std::vector<TreeInfo> trees;
  uint64_t file_bytes = 0;
};
ModelInfo ReadModelInfo(const std::filesystem::path& path);
std::string FeatureName(uint32_t tag);
std::string ObjectiveName(uint32_t tag);
std::string LeafName(uint32_t tag);

void WriteRawModel(const std::filesystem::path& path, const RawModel& model);
RawModel ReadRawModel(const std::filesystem::path& path);

template <typename Params>
RawModel ToRawModel(const Forest<Params>& forest) {
  RawModel raw;
  raw.tags = forest.tags;
  raw.params_size = sizeof(Params);
  raw.leaf_size = static_cast<uint32_t>(forest.leaf_size);
  raw.metadata = forest.metadata;
  for (const Tree<Params>& tree : forest.trees) {
    RawTree& r = raw.trees.emplace_back();
    r.params.resize(tree.nodes.size() * sizeof(Params));
    for (size_t i = 0; i < tree.nodes.size(); ++i) {
      std::memcpy(r.params.data() + i * sizeof(Params), &tree.nodes[i].params, sizeof(Params));
      r.thresholds.push_back(tree.nodes[i].threshold);
      r.children.push_back(tree.nodes[i].child);
    }
    r.leaf_data = tree.leaf_data;
  }
  return raw;
}

// Converts a decoded model, refusing it (BadInput naming `source`) unless its tags equal
// `expected` and `valid(params)` holds for every node (e.g. the feature index exists).
template <typename Params>
Forest<Params> FromRawModel(const RawModel& raw, const ForestTags& expected,
                            const std::function<bool(const Params&)>& valid,
                            std::string_view source) {
  if (raw.tags.feature != expected.feature || raw.tags.leaf != expected.leaf ||
      (expected.objective != 0 && raw.tags.objective != expected.objective))
    throw core::Error::BadInput(
        source, core::StrCat("holds a ", FeatureName(raw.tags.feature), " / ",
                             ObjectiveName(raw.tags.objective), " / ", LeafName(raw.tags.leaf),
                             " forest, expected ", FeatureName(expected.feature), " / ",
                             ObjectiveName(expected.objective), " / ", LeafName(expected.leaf)));
  if (raw.params_size != sizeof(Params))
    throw core::Error::BadInput(source, "split parameter size does not match the feature type");
  Forest<Params> forest;
  forest.tags = raw.tags;
  forest.leaf_size = static_cast<int>(raw.leaf_size);
  forest.metadata = raw.metadata;
  for (const RawTree& r : raw.trees) {
    Tree<Params>& tree = forest.trees.emplace_back();
    tree.nodes.resize(r.children.size());
    for (size_t i = 0; i < r.children.size(); ++i) {
      Node<Params>& node = tree.nodes[i];
      std::memcpy(&node.params, r.params.data() + i * sizeof(Params), sizeof(Params));
      node.threshold = r.thresholds[i];
      node.child = r.children[i];
      if (!node.is_leaf() && valid && !valid(node.params))
        throw core::Error::BadInput(source, "split parameters out of range for the feature");
    }
    tree.leaf_data = r.leaf_data;
  }
  return forest;
}

template <typename Params>
void SaveForest(const std::filesystem::path& path, const Forest<Params>& forest) {
  WriteRawModel(path, ToRawModel(forest));
}

template <typename Params>
Forest<Params> LoadForest(const std::filesystem::path& path, const ForestTags& expected,
                          const std::function<bool(const Params&)>& valid) {
  return FromRawModel<Params>(ReadRawModel(path), expected, valid, path.string());
}

}  // namespace posebench::forest
