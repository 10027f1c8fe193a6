// The sensor models behind CreateSensor, one file each (ideal_sensor.cpp, kinect_v1_sensor.cpp,
// tof_sensor.cpp, stereo_sensor.cpp): each reads its options from a config node through its
// OptionTable (sensor_options.h) and validates them as its Make*Sensor does.
#pragma once

#include <memory>

#include "core/config.h"
#include "render/sensors.h"

namespace posebench::render::internal {

std::unique_ptr<Sensor> CreateIdealSensor(const core::ConfigNode& config);
std::unique_ptr<Sensor> CreateKinectV1Sensor(const core::ConfigNode& config);
std::unique_ptr<Sensor> CreateTofSensor(const core::ConfigNode& config);
std::unique_ptr<Sensor> CreateStereoSensor(const core::ConfigNode& config);

}  // namespace posebench::render::internal
