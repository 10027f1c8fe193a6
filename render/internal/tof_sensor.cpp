// The "tof" sensor (time of flight): 0.25 px lateral jitter, axial noise
// z += (noise_base_m + noise_slope max(z - noise_onset_m, 0)) N(0, 1), and no depth where the 3x3
// dilate - erode of the jittered depth exceeds flying_pixel_threshold_m (flying pixels).
#include <algorithm>
#include <memory>
#include <utility>

#include "core/thread_pool.h"
#include "render/internal/sensor_factories.h"
#include "render/internal/sensor_options.h"
#include "render/internal/sensor_support.h"

namespace posebench::render {
namespace internal {

template <>
struct OptionTable<TofOptions> {
  template <typename O, typename F>
  static void ForEach(O& o, F&& f) {
    f("pixel_shift_px", o.pixel_shift_px);
    f("noise_base_m", o.noise_base_m);
    f("noise_slope", o.noise_slope);
    f("noise_onset_m", o.noise_onset_m);
    f("flying_pixel_threshold_m", o.flying_pixel_threshold_m);
  }
};

namespace {

// std::lround (halves away from zero) for |v| < 2^31, without the libm call: v - trunc(v) is
// exact in binary floating point, so the comparison with 0.5 decides as lround does.
inline int RoundHalfAway(double v) {
  const int t = static_cast<int>(v);
  const double fraction = v - static_cast<double>(t);
  return t + (fraction >= 0.5) - (fraction <= -0.5);
}

// Nearest pixel to (x + dx, y + dy), clamped onto the image (dx, dy are noise of a few pixels;
// larger offsets are clamped before rounding, which lands on the same border pixel).
inline float LookUp(const core::Image<float>& image, int x, int y, double dx, double dy) {
  const double u = std::clamp(x + dx, -1.0, static_cast<double>(image.width()));
  const double v = std::clamp(y + dy, -1.0, static_cast<double>(image.height()));
  const int sx = std::clamp(RoundHalfAway(u), 0, image.width() - 1);
  const int sy = std::clamp(RoundHalfAway(v), 0, image.height() - 1);
  return image(sx, sy);
}

class TofSensor final : public Sensor {
 public:
  explicit TofSensor(const TofOptions& o) : o_(o) {}
  std::string name() const override { return "tof"; }
  core::Json Parameters() const override { return RecordOptions(o_); }
  SensorFrame Capture(Renderer& renderer, const core::Camera& camera, uint64_t seed,
                      uint64_t frame) const override {
    core::Image<float> ideal = std::move(RenderIdeal(renderer, camera, false).depth_m);
    SensorFrame out = Model(camera, ideal, seed, frame);
    out.ideal_depth_m = std::move(ideal);
    return out;
  }
  SensorFrame CaptureFrom(Renderer& /*renderer*/, const core::Camera& camera, const GBuffer& ideal,
                          uint64_t seed, uint64_t frame) const override {
    CheckIdeal(ideal, camera, false, name());
    SensorFrame out = Model(camera, ideal.depth_m, seed, frame);
    out.ideal_depth_m = ideal.depth_m.Clone();
    return out;
  }

 private:
  // The model on the camera's noiseless depth; leaves SensorFrame::ideal_depth_m to the caller.
  SensorFrame Model(const core::Camera& camera, const core::Image<float>& ideal, uint64_t seed,
                    uint64_t frame) const {
    const core::PinholeIntrinsics& k = camera.intrinsics;
    core::Image<float> depth(k.width, k.height);
    core::ParallelFor(0, k.height, 8, [&](int64_t begin, int64_t end) {
      for (auto y = static_cast<int>(begin); y < end; ++y) {
        core::Rng rng = RowRng(seed, frame, 2, y);
        for (int x = 0; x < k.width; ++x) {
          const double n_dx = rng.Normal();
          const double n_dy = rng.Normal();
          const double n_z = rng.Normal();
          double z = LookUp(ideal, x, y, o_.pixel_shift_px * n_dx, o_.pixel_shift_px * n_dy);
          if (z > 0.0) {
            z += (o_.noise_base_m + o_.noise_slope * std::max(z - o_.noise_onset_m, 0.0)) * n_z;
          }
          depth(x, y) = static_cast<float>(std::max(z, 0.0));
        }
      }
    });
    // Flying pixels: where the 3x3 neighbourhood of the shifted depth spans more than the
    // threshold (dilate - erode), the sensor mixes surfaces and reports nothing.
    core::Image<float> out_depth(k.width, k.height);
    core::ParallelFor(0, k.height, 8, [&](int64_t begin, int64_t end) {
      for (auto y = static_cast<int>(begin); y < end; ++y) {
        for (int x = 0; x < k.width; ++x) {
          float lo = depth(x, y);
          float hi = lo;
          for (int dy = -1; dy <= 1; ++dy) {
            for (int dx = -1; dx <= 1; ++dx) {
              const int sx = std::clamp(x + dx, 0, k.width - 1);
              const int sy = std::clamp(y + dy, 0, k.height - 1);
              lo = std::min(lo, depth(sx, sy));
              hi = std::max(hi, depth(sx, sy));
            }
          }
          out_depth(x, y) = hi - lo > o_.flying_pixel_threshold_m ? 0.0f : depth(x, y);
        }
      }
    });
    SensorFrame out;
    out.depth_m = std::move(out_depth);
    return out;
  }

  TofOptions o_;
};

}  // namespace

std::unique_ptr<Sensor> CreateTofSensor(const core::ConfigNode& config) {
  return MakeTofSensor(ReadOptions<TofOptions>(config));
}

}  // namespace internal

std::unique_ptr<Sensor> MakeTofSensor(const TofOptions& options) {
  return std::make_unique<internal::TofSensor>(options);
}

}  // namespace posebench::render
