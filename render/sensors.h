// Depth-sensor models applied to ideal renders: each is named, parameterised, documented with the
// equation it implements (docs/sensors.md), and deterministic given
// (seed, frame): noise comes from core::Rng streams keyed by frame and image row, so results do
// not depend on the thread count. A sensor renders what it needs itself (a projector view for
// structured light, a second camera for stereo) through the Renderer it is given. Each model is
// one file, render/internal/<name>_sensor.cpp, which lists its options once (OptionTable) for
// both CreateSensor's YAML reading and Parameters().
//
//   ideal      the rendered depth as it is;
//   kinect_v1  structured light: lateral jitter, Nguyen et al. 2012 axial noise, 1/8 px disparity
//              quantisation (d = f b / z, b = 7.5 cm), projector shadow, grazing-angle dropout;
//   tof        time of flight: 0.25 px jitter, z += (0.0005 + 0.001 max(z - 0.5, 0)) N(0, 1),
//              invalid where the 3x3 dilate - erode of depth exceeds 0.8 m (flying pixels);
//   stereo     a rectified RGB pair matched by OpenCV StereoSGBM, disparity converted to metres.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "core/camera.h"
#include "core/config.h"
#include "core/image.h"
#include "core/json.h"
#include "render/renderer.h"

namespace posebench::render {

struct SensorFrame {
  core::Image<float> ideal_depth_m;  // The noiseless render, 0 = no surface.
  core::Image<float> depth_m;        // What the sensor reports, 0 = invalid.
  // Stereo only: the rectified pair (8-bit RGB), SGBM's disparity and the true disparity in
  // pixels (0 = invalid / no surface).
  core::Image<uint8_t> left_rgb;
  core::Image<uint8_t> right_rgb;
  core::Image<float> disparity_px;
  core::Image<float> true_disparity_px;
};

class Sensor {
 public:
  virtual ~Sensor() = default;
  virtual std::string name() const = 0;
  // Every parameter with its value, for meta.json.
  virtual core::Json Parameters() const = 0;
  // Renders the scene of `renderer` from `camera` and applies the model.
  virtual SensorFrame Capture(Renderer& renderer, const core::Camera& camera, uint64_t seed,
                              uint64_t frame) const = 0;

  // The buffers of the camera's own noiseless render that the model reads (depth, and normals
  // for kinect_v1). A caller that renders the view anyway (for RGB, labels) can add these to its
  // request and pass its G-buffer to CaptureFrom, saving the sensor's own render of the view.
  virtual BufferSet IdealBuffers() const;
  // Capture with the camera's noiseless render taken from `ideal` (a G-buffer of `renderer`'s
  // current scene seen from `camera`, holding at least IdealBuffers()) instead of rendering it:
  // the result is byte-identical to Capture's. Renders that the model needs besides (kinect_v1's
  // projector view) are still made. A sensor that renders other views only (stereo) ignores
  // `ideal`. Throws an internal Error when `ideal` lacks a buffer or has another size.
  virtual SensorFrame CaptureFrom(Renderer& renderer, const core::Camera& camera,
                                  const GBuffer& ideal, uint64_t seed, uint64_t frame) const;
};

struct KinectV1Options {
  double baseline_m = 0.075;         // Camera to projector, along the camera's +x.
  double disparity_step_px = 0.125;  // Quantisation of d = f b / z; 0 disables it.
  bool axial_noise = true;           // sigma_z(z, theta), Nguyen et al. 2012.
  bool lateral_noise = true;         // sigma_L(theta) px shifts of the sampling position.
  bool projector_shadow = true;
  double max_incidence_deg = 80.0;  // Dropout beyond this angle between ray and normal.
  double min_depth_m = 0.4;
  double max_depth_m = 4.5;
  double shadow_tolerance_m = 0.01;
  // The matcher's window over the dot pattern (0 or 1 disables it): depth survives where enough
  // of the window's dots are measured and agree; see ApplyDotWindow in
  // render/internal/kinect_v1_sensor.cpp.
  int dot_window_px = 9;                    // On an image this wide; scaled with the width.
  int dot_window_reference_width_px = 640;  // Kinect v1's IR image.
  double dot_density = 0.25;
  double dot_min_valid_fraction = 1.0 / 1.2;  // simkinect's threshold
  double dot_max_spread_px = 0.35;  // RMS disparity residual from a plane fitted to the window.
};

struct TofOptions {
  double pixel_shift_px = 0.25;
  double noise_base_m = 0.0005;
  double noise_slope = 0.001;
  double noise_onset_m = 0.5;
  double flying_pixel_threshold_m = 0.8;
};

struct StereoOptions {
  double baseline_m = 0.3;   // The right camera sits baseline_m along the left's +x.
  int num_disparities = 64;  // SGBM search range, a multiple of 16.
  int min_disparity = 0;
  int block_size = 5;  // Odd; P1 = 8 * 3 * block_size^2, P2 = 32 * 3 * block_size^2.
  int uniqueness_ratio = 15;
  int speckle_window_size = 100;
  int speckle_range = 2;
  int disp12_max_diff = 1;
  bool three_way = true;            // StereoSGBM::MODE_SGBM_3WAY, else MODE_SGBM.
  bool vertex_noise_albedo = true;  // Texture untextured meshes (RenderRequest).
  // Keep only pixels on a rendered surface (segmented stereo depth, as the stereo paper's input):
  // SGBM fills an empty background with arbitrary matches.
  bool mask_background = true;
};

// The sensors' names, in documentation order.
std::vector<std::string> KnownSensors();
// A sensor with the given options (keys as the fields above; a key that is none of them is a
// bad-input Error naming it); config may be null.
std::unique_ptr<Sensor> CreateSensor(std::string_view name,
                                     const core::ConfigNode* config = nullptr);
std::unique_ptr<Sensor> MakeKinectV1Sensor(const KinectV1Options& options = {});
std::unique_ptr<Sensor> MakeTofSensor(const TofOptions& options = {});
std::unique_ptr<Sensor> MakeStereoSensor(const StereoOptions& options = {});

// Nguyen, Izadi, Lovell 2012: axial sigma_z(z, theta) = 0.0012 + 0.0019 (z - 0.4)^2
// + (0.0001 / sqrt(z)) theta^2 / (pi/2 - theta)^2 metres, z in metres, theta in radians.
double KinectAxialSigma(double depth_m, double theta_rad);
// Lateral sigma_L(theta) = 0.8 + 0.035 theta / (pi/2 - theta) pixels.
double KinectLateralSigmaPx(double theta_rad);

}  // namespace posebench::render
