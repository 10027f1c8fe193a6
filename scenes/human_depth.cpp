#include "scenes/human_depth.h"

#include <memory>
#include <string>
#include <vector>

#include "core/json.h"
#include "render/sensors.h"
#include "scenes/human_dataset.h"
#include "scenes/human_scene.h"

namespace posebench::scenes {
namespace {

class HumanDepthGenerator final : public KindGenerator {
 public:
  HumanDepthGenerator(const HumanSceneOptions& options, uint64_t seed,
                      std::unique_ptr<render::Sensor> sensor)
      : scene_(options, seed), sensor_(std::move(sensor)) {}

  std::vector<OutputFile> DatasetFiles() const override {
    core::Json j = scene_.DatasetJson("human_depth");
    j["sensor"] = sensor_->name();
    j["sensor_parameters"] = sensor_->Parameters();
    j["gt_depth_file"] = sensor_->name() != "ideal";
    return {{std::string(kHumanDatasetJson), j.dump(2) + "\n"}};
  }

  std::vector<OutputFile> GenerateFrame(int64_t frame) const override {
    const HumanFrameDraw draw = scene_.Draw(frame);
    HumanScene::ThreadRenderer& slot = scene_.RendererForThisThread(/*set_scene=*/true);
    std::unique_lock lock(slot.mutex);
    render::Renderer& renderer = *slot.renderer;
    renderer.UpdatePositions(0, draw.vertices_world);
    for (int b = 0; b < scene_.options().clutter_max_boxes; ++b) {
      renderer.UpdatePositions(scene_.first_box_mesh() + static_cast<size_t>(b),
                               scene_.BoxPositions(draw, b));
    }
    renderer.Render(draw.camera, scene_.LabelRequest(), slot.gbuffer);
    const HumanLabels labels = scene_.Label(draw, slot.gbuffer);
    const bool ideal = sensor_->name() == "ideal";
    core::Image<float> depth_m = ideal
                                     ? labels.gt_depth_m.Clone()
                                     : std::move(sensor_
                                                     ->Capture(renderer, draw.camera, scene_.seed(),
                                                               static_cast<uint64_t>(frame))
                                                     .depth_m);
    lock.unlock();

    std::vector<OutputFile> files;
    files.push_back({HumanFramePath(frame, "depth.exr"), scene_.EncodeFloatExr(depth_m, "Y")});
    files.push_back({HumanFramePath(frame, "depth.png"), scene_.EncodeDepthPngMm(depth_m)});
    if (!ideal) {
      files.push_back(
          {HumanFramePath(frame, "gt_depth.exr"), scene_.EncodeFloatExr(labels.gt_depth_m, "Y")});
    }
    files.push_back({HumanFramePath(frame, "parts.png"), scene_.EncodeLabelPng(labels.parts)});
    files.push_back({HumanFramePath(frame, "mask.png"), scene_.EncodeLabelPng(labels.mask)});
    if (scene_.options().correspondences) {
      files.push_back(
          {HumanFramePath(frame, "correspondences.exr"), scene_.EncodeCorrespondenceExr(labels)});
    }
    files.push_back({HumanFramePath(frame, "frame.json"),
                     scene_.FrameJson(frame, draw, labels).dump(1) + "\n"});
    return files;
  }

 private:
  HumanScene scene_;
  std::unique_ptr<render::Sensor> sensor_;
};

}  // namespace

std::unique_ptr<KindGenerator> CreateHumanDepthGenerator(GeneratorConfig& config,
                                                         const GeneratorContext& context) {
  const HumanSceneOptions options = ReadHumanSceneOptions(config);
  const std::string model =
      config.GetChoice("sensor.model", "ideal", {"ideal", "kinect_v1", "tof"});
  const core::ConfigNode parameters = config.node().Child("sensor").Child("parameters");
  std::unique_ptr<render::Sensor> sensor = render::CreateSensor(model, &parameters);
  config.Record("sensor.parameters", sensor->Parameters());
  // Every key is known now: refuse a bad config before the body loads.
  config.RejectUnknownKeys();
  return std::make_unique<HumanDepthGenerator>(options, context.seed, std::move(sensor));
}

}  // namespace posebench::scenes
