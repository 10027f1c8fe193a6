// Split features: each draws random parameters and computes one response per sample. They hold
// views onto the caller's data (which must outlive them) and are used both to train and, built
// over new data, to evaluate a trained forest. Responses are valid for any parameters Validate
// accepts, so a loaded model cannot read out of bounds.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "core/image.h"
#include "core/rng.h"

namespace posebench::forest {

enum FeatureTag : uint32_t {
  kAxisAlignedTag = 1,
  kDepthComparisonTag = 2,
  kRectangleTag = 3,
};

// (d) Axis-aligned splits on dense vectors stored column-major: values[f * num_samples + s], so
// the responses of one feature over a node's samples read one column.
class AxisAlignedFeature {
 public:
  static constexpr uint32_t kTag = kAxisAlignedTag;
  struct Params {
    uint32_t index = 0;
  };
  AxisAlignedFeature(std::span<const float> columns, int64_t num_samples, int num_features);
  Params Draw(core::Rng& rng) const { return {rng.UniformInt(static_cast<uint32_t>(dims_))}; }
  float Response(const Params& p, uint32_t sample) const {
    return columns_[static_cast<size_t>(p.index) * static_cast<size_t>(n_) + sample];
  }
  bool Validate(const Params& p) const { return p.index < static_cast<uint32_t>(dims_); }
  int num_features() const { return dims_; }

 private:
  std::span<const float> columns_;
  int64_t n_;
  int dims_;
};

// Row-major samples x features to the column-major layout AxisAlignedFeature reads.
std::vector<float> ToColumnMajor(std::span<const float> rows, int64_t num_samples,
                                 int num_features);

// A pixel of one image in a set of images: the "image samples" depth features index.
struct PixelSample {
  uint32_t image = 0;
  uint16_t x = 0;
  uint16_t y = 0;
};

// Depth images (metres; <= 0 or non-finite means no surface) and the sample pixels on them.
struct DepthImageSamples {
  std::vector<core::ImageView<const float>> depth_m;
  std::vector<PixelSample> pixels;
};

// (a) Shotton et al. 2011 depth comparison, f = d(x + u / d(x)) - d(x + v / d(x)): offsets u, v
// are in pixel * metres, so dividing by the depth at x makes the response depth invariant. Probes
// off the image or on background read background_depth_m.
class DepthComparisonFeature {
 public:
  static constexpr uint32_t kTag = kDepthComparisonTag;
  struct Params {
    float u_x = 0, u_y = 0, v_x = 0, v_y = 0;  // pixel * metres
  };
  struct Options {
    float max_offset_px_m = 120.0f;  // Offsets uniform in [-max, max]^2 (Shotton: ~130 px m).
    float background_depth_m = 1000.0f;
    float unary_probability = 0.0f;  // Chance v = 0 (a unary feature d(x + u/d) - d(x)).
  };
  DepthComparisonFeature(const DepthImageSamples& samples, Options options);
  explicit DepthComparisonFeature(const DepthImageSamples& samples)
      : DepthComparisonFeature(samples, Options{}) {}
  Params Draw(core::Rng& rng) const;
  float Response(const Params& p, uint32_t sample) const {
    const PixelSample& px = samples_->pixels[sample];
    const core::ImageView<const float>& image = samples_->depth_m[px.image];
    const float inv_d = inv_depth_[sample];
    return Probe(image, px, p.u_x * inv_d, p.u_y * inv_d) -
           Probe(image, px, p.v_x * inv_d, p.v_y * inv_d);
  }
  bool Validate(const Params& p) const {
    return std::isfinite(p.u_x) && std::isfinite(p.u_y) && std::isfinite(p.v_x) &&
           std::isfinite(p.v_y);
  }
  // out[i] = Response(p, samples[i]), bit for bit, from per-sample records laid out for one pass
  // (the trainer's hot loop).
  void Responses(const Params& p, std::span<const uint32_t> samples, float* out) const;
  // out[q * samples.size() + i] = Response(params[q], samples[i]), bit for bit, sample by
  // sample: one sample's probes of all the candidates fall near it, in cache lines they share.
  void ResponsesBlock(std::span<const Params> params, std::span<const uint32_t> samples,
                      float* out) const;

 private:
  float Probe(const core::ImageView<const float>& image, const PixelSample& px, float dx,
              float dy) const {
    // Clamped before the integer conversion so that any offset is defined behaviour.
    const float fx = std::clamp(static_cast<float>(px.x) + dx, -1.0f, 65536.0f);
    const float fy = std::clamp(static_cast<float>(px.y) + dy, -1.0f, 65536.0f);
    const int x = static_cast<int>(fx + 0.5f);
    const int y = static_cast<int>(fy + 0.5f);
    if (fx < -0.5f || fy < -0.5f || x >= image.width() || y >= image.height())
      return options_.background_depth_m;
    const float d = image.data()[y * image.row_stride() + x];
    return d > 0.0f && d < options_.background_depth_m ? d : options_.background_depth_m;
  }

  // Per sample: its pixel as floats, 1 / d(x), its image, and that image's surface box (as in
  // ImageRecord, the offset in 32 bits), contiguous for Responses; 32 bytes, so four samples'
  // records are two 4 x 4 transposes for the SIMD pass of ResponsesBlock.
  struct SampleRecord {
    float x, y, inv_d;
    int32_t x0, y0, width, height;
    uint32_t image;
  };
  static_assert(sizeof(SampleRecord) == 32);
  // Responses reads each image's surface box only (the smallest box holding every pixel that is
  // not background), copied contiguously into crops_ as the values Probe returns (background for
  // no surface), followed by one background cell that every probe outside a box reads: the boxes
  // of all images are a fraction of the images' memory.
  struct ImageRecord {
    size_t offset;      // The box's top-left pixel in crops_.
    int x0, y0;         // The box's top-left corner in the image.
    int width, height;  // The box's size (0 x 0 for an image without surface).
  };

  const DepthImageSamples* samples_;
  Options options_;
  std::vector<float> inv_depth_;  // 1 / d(x) per sample (background: 1 / background_depth_m).
  std::vector<SampleRecord> records_;
  std::vector<ImageRecord> images_;
  std::vector<float> crops_;
  // Box offsets in 32 bits per image (valid when crops_ has < 2^31 cells: lanes_ok_).
  std::vector<uint32_t> offsets32_;
  bool lanes_ok_ = false;
};

// Per-channel integral images (summed-area tables, doubles) of multi-channel float images.
class IntegralChannels {
 public:
  explicit IntegralChannels(core::ImageView<const float> channels);
  int width() const { return width_; }
  int height() const { return height_; }
  int channels() const { return channels_; }
  // Mean of channel c over [x0, x1) x [y0, y1), clipped to the image; 0 if the clip is empty.
  double RectMean(int c, int x0, int y0, int x1, int y1) const;

 private:
  double At(int x, int y, int c) const {
    return sums_[(static_cast<size_t>(y) * (width_ + 1) + x) * channels_ + c];
  }
  int width_ = 0, height_ = 0, channels_ = 0;
  std::vector<double> sums_;  // (height + 1) x (width + 1) x channels.
};

// Patch centres on a set of channel images.
struct PatchSamples {
  std::vector<const IntegralChannels*> images;
  std::vector<PixelSample> pixels;
};

// (c) Hough paper Eq. 1: difference of the means of two rectangles R1, R2 inside a patch around
// the sample, in one channel g: (1/|R1|) sum_R1 J^g - (1/|R2|) sum_R2 J^g, via integral images.
class RectangleFeature {
 public:
  static constexpr uint32_t kTag = kRectangleTag;
  struct Params {
    int32_t channel = 0;
    int16_t r1[4] = {0, 0, 1, 1};  // x, y relative to the patch centre, then width, height.
    int16_t r2[4] = {0, 0, 1, 1};
  };
  struct Options {
    int patch_size = 16;    // Rectangles lie inside a patch_size square centred on the sample.
    int max_rect_size = 8;  // Rectangle sides in [1, max_rect_size].
  };
  RectangleFeature(const PatchSamples& samples, int num_channels, Options options);
  Params Draw(core::Rng& rng) const;
  float Response(const Params& p, uint32_t sample) const {
    const PixelSample& px = samples_->pixels[sample];
    const IntegralChannels& img = *samples_->images[px.image];
    const int x = px.x, y = px.y;
    return static_cast<float>(img.RectMean(p.channel, x + p.r1[0], y + p.r1[1],
                                           x + p.r1[0] + p.r1[2], y + p.r1[1] + p.r1[3]) -
                              img.RectMean(p.channel, x + p.r2[0], y + p.r2[1],
                                           x + p.r2[0] + p.r2[2], y + p.r2[1] + p.r2[3]));
  }
  bool Validate(const Params& p) const;

 private:
  const PatchSamples* samples_;
  int num_channels_;
  Options options_;
};

// The Hough paper's RGB-D patch channels from an RGB image (floats in [0, 1]) and depth (metres):
// depth, CIE L, a, b, first and second order x / y derivatives of L, the 8-neighbour LBP code of
// L, and 9 unsigned HoG orientation bins of L's gradient magnitude: kRgbdChannels channels.
constexpr int kRgbdChannels = 18;
core::Image<float> ComputeRgbdChannels(core::ImageView<const float> rgb,
                                       core::ImageView<const float> depth_m);

// (b) Stereo paper Eq. 1, the grid feature: the foreground's bounding box is cut into
// rows x cols cells; each cell's median point (x, y, z) is computed (empty cells get
// empty_value); pixel k's feature is (x_k - x_c, y_k - y_c, z_k - z_c) for every cell c, a dense
// vector of 3 * rows * cols values split axis-aligned. points: 3 channels per pixel (the paper
// uses image x, y and depth z; camera coordinates in metres work too); mask: non-zero on the
// foreground. Returns pixels.size() x (3 * rows * cols), row-major.
std::vector<float> ComputeGridFeatures(core::ImageView<const float> points,
                                       core::ImageView<const uint8_t> mask,
                                       std::span<const PixelSample> pixels, int rows, int cols,
                                       float empty_value = 1000.0f);

}  // namespace posebench::forest
