// The "ideal" sensor: reports the rendered depth as it is.
#include <memory>
#include <utility>

#include "render/internal/sensor_factories.h"
#include "render/internal/sensor_support.h"

namespace posebench::render::internal {
namespace {

class IdealSensor final : public Sensor {
 public:
  std::string name() const override { return "ideal"; }
  core::Json Parameters() const override { return core::Json::object(); }
  SensorFrame Capture(Renderer& renderer, const core::Camera& camera, uint64_t /*seed*/,
                      uint64_t /*frame*/) const override {
    SensorFrame out;
    out.ideal_depth_m = std::move(RenderIdeal(renderer, camera, false).depth_m);
    out.depth_m = out.ideal_depth_m.Clone();
    return out;
  }
  SensorFrame CaptureFrom(Renderer& /*renderer*/, const core::Camera& camera, const GBuffer& ideal,
                          uint64_t /*seed*/, uint64_t /*frame*/) const override {
    CheckIdeal(ideal, camera, false, name());
    SensorFrame out;
    out.ideal_depth_m = ideal.depth_m.Clone();
    out.depth_m = ideal.depth_m.Clone();
    return out;
  }
};

}  // namespace

std::unique_ptr<Sensor> CreateIdealSensor(const core::ConfigNode& /*config*/) {
  return std::make_unique<IdealSensor>();
}

}  // namespace posebench::render::internal
