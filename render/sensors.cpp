#include "render/sensors.h"

#include <array>

#include "core/error.h"
#include "core/strings.h"
#include "render/internal/sensor_factories.h"

namespace posebench::render {
namespace {

struct SensorEntry {
  const char* name;
  std::unique_ptr<Sensor> (*create)(const core::ConfigNode& config);
};

// Every sensor, in documentation order.
constexpr std::array kSensors = {
    SensorEntry{"ideal", internal::CreateIdealSensor},
    SensorEntry{"kinect_v1", internal::CreateKinectV1Sensor},
    SensorEntry{"tof", internal::CreateTofSensor},
    SensorEntry{"stereo", internal::CreateStereoSensor},
};

}  // namespace

BufferSet Sensor::IdealBuffers() const {
  BufferSet buffers;
  buffers.triangle_id = false;
  return buffers;
}

SensorFrame Sensor::CaptureFrom(Renderer& renderer, const core::Camera& camera,
                                const GBuffer& /*ideal*/, uint64_t seed, uint64_t frame) const {
  return Capture(renderer, camera, seed, frame);
}

std::vector<std::string> KnownSensors() {
  std::vector<std::string> names;
  for (const SensorEntry& entry : kSensors) names.emplace_back(entry.name);
  return names;
}

std::unique_ptr<Sensor> CreateSensor(std::string_view name, const core::ConfigNode* config) {
  const core::ConfigNode empty = core::ParseYamlConfig("{}", "sensor");
  const core::ConfigNode& c = config != nullptr ? *config : empty;
  for (const SensorEntry& entry : kSensors) {
    if (name != entry.name) continue;
    std::unique_ptr<Sensor> sensor = entry.create(c);
    c.RejectUnknownKeys();
    return sensor;
  }
  throw core::Error::BadInput(
      core::StrCat("sensor '", name, "'"),
      core::StrCat("unknown; choose one of ", core::StrJoin(KnownSensors(), ", ")));
}

}  // namespace posebench::render
