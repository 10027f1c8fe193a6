#include "scenes/generators.h"

#include "core/error.h"
#include "core/strings.h"
#include "scenes/human_depth.h"
#include "scenes/human_stereo.h"
#include "scenes/object_rgbd.h"
#include "scenes/skeleton_pairs.h"

namespace posebench::scenes {

const std::vector<DatasetKindInfo>& DatasetKinds() {
  static const std::vector<DatasetKindInfo> kinds = {
      // Each kind adds its entry here: {"name", "summary", &CreateNameGenerator}.
      {"human_depth",
       "bodies seen by a depth sensor: depth, 31 parts, MSIG correspondences, joints",
       &CreateHumanDepthGenerator},
      {"human_stereo",
       "clothed bodies seen by a stereo rig: RGB pair, SGBM and true disparity, masks",
       &CreateHumanStereoGenerator},
      {"object_rgbd", "tabletop RGB-D scenes of zoo objects in the BOP layout (Hough-forest paper)",
       &CreateObjectRgbdGenerator},
      {"skeleton_pairs",
       "(estimated, ground-truth) 20-joint skeleton pairs over mocap sequences (pose correction)",
       &CreateSkeletonPairsGenerator},
  };
  return kinds;
}

namespace {

class ConfiguredGenerator final : public FrameGenerator {
 public:
  ConfiguredGenerator(GeneratorContext context, std::string resolved_yaml,
                      std::unique_ptr<KindGenerator> kind)
      : context_(std::move(context)),
        resolved_yaml_(std::move(resolved_yaml)),
        kind_(std::move(kind)) {}

  std::string kind() const override { return context_.kind; }
  uint64_t seed() const override { return context_.seed; }
  std::string ResolvedConfigYaml() const override { return resolved_yaml_; }
  std::vector<OutputFile> DatasetFiles() const override { return kind_->DatasetFiles(); }
  std::vector<OutputFile> GenerateFrame(int64_t frame) const override {
    return kind_->GenerateFrame(frame);
  }

 private:
  GeneratorContext context_;
  std::string resolved_yaml_;
  std::unique_ptr<KindGenerator> kind_;
};

LoadedGenerator Load(core::ConfigNode root, const std::filesystem::path& config_path,
                     std::optional<int64_t> frames_override) {
  GeneratorConfig config(std::move(root));
  std::vector<std::string> names;
  for (const auto& kind : DatasetKinds()) names.push_back(kind.name);
  if (!config.node().Has("kind")) {
    throw core::Error::BadInput(config.Where("kind"),
                                core::StrCat("missing; one of: ", core::StrJoin(names, ", ")));
  }
  GeneratorContext context;
  context.kind = config.GetChoice("kind", "", names);
  context.seed = config.Get<uint64_t>("seed", 1);
  const int64_t file_frames = config.node().GetInRange<int64_t>("frames", 16, 1, int64_t{1} << 40);
  context.frames = frames_override.value_or(file_frames);
  if (context.frames < 1) {
    throw core::Error::BadInput("--frames", core::StrCat("must be >= 1, got ", context.frames));
  }
  config.Record("frames", core::Json(context.frames));
  context.config_path = config_path;

  const DatasetKindInfo* info = nullptr;
  for (const auto& kind : DatasetKinds()) {
    if (kind.name == context.kind) info = &kind;
  }
  POSEBENCH_CHECK(info != nullptr && info->create != nullptr);
  std::unique_ptr<KindGenerator> kind = info->create(config, context);
  config.RejectUnknownKeys();

  LoadedGenerator loaded;
  loaded.frames = context.frames;
  loaded.generator = std::make_unique<ConfiguredGenerator>(std::move(context),
                                                           config.ResolvedYaml(), std::move(kind));
  return loaded;
}

}  // namespace

LoadedGenerator LoadGenerator(const std::filesystem::path& config_path,
                              std::optional<int64_t> frames_override) {
  return Load(core::LoadYamlConfig(config_path), config_path, frames_override);
}

LoadedGenerator LoadGeneratorFromText(std::string_view yaml, std::string_view source_name,
                                      std::optional<int64_t> frames_override) {
  return Load(core::ParseYamlConfig(yaml, source_name), std::filesystem::path(source_name),
              frames_override);
}

}  // namespace posebench::scenes
