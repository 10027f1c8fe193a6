#include "forest/model_file.h"

#include <algorithm>
#include <bit>

#include "core/file.h"
#include "core/strings.h"
#include "forest/features.h"
#include "forest/leaves.h"
#include "forest/objectives.h"

namespace posebench::forest {
namespace {

constexpr char kMagic[8] = {'P', 'B', 'F', 'O', 'R', 'E', 'S', 'T'};
constexpr uint32_t kEndianMarker = 0x01020304u;

uint64_t Fnv1a64(std::string_view bytes) {
  uint64_t h = 0xcbf29ce484222325ull;
  for (char c : bytes) {
    h ^= static_cast<uint8_t>(c);
    h *= 0x100000001b3ull;
  }
  return h;
}

template <typename T>
void Put(std::string& out, const T& value) {
  out.append(reinterpret_cast<const char*>(&value), sizeof(T));
}

class Reader {
 public:
  Reader(std::string_view bytes, std::string_view source) : bytes_(bytes), source_(source) {}
  template <typename T>
  T Get(const char* what) {
    T value;
    Need(sizeof(T), what);
    std::memcpy(&value, bytes_.data() + pos_, sizeof(T));
    pos_ += sizeof(T);
    return value;
  }
  void Read(void* dst, uint64_t size, const char* what) {
    Need(size, what);
    if (size > 0) std::memcpy(dst, bytes_.data() + pos_, static_cast<size_t>(size));
    pos_ += static_cast<size_t>(size);
  }
  void Need(uint64_t size, const char* what) const {
    if (size > bytes_.size() - pos_)
      throw core::Error::BadInput(source_, core::StrCat("truncated file (reading ", what, ")"));
  }
  size_t remaining() const { return bytes_.size() - pos_; }

 private:
  std::string_view bytes_;
  std::string_view source_;
  size_t pos_ = 0;
};

}  // namespace

std::string EncodeModel(const RawModel& model) {
  static_assert(std::endian::native == std::endian::little ||
                std::endian::native == std::endian::big);
  std::string out(kMagic, sizeof(kMagic));
  Put(out, model.version);
  Put(out, kEndianMarker);
  Put(out, model.tags.feature);
  Put(out, model.tags.objective);
  Put(out, model.tags.leaf);
  Put(out, model.params_size);
  Put(out, model.leaf_size);
  Put(out, static_cast<uint32_t>(model.trees.size()));
  Put(out, static_cast<uint32_t>(model.metadata.size()));
  out += model.metadata;
  for (const RawTree& t : model.trees) {
    const auto num_nodes = static_cast<uint32_t>(t.children.size());
    const auto num_leaves =
        model.leaf_size > 0 ? static_cast<uint32_t>(t.leaf_data.size() / model.leaf_size) : 0u;
    Put(out, num_nodes);
    Put(out, num_leaves);
    for (uint32_t i = 0; i < num_nodes; ++i) {
      out.append(reinterpret_cast<const char*>(t.params.data()) + size_t{i} * model.params_size,
                 model.params_size);
      Put(out, t.thresholds[i]);
      Put(out, t.children[i]);
    }
    out.append(reinterpret_cast<const char*>(t.leaf_data.data()),
               t.leaf_data.size() * sizeof(float));
  }
  Put(out, Fnv1a64(out));
  return out;
}

RawModel DecodeModel(std::string_view bytes, std::string_view source) {
  if (bytes.size() < sizeof(kMagic) + 8 ||
      !std::equal(kMagic, kMagic + sizeof(kMagic), bytes.begin()))
    throw core::Error::BadInput(source, "not a posebench forest file (bad magic)");
  Reader header(bytes.substr(sizeof(kMagic)), source);
  RawModel model;
  model.version = header.Get<uint32_t>("version");
  const auto endian = header.Get<uint32_t>("endianness");
  if (endian != kEndianMarker)
    throw core::Error::BadInput(source, "written with the other byte order; not supported");
  if (model.version != kModelFileVersion)
    throw core::Error::BadInput(
        source, core::StrCat("unsupported format version ", model.version, " (this build reads ",
                             kModelFileVersion, ")"));
  if (bytes.size() < sizeof(kMagic) + 8 + sizeof(uint64_t))
    throw core::Error::BadInput(source, "truncated file (reading checksum)");
  const std::string_view body = bytes.substr(0, bytes.size() - sizeof(uint64_t));
  uint64_t stored = 0;
  std::memcpy(&stored, bytes.data() + body.size(), sizeof(stored));
  Reader r(body.substr(sizeof(kMagic) + 8), source);
  // Structure first, so that a truncated file says "truncated" rather than "checksum".
  model.tags.feature = r.Get<uint32_t>("feature tag");
  model.tags.objective = r.Get<uint32_t>("objective tag");
  model.tags.leaf = r.Get<uint32_t>("leaf tag");
  model.params_size = r.Get<uint32_t>("parameter size");
  model.leaf_size = r.Get<uint32_t>("leaf size");
  const auto num_trees = r.Get<uint32_t>("tree count");
  const auto metadata_size = r.Get<uint32_t>("metadata size");
  if (model.params_size > 4096 || model.leaf_size > (1u << 20))
    throw core::Error::BadInput(source, "implausible parameter or leaf size (corrupted file)");
  r.Need(metadata_size, "metadata");
  model.metadata.resize(metadata_size);
  r.Read(model.metadata.data(), metadata_size, "metadata");
  // Each tree needs at least its two counts; refuse counts the file cannot hold before allocating.
  if (uint64_t{num_trees} * 8 > r.remaining())
    throw core::Error::BadInput(source, "truncated file (reading trees)");
  for (uint32_t t = 0; t < num_trees; ++t) {
    const auto num_nodes = r.Get<uint32_t>("node count");
    const auto num_leaves = r.Get<uint32_t>("leaf count");
    const uint64_t node_bytes = uint64_t{num_nodes} * (model.params_size + 8);
    const uint64_t leaf_bytes = uint64_t{num_leaves} * model.leaf_size * sizeof(float);
    r.Need(node_bytes, "nodes");
    if (num_nodes == 0)
      throw core::Error::BadInput(source, core::StrCat("tree ", t, " has no nodes"));
    RawTree& tree = model.trees.emplace_back();
    tree.params.resize(size_t{num_nodes} * model.params_size);
    tree.thresholds.resize(num_nodes);
    tree.children.resize(num_nodes);
    for (uint32_t i = 0; i < num_nodes; ++i) {
      r.Read(tree.params.data() + size_t{i} * model.params_size, model.params_size, "nodes");
      tree.thresholds[i] = r.Get<float>("nodes");
      tree.children[i] = r.Get<int32_t>("nodes");
    }
    r.Need(leaf_bytes, "leaves");
    tree.leaf_data.resize(size_t{num_leaves} * model.leaf_size);
    r.Read(tree.leaf_data.data(), leaf_bytes, "leaves");
    for (uint32_t i = 0; i < num_nodes; ++i) {
      const int32_t c = tree.children[i];
      const bool ok = c >= 0
                          ? static_cast<uint32_t>(c) > i && static_cast<uint64_t>(c) + 1 < num_nodes
                          : static_cast<uint64_t>(-(int64_t{c} + 1)) < num_leaves;
      if (!ok)
        throw core::Error::BadInput(
            source,
            core::StrCat("tree ", t, " node ", i, " points outside the tree (corrupted file)"));
    }
  }
  if (r.remaining() != 0)
    throw core::Error::BadInput(source, "trailing bytes after the last tree (corrupted file)");
  if (Fnv1a64(body) != stored)
    throw core::Error::BadInput(source, "checksum mismatch (corrupted file)");
  return model;
}

void WriteRawModel(const std::filesystem::path& path, const RawModel& model) {
  core::WriteFileAtomically(path, EncodeModel(model));
}

RawModel ReadRawModel(const std::filesystem::path& path) {
  return DecodeModel(core::ReadFileToString(path), path.string());
}

std::string FeatureName(uint32_t tag) {
  switch (tag) {
    case kAxisAlignedTag:
      return "axis-aligned";
    case kDepthComparisonTag:
      return "depth-comparison";
    case kRectangleTag:
      return "rgbd-rectangle";
    default:
      return core::StrCat("unknown-feature-", tag);
  }
}

std::string ObjectiveName(uint32_t tag) {
  switch (tag) {
    case 0:
      return "any";
    case kShannonTag:
      return "shannon";
    case kReweightedShannonTag:
      return "reweighted-shannon";
    case kVarianceTag:
      return "variance";
    case kGaussianEntropyTag:
      return "gaussian-entropy";
    case kMsigTag:
      return "msig";
    case kHoughTag:
      return "hough";
    default:
      return core::StrCat("unknown-objective-", tag);
  }
}

std::string LeafName(uint32_t tag) {
  switch (tag) {
    case kClassHistogramTag:
      return "class-histogram";
    case kMeanVectorTag:
      return "mean-vector";
    case kModesTag:
      return "mean-shift-modes";
    default:
      return core::StrCat("unknown-leaf-", tag);
  }
}

ModelInfo ReadModelInfo(const std::filesystem::path& path) {
  const std::string bytes = core::ReadFileToString(path);
  const RawModel raw = DecodeModel(bytes, path.string());
  ModelInfo info;
  info.version = raw.version;
  info.tags = raw.tags;
  info.feature_name = FeatureName(raw.tags.feature);
  info.objective_name = ObjectiveName(raw.tags.objective);
  info.leaf_name = LeafName(raw.tags.leaf);
  info.params_size = raw.params_size;
  info.leaf_size = raw.leaf_size;
  info.metadata = raw.metadata;
  info.file_bytes = bytes.size();
  for (const RawTree& t : raw.trees) {
    ModelInfo::TreeInfo ti;
    ti.nodes = static_cast<int64_t>(t.children.size());
    ti.leaves = raw.leaf_size > 0 ? static_cast<int64_t>(t.leaf_data.size() / raw.leaf_size) : 0;
    // Children come after parents, so one forward pass assigns every depth.
    std::vector<int> depth(t.children.size(), 0);
    for (size_t i = 0; i < t.children.size(); ++i) {
      const int32_t c = t.children[i];
      if (c < 0) continue;
      depth[static_cast<size_t>(c)] = depth[static_cast<size_t>(c) + 1] = depth[i] + 1;
      ti.depth = std::max(ti.depth, depth[i] + 1);
    }
    info.trees.push_back(ti);
  }
  return info;
}

}  // namespace posebench::forest
