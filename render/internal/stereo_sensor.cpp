// The "stereo" sensor: a rectified RGB pair rendered baseline_m apart, matched by OpenCV's
// StereoSGBM, disparity converted to metres (z = f b / d).
#include <memory>
#include <utility>

#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "core/error.h"
#include "render/internal/sensor_factories.h"
#include "render/internal/sensor_options.h"

namespace posebench::render {
namespace internal {

template <>
struct OptionTable<StereoOptions> {
  // Recorded as the StereoSGBM mode it selects.
  static core::Json SgbmMode(const bool& three_way) {
    return three_way ? "MODE_SGBM_3WAY" : "MODE_SGBM";
  }
  template <typename O, typename F>
  static void ForEach(O& o, F&& f) {
    f("baseline_m", o.baseline_m);
    f("num_disparities", o.num_disparities);
    f("min_disparity", o.min_disparity);
    f("block_size", o.block_size);
    f("uniqueness_ratio", o.uniqueness_ratio);
    f("speckle_window_size", o.speckle_window_size);
    f("speckle_range", o.speckle_range);
    f("disp12_max_diff", o.disp12_max_diff);
    f("three_way", o.three_way, RecordedAs<bool>{"mode", &SgbmMode});
    f("vertex_noise_albedo", o.vertex_noise_albedo);
    f("mask_background", o.mask_background);
  }
};

namespace {

class StereoSensor final : public Sensor {
 public:
  explicit StereoSensor(const StereoOptions& o) : o_(o) {
    if (!(o.baseline_m > 0) || o.num_disparities <= 0 || o.num_disparities % 16 != 0 ||
        o.block_size < 1 || o.block_size % 2 == 0) {
      throw core::Error::BadInput("sensor stereo",
                                  "needs baseline_m > 0, num_disparities a "
                                  "positive multiple of 16 and an odd block_size");
    }
  }
  std::string name() const override { return "stereo"; }
  core::Json Parameters() const override {
    core::Json parameters = RecordOptions(o_);
    parameters["p1"] = P1();
    parameters["p2"] = P2();
    return parameters;
  }

  SensorFrame Capture(Renderer& renderer, const core::Camera& camera, uint64_t /*seed*/,
                      uint64_t /*frame*/) const override {
    const core::PinholeIntrinsics& k = camera.intrinsics;
    core::StereoRig rig{k, o_.baseline_m, camera.T_world_from_camera};
    RenderRequest request;
    request.buffers.triangle_id = false;
    request.buffers.rgb = true;
    request.vertex_noise_albedo = o_.vertex_noise_albedo;
    request.light.ambient = 0.5;
    GBuffer left;
    GBuffer right;
    renderer.Render(rig.Left(), request, left);
    request.buffers.depth = false;
    renderer.Render(rig.Right(), request, right);

    cv::Mat left_grey;
    cv::Mat right_grey;
    cv::cvtColor(cv::Mat(k.height, k.width, CV_8UC3, left.rgb.data()), left_grey,
                 cv::COLOR_RGB2GRAY);
    cv::cvtColor(cv::Mat(k.height, k.width, CV_8UC3, right.rgb.data()), right_grey,
                 cv::COLOR_RGB2GRAY);
    cv::Ptr<cv::StereoSGBM> sgbm = cv::StereoSGBM::create(
        o_.min_disparity, o_.num_disparities, o_.block_size, P1(), P2(), o_.disp12_max_diff, 0,
        o_.uniqueness_ratio, o_.speckle_window_size, o_.speckle_range,
        o_.three_way ? cv::StereoSGBM::MODE_SGBM_3WAY : cv::StereoSGBM::MODE_SGBM);
    cv::Mat disparity_fixed;  // CV_16S, 1/16 px.
    sgbm->compute(left_grey, right_grey, disparity_fixed);

    SensorFrame out;
    out.disparity_px = core::Image<float>(k.width, k.height);
    out.true_disparity_px = core::Image<float>(k.width, k.height);
    out.depth_m = core::Image<float>(k.width, k.height);
    const double fb = k.fx * o_.baseline_m;
    for (int y = 0; y < k.height; ++y) {
      const auto* row = disparity_fixed.ptr<int16_t>(y);
      for (int x = 0; x < k.width; ++x) {
        // Metric depth straight from SGBM's fixed-point disparity: no normalisation on the way.
        const double d = row[x] / 16.0;
        const float z = left.depth_m(x, y);
        const bool valid =
            row[x] > 0 && d >= o_.min_disparity && !(o_.mask_background && z <= 0.0f);
        out.disparity_px(x, y) = valid ? static_cast<float>(d) : 0.0f;
        out.depth_m(x, y) = valid ? static_cast<float>(fb / d) : 0.0f;
        out.true_disparity_px(x, y) = z > 0.0f ? static_cast<float>(fb / z) : 0.0f;
      }
    }
    out.ideal_depth_m = std::move(left.depth_m);
    out.left_rgb = std::move(left.rgb);
    out.right_rgb = std::move(right.rgb);
    return out;
  }

 private:
  int P1() const { return 8 * 3 * o_.block_size * o_.block_size; }
  int P2() const { return 32 * 3 * o_.block_size * o_.block_size; }
  StereoOptions o_;
};

}  // namespace

std::unique_ptr<Sensor> CreateStereoSensor(const core::ConfigNode& config) {
  return MakeStereoSensor(ReadOptions<StereoOptions>(config));
}

}  // namespace internal

std::unique_ptr<Sensor> MakeStereoSensor(const StereoOptions& options) {
  return std::make_unique<internal::StereoSensor>(options);
}

}  // namespace posebench::render
