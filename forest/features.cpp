#include "forest/features.h"

#include <array>
#include <numbers>

#if defined(__SSE2__) && defined(__x86_64__)
#include <emmintrin.h>
#include <xmmintrin.h>
#endif

#include "core/error.h"

namespace posebench::forest {

AxisAlignedFeature::AxisAlignedFeature(std::span<const float> columns, int64_t num_samples,
                                       int num_features)
    : columns_(columns), n_(num_samples), dims_(num_features) {
  if (num_features < 1) throw core::Error::BadInput("forest.num_features", "must be >= 1");
  if (columns.size() != static_cast<size_t>(num_samples) * static_cast<size_t>(num_features))
    throw core::Error::BadInput("forest.features", "must hold num_samples x num_features values");
}

std::vector<float> ToColumnMajor(std::span<const float> rows, int64_t num_samples,
                                 int num_features) {
  std::vector<float> columns(rows.size());
  for (int64_t s = 0; s < num_samples; ++s)
    for (int f = 0; f < num_features; ++f)
      columns[static_cast<size_t>(f) * static_cast<size_t>(num_samples) + static_cast<size_t>(s)] =
          rows[static_cast<size_t>(s) * static_cast<size_t>(num_features) + static_cast<size_t>(f)];
  return columns;
}

DepthComparisonFeature::DepthComparisonFeature(const DepthImageSamples& samples, Options options)
    : samples_(&samples), options_(options) {
  if (!(options.background_depth_m > 0.0f))
    throw core::Error::BadInput("forest.background_depth_m", "must be positive");
  inv_depth_.assign(samples.pixels.size(), 0.0f);
  for (size_t i = 0; i < samples.pixels.size(); ++i) {
    const PixelSample& px = samples.pixels[i];
    if (px.image >= samples.depth_m.size() || !samples.depth_m[px.image].Contains(px.x, px.y))
      throw core::Error::BadInput("forest.samples", "sample pixel outside its image");
    const float d = samples.depth_m[px.image](px.x, px.y);
    inv_depth_[i] =
        1.0f / (d > 0.0f && d < options.background_depth_m ? d : options.background_depth_m);
  }
  const float background = options.background_depth_m;
  auto surface = [background](float d) { return d > 0.0f && d < background; };
  std::vector<std::array<int, 4>> boxes;  // x0, y0, width, height per image.
  size_t crop_size = 0;
  for (const core::ImageView<const float>& image : samples.depth_m) {
    int x0 = image.width(), y0 = image.height(), x1 = -1, y1 = -1;
    for (int y = 0; y < image.height(); ++y)
      for (int x = 0; x < image.width(); ++x)
        if (surface(image(x, y))) {
          x0 = std::min(x0, x);
          x1 = std::max(x1, x);
          y0 = std::min(y0, y);
          y1 = std::max(y1, y);
        }
    if (x1 < 0) {  // No surface: an empty box.
      x0 = y0 = 0;
      x1 = y1 = -1;
    }
    boxes.push_back({x0, y0, x1 - x0 + 1, y1 - y0 + 1});
    crop_size += static_cast<size_t>(x1 - x0 + 1) * static_cast<size_t>(y1 - y0 + 1);
  }
  crops_.resize(crop_size + 1, background);  // The last cell: background for every probe outside.
  size_t offset = 0;
  for (size_t i = 0; i < boxes.size(); ++i) {
    const auto [x0, y0, w, h] = boxes[i];
    const core::ImageView<const float>& image = samples.depth_m[i];
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x)
        crops_[offset + static_cast<size_t>(y) * static_cast<size_t>(w) + static_cast<size_t>(x)] =
            surface(image(x0 + x, y0 + y)) ? image(x0 + x, y0 + y) : background;
    images_.push_back({offset, x0, y0, w, h});
    offset += static_cast<size_t>(w) * static_cast<size_t>(h);
  }
  records_.resize(samples.pixels.size());
  for (size_t i = 0; i < samples.pixels.size(); ++i) {
    const PixelSample& px = samples.pixels[i];
    const ImageRecord& box = images_[px.image];
    records_[i] = {static_cast<float>(px.x),
                   static_cast<float>(px.y),
                   inv_depth_[i],
                   box.x0,
                   box.y0,
                   box.width,
                   box.height,
                   px.image};
  }
  lanes_ok_ = crops_.size() < (size_t{1} << 31);
  if (lanes_ok_)
    for (const ImageRecord& box : images_) offsets32_.push_back(static_cast<uint32_t>(box.offset));
}

namespace {

// The probe of Responses and ResponsesBlock: the same float operations as Probe, so the responses
// are bit-identical to Response. No branch depends on the data: a probe outside the surface box
// reads the background cell at the end of the crops, and the crops hold what Probe returns for
// each pixel, so every probe is one load and the loads of many samples overlap (mispredicted
// bounds and background branches used to serialise them).
inline float CropProbe(const float* crops, size_t background_cell, size_t offset, int x0, int y0,
                       int width, int height, float px, float py, float dx, float dy) {
  // std::clamp written as max then min (the same values), which compile to minss / maxss.
  const float fx = std::min(std::max(px + dx, -1.0f), 65536.0f);
  const float fy = std::min(std::max(py + dy, -1.0f), 65536.0f);
  // x, y as Probe computes them, then relative to the surface box: every pixel outside it is
  // background, so the box test replaces Probe's image bounds test.
  const int x = static_cast<int>(fx + 0.5f) - x0;
  const int y = static_cast<int>(fy + 0.5f) - y0;
  const bool inside = !(fx < -0.5f) & !(fy < -0.5f) &
                      (static_cast<unsigned>(x) < static_cast<unsigned>(width)) &
                      (static_cast<unsigned>(y) < static_cast<unsigned>(height));
  const size_t cell = offset +
                      static_cast<size_t>(static_cast<unsigned>(y)) * static_cast<size_t>(width) +
                      static_cast<size_t>(static_cast<unsigned>(x));
  const size_t keep = size_t{0} - static_cast<size_t>(inside);  // All ones when inside.
  return crops[(cell & keep) | (background_cell & ~keep)];
}

#if defined(__SSE2__) && defined(__x86_64__)
// CropProbe for four samples at once (one lane each), the same IEEE operations lane by lane:
// mulps / addps round as mulss / addss do, _mm_max_ps(c, v) and _mm_min_ps(c, v) return v where
// std::max(v, c) and std::min(v, c) do (NaN included), cvttps2dq truncates as cvttss2si does, and
// the box test and cell index are CropProbe's in 32-bit integers (the crops have < 2^31 cells).
// Returns the four cell indices.
struct Lanes {
  __m128 x, y, inv_d;
  __m128i x0, y0, width_flipped, height_flipped, width, offset;
};

inline __m128i LaneCells(const Lanes& s, __m128i background_cell, float ox, float oy) {
  const __m128 dx = _mm_mul_ps(_mm_set1_ps(ox), s.inv_d);
  const __m128 dy = _mm_mul_ps(_mm_set1_ps(oy), s.inv_d);
  const __m128 lo = _mm_set1_ps(-1.0f), hi = _mm_set1_ps(65536.0f), half = _mm_set1_ps(0.5f);
  const __m128 fx = _mm_min_ps(hi, _mm_max_ps(lo, _mm_add_ps(s.x, dx)));
  const __m128 fy = _mm_min_ps(hi, _mm_max_ps(lo, _mm_add_ps(s.y, dy)));
  const __m128i x = _mm_sub_epi32(_mm_cvttps_epi32(_mm_add_ps(fx, half)), s.x0);
  const __m128i y = _mm_sub_epi32(_mm_cvttps_epi32(_mm_add_ps(fy, half)), s.y0);
  const __m128 minus_half = _mm_set1_ps(-0.5f);
  const __m128i sign = _mm_set1_epi32(static_cast<int>(0x80000000u));
  // Unsigned x < width as a signed comparison with both sign bits flipped.
  const __m128i inside = _mm_and_si128(
      _mm_castps_si128(_mm_and_ps(_mm_cmpnlt_ps(fx, minus_half), _mm_cmpnlt_ps(fy, minus_half))),
      _mm_and_si128(_mm_cmplt_epi32(_mm_xor_si128(x, sign), s.width_flipped),
                    _mm_cmplt_epi32(_mm_xor_si128(y, sign), s.height_flipped)));
  // y * width in 32 bits: SSE2 multiplies lanes 0 and 2, then 1 and 3, into 64-bit products.
  const __m128i even = _mm_mul_epu32(y, s.width);
  const __m128i odd = _mm_mul_epu32(_mm_srli_si128(y, 4), _mm_srli_si128(s.width, 4));
  const __m128i row = _mm_unpacklo_epi32(_mm_shuffle_epi32(even, _MM_SHUFFLE(0, 0, 2, 0)),
                                         _mm_shuffle_epi32(odd, _MM_SHUFFLE(0, 0, 2, 0)));
  const __m128i cell = _mm_add_epi32(_mm_add_epi32(s.offset, row), x);
  return _mm_or_si128(_mm_and_si128(inside, cell), _mm_andnot_si128(inside, background_cell));
}

// The four crops values at the cells of LaneCells.
inline __m128 LaneLoad(const float* crops, __m128i cells) {
  const auto lo = static_cast<uint64_t>(_mm_cvtsi128_si64(cells));
  const auto hi = static_cast<uint64_t>(_mm_cvtsi128_si64(_mm_unpackhi_epi64(cells, cells)));
  const __m128 a =
      _mm_unpacklo_ps(_mm_load_ss(crops + (lo & 0xffffffffu)), _mm_load_ss(crops + (lo >> 32)));
  const __m128 b =
      _mm_unpacklo_ps(_mm_load_ss(crops + (hi & 0xffffffffu)), _mm_load_ss(crops + (hi >> 32)));
  return _mm_movelh_ps(a, b);
}
#endif

}  // namespace

void DepthComparisonFeature::Responses(const Params& p, std::span<const uint32_t> samples,
                                       float* out) const {
  const float* crops = crops_.data();
  const size_t background_cell = crops_.size() - 1;
  const SampleRecord* records = records_.data();
  const ImageRecord* images = images_.data();
  for (size_t i = 0; i < samples.size(); ++i) {
    const SampleRecord& r = records[samples[i]];
    const size_t offset = images[r.image].offset;
    out[i] = CropProbe(crops, background_cell, offset, r.x0, r.y0, r.width, r.height, r.x, r.y,
                       p.u_x * r.inv_d, p.u_y * r.inv_d) -
             CropProbe(crops, background_cell, offset, r.x0, r.y0, r.width, r.height, r.x, r.y,
                       p.v_x * r.inv_d, p.v_y * r.inv_d);
  }
}

void DepthComparisonFeature::ResponsesBlock(std::span<const Params> params,
                                            std::span<const uint32_t> samples, float* out) const {
  const float* crops = crops_.data();
  const size_t background_cell = crops_.size() - 1;
  const SampleRecord* records = records_.data();
  const ImageRecord* images = images_.data();
  const size_t n = samples.size();
  size_t i = 0;
#if defined(__SSE2__) && defined(__x86_64__)
  if (lanes_ok_) {
    // Four samples at a time, one per lane, through every candidate: each candidate's four
    // responses are one store, and the four samples' probes stay near them.
    const __m128i background = _mm_set1_epi32(static_cast<int>(background_cell));
    const __m128i sign = _mm_set1_epi32(static_cast<int>(0x80000000u));
    for (; i + 4 <= n; i += 4) {
      const SampleRecord* r[4] = {records + samples[i], records + samples[i + 1],
                                  records + samples[i + 2], records + samples[i + 3]};
      // Rows of the records' first and second halves, transposed into one field per register.
      __m128 a0 = _mm_loadu_ps(&r[0]->x), a1 = _mm_loadu_ps(&r[1]->x);
      __m128 a2 = _mm_loadu_ps(&r[2]->x), a3 = _mm_loadu_ps(&r[3]->x);
      _MM_TRANSPOSE4_PS(a0, a1, a2, a3);
      __m128 b0 = _mm_loadu_ps(reinterpret_cast<const float*>(&r[0]->y0));
      __m128 b1 = _mm_loadu_ps(reinterpret_cast<const float*>(&r[1]->y0));
      __m128 b2 = _mm_loadu_ps(reinterpret_cast<const float*>(&r[2]->y0));
      __m128 b3 = _mm_loadu_ps(reinterpret_cast<const float*>(&r[3]->y0));
      _MM_TRANSPOSE4_PS(b0, b1, b2, b3);
      Lanes lanes;
      lanes.x = a0;
      lanes.y = a1;
      lanes.inv_d = a2;
      lanes.x0 = _mm_castps_si128(a3);
      lanes.y0 = _mm_castps_si128(b0);
      lanes.width = _mm_castps_si128(b1);
      lanes.width_flipped = _mm_xor_si128(lanes.width, sign);
      lanes.height_flipped = _mm_xor_si128(_mm_castps_si128(b2), sign);
      lanes.offset = _mm_setr_epi32(
          static_cast<int>(offsets32_[r[0]->image]), static_cast<int>(offsets32_[r[1]->image]),
          static_cast<int>(offsets32_[r[2]->image]), static_cast<int>(offsets32_[r[3]->image]));
      for (size_t q = 0; q < params.size(); ++q) {
        const Params& p = params[q];
        const __m128i u = LaneCells(lanes, background, p.u_x, p.u_y);
        const __m128i v = LaneCells(lanes, background, p.v_x, p.v_y);
        _mm_storeu_ps(out + q * n + i, _mm_sub_ps(LaneLoad(crops, u), LaneLoad(crops, v)));
      }
    }
  }
#endif
  for (; i < n; ++i) {
    const SampleRecord& r = records[samples[i]];
    const size_t offset = images[r.image].offset;
    for (size_t q = 0; q < params.size(); ++q) {
      const Params& p = params[q];
      out[q * n + i] = CropProbe(crops, background_cell, offset, r.x0, r.y0, r.width, r.height, r.x,
                                 r.y, p.u_x * r.inv_d, p.u_y * r.inv_d) -
                       CropProbe(crops, background_cell, offset, r.x0, r.y0, r.width, r.height, r.x,
                                 r.y, p.v_x * r.inv_d, p.v_y * r.inv_d);
    }
  }
}

DepthComparisonFeature::Params DepthComparisonFeature::Draw(core::Rng& rng) const {
  const float m = options_.max_offset_px_m;
  Params p;
  p.u_x = static_cast<float>(rng.Uniform(-m, m));
  p.u_y = static_cast<float>(rng.Uniform(-m, m));
  if (options_.unary_probability > 0.0f && rng.Bernoulli(options_.unary_probability)) return p;
  p.v_x = static_cast<float>(rng.Uniform(-m, m));
  p.v_y = static_cast<float>(rng.Uniform(-m, m));
  return p;
}

IntegralChannels::IntegralChannels(core::ImageView<const float> channels)
    : width_(channels.width()), height_(channels.height()), channels_(channels.channels()) {
  sums_.assign(static_cast<size_t>(width_ + 1) * (height_ + 1) * channels_, 0.0);
  for (int y = 0; y < height_; ++y) {
    for (int c = 0; c < channels_; ++c) {
      double row = 0.0;
      for (int x = 0; x < width_; ++x) {
        row += channels(x, y, c);
        sums_[(static_cast<size_t>(y + 1) * (width_ + 1) + x + 1) * channels_ + c] =
            At(x + 1, y, c) + row;
      }
    }
  }
}

double IntegralChannels::RectMean(int c, int x0, int y0, int x1, int y1) const {
  x0 = std::clamp(x0, 0, width_);
  x1 = std::clamp(x1, 0, width_);
  y0 = std::clamp(y0, 0, height_);
  y1 = std::clamp(y1, 0, height_);
  if (x1 <= x0 || y1 <= y0) return 0.0;
  const double sum = At(x1, y1, c) - At(x0, y1, c) - At(x1, y0, c) + At(x0, y0, c);
  return sum / (static_cast<double>(x1 - x0) * (y1 - y0));
}

RectangleFeature::RectangleFeature(const PatchSamples& samples, int num_channels, Options options)
    : samples_(&samples), num_channels_(num_channels), options_(options) {
  if (options.patch_size < 2 || options.patch_size > 1000)
    throw core::Error::BadInput("forest.patch_size", "must be in [2, 1000]");
  if (options.max_rect_size < 1 || options.max_rect_size > options.patch_size)
    throw core::Error::BadInput("forest.max_rect_size", "must be in [1, patch_size]");
  for (const PixelSample& px : samples.pixels)
    if (px.image >= samples.images.size() || samples.images[px.image]->channels() != num_channels)
      throw core::Error::BadInput("forest.samples", "sample refers to a missing channel image");
}

RectangleFeature::Params RectangleFeature::Draw(core::Rng& rng) const {
  Params p;
  p.channel = static_cast<int32_t>(rng.UniformInt(static_cast<uint32_t>(num_channels_)));
  const int half = options_.patch_size / 2;
  for (int16_t* r : {p.r1, p.r2}) {
    const int w =
        1 + static_cast<int>(rng.UniformInt(static_cast<uint32_t>(options_.max_rect_size)));
    const int h =
        1 + static_cast<int>(rng.UniformInt(static_cast<uint32_t>(options_.max_rect_size)));
    r[0] = static_cast<int16_t>(-half + static_cast<int>(rng.UniformInt(
                                            static_cast<uint32_t>(options_.patch_size - w + 1))));
    r[1] = static_cast<int16_t>(-half + static_cast<int>(rng.UniformInt(
                                            static_cast<uint32_t>(options_.patch_size - h + 1))));
    r[2] = static_cast<int16_t>(w);
    r[3] = static_cast<int16_t>(h);
  }
  return p;
}

bool RectangleFeature::Validate(const Params& p) const {
  if (p.channel < 0 || p.channel >= num_channels_) return false;
  for (const int16_t* r : {p.r1, p.r2})
    if (r[2] < 1 || r[3] < 1 || std::abs(r[0]) > 2000 || std::abs(r[1]) > 2000) return false;
  return true;
}

namespace {

// sRGB in [0, 1] to CIE L*a*b* (D65).
std::array<float, 3> RgbToLab(float r, float g, float b) {
  auto lin = [](float c) {
    return c <= 0.04045f ? c / 12.92f : std::pow((c + 0.055f) / 1.055f, 2.4f);
  };
  const float rl = lin(r), gl = lin(g), bl = lin(b);
  const float x = (0.4124f * rl + 0.3576f * gl + 0.1805f * bl) / 0.95047f;
  const float y = 0.2126f * rl + 0.7152f * gl + 0.0722f * bl;
  const float z = (0.0193f * rl + 0.1192f * gl + 0.9505f * bl) / 1.08883f;
  auto f = [](float t) { return t > 0.008856f ? std::cbrt(t) : 7.787f * t + 16.0f / 116.0f; };
  const float fx = f(x), fy = f(y), fz = f(z);
  return {116.0f * fy - 16.0f, 500.0f * (fx - fy), 200.0f * (fy - fz)};
}

}  // namespace

core::Image<float> ComputeRgbdChannels(core::ImageView<const float> rgb,
                                       core::ImageView<const float> depth_m) {
  if (rgb.channels() != 3) throw core::Error::BadInput("forest.rgb", "must have 3 channels");
  if (rgb.width() != depth_m.width() || rgb.height() != depth_m.height())
    throw core::Error::BadInput("forest.depth", "size differs from the RGB image");
  const int w = rgb.width(), h = rgb.height();
  core::Image<float> out(w, h, kRgbdChannels, 0.0f);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const auto lab = RgbToLab(rgb(x, y, 0), rgb(x, y, 1), rgb(x, y, 2));
      out(x, y, 0) = depth_m(x, y);
      out(x, y, 1) = lab[0];
      out(x, y, 2) = lab[1];
      out(x, y, 3) = lab[2];
    }
  }
  auto l = [&](int x, int y) { return out(std::clamp(x, 0, w - 1), std::clamp(y, 0, h - 1), 1); };
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const float gx = 0.5f * (l(x + 1, y) - l(x - 1, y));
      const float gy = 0.5f * (l(x, y + 1) - l(x, y - 1));
      out(x, y, 4) = gx;
      out(x, y, 5) = gy;
      out(x, y, 6) = l(x + 1, y) - 2.0f * l(x, y) + l(x - 1, y);
      out(x, y, 7) = l(x, y + 1) - 2.0f * l(x, y) + l(x, y - 1);
      // LBP: bit k set when neighbour k (clockwise from the top-left) is >= the centre.
      static constexpr int kDx[8] = {-1, 0, 1, 1, 1, 0, -1, -1};
      static constexpr int kDy[8] = {-1, -1, -1, 0, 1, 1, 1, 0};
      int code = 0;
      for (int k = 0; k < 8; ++k)
        if (l(x + kDx[k], y + kDy[k]) >= l(x, y)) code |= 1 << k;
      out(x, y, 8) = static_cast<float>(code);
      // HoG: the gradient magnitude goes to the bin of its unsigned orientation in [0, pi).
      const float magnitude = std::sqrt(gx * gx + gy * gy);
      float angle = std::atan2(gy, gx);
      if (angle < 0.0f) angle += std::numbers::pi_v<float>;
      const int bin = std::min(8, static_cast<int>(angle / std::numbers::pi_v<float> * 9.0f));
      out(x, y, 9 + bin) = magnitude;
    }
  }
  return out;
}

std::vector<float> ComputeGridFeatures(core::ImageView<const float> points,
                                       core::ImageView<const uint8_t> mask,
                                       std::span<const PixelSample> pixels, int rows, int cols,
                                       float empty_value) {
  if (points.channels() != 3) throw core::Error::BadInput("forest.grid.points", "needs 3 channels");
  if (mask.width() != points.width() || mask.height() != points.height())
    throw core::Error::BadInput("forest.grid.mask", "size differs from the points image");
  if (rows < 1 || cols < 1)
    throw core::Error::BadInput("forest.grid", "rows and cols must be >= 1");
  int x0 = points.width(), y0 = points.height(), x1 = -1, y1 = -1;
  for (int y = 0; y < mask.height(); ++y)
    for (int x = 0; x < mask.width(); ++x)
      if (mask(x, y) != 0) {
        x0 = std::min(x0, x);
        x1 = std::max(x1, x);
        y0 = std::min(y0, y);
        y1 = std::max(y1, y);
      }
  const int cells = rows * cols;
  std::vector<float> medians(static_cast<size_t>(cells) * 3, empty_value);
  if (x1 >= 0) {
    // Cells divide the bounding box into the same rows x cols whatever its size (scale invariant).
    const double cell_w = static_cast<double>(x1 - x0 + 1) / cols;
    const double cell_h = static_cast<double>(y1 - y0 + 1) / rows;
    std::vector<std::array<std::vector<float>, 3>> values(static_cast<size_t>(cells));
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x) {
        if (mask(x, y) == 0) continue;
        const int cx = std::min(cols - 1, static_cast<int>((x - x0) / cell_w));
        const int cy = std::min(rows - 1, static_cast<int>((y - y0) / cell_h));
        for (int c = 0; c < 3; ++c)
          values[static_cast<size_t>(cy * cols + cx)][static_cast<size_t>(c)].push_back(
              points(x, y, c));
      }
    for (int cell = 0; cell < cells; ++cell)
      for (int c = 0; c < 3; ++c) {
        auto& v = values[static_cast<size_t>(cell)][static_cast<size_t>(c)];
        if (v.empty()) continue;
        auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
        std::nth_element(v.begin(), mid, v.end());
        medians[static_cast<size_t>(cell * 3 + c)] = *mid;
      }
  }
  std::vector<float> out(pixels.size() * static_cast<size_t>(cells) * 3);
  for (size_t k = 0; k < pixels.size(); ++k) {
    const PixelSample& px = pixels[k];
    if (!points.Contains(px.x, px.y))
      throw core::Error::BadInput("forest.grid.pixels", "pixel outside the image");
    for (int cell = 0; cell < cells; ++cell)
      for (int c = 0; c < 3; ++c) {
        const float m = medians[static_cast<size_t>(cell * 3 + c)];
        out[(k * static_cast<size_t>(cells) + static_cast<size_t>(cell)) * 3 +
            static_cast<size_t>(c)] = m == empty_value ? empty_value : points(px.x, px.y, c) - m;
      }
  }
  return out;
}

}  // namespace posebench::forest
