#include "render/sensors.h"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <limits>
#include <numbers>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "core/error.h"
#include "core/rng.h"
#include "core/thread_pool.h"

namespace posebench::render {
namespace {

// Noise streams: one per (frame, purpose, row), so rows can be processed in parallel.
core::Rng RowRng(uint64_t seed, uint64_t frame, uint64_t purpose, int row) {
  return core::Rng::ForItem(
      seed, core::RngStream::kSensorNoise,
      core::HashCombine(core::HashCombine(frame, purpose), static_cast<uint64_t>(row)));
}

GBuffer RenderIdeal(Renderer& renderer, const core::Camera& camera, bool normals) {
  RenderRequest request;
  request.buffers.triangle_id = false;
  request.buffers.normal = normals;
  GBuffer g;
  renderer.Render(camera, request, g);
  return g;
}

// Throws unless `ideal` holds a depth image (and normals when `normals`) of the camera's size.
void CheckIdeal(const GBuffer& ideal, const core::Camera& camera, bool normals,
                std::string_view sensor) {
  const int w = camera.intrinsics.width, h = camera.intrinsics.height;
  const bool depth_ok =
      ideal.depth_m.width() == w && ideal.depth_m.height() == h && ideal.depth_m.channels() == 1;
  const bool normals_ok =
      !normals || (ideal.normal_camera.width() == w && ideal.normal_camera.height() == h &&
                   ideal.normal_camera.channels() == 3);
  if (!depth_ok || !normals_ok) {
    throw core::Error::Internal(core::StrCat("sensor ", sensor, ": CaptureFrom needs the ", w, "x",
                                             h, " depth", normals ? " and normal" : "",
                                             " buffers of the camera's render"));
  }
}

// std::lround (halves away from zero) for |v| < 2^31, without the libm call: v - trunc(v) is
// exact in binary floating point, so the comparison with 0.5 decides as lround does.
inline int RoundHalfAway(double v) {
  const int t = static_cast<int>(v);
  const double fraction = v - static_cast<double>(t);
  return t + (fraction >= 0.5) - (fraction <= -0.5);
}

// std::round for 0 <= v < 2^63 (or +inf, which it returns), without the libm call: v - trunc(v) is
// exact.
inline double RoundPositive(double v) {
  if (!(v < 0x1p63)) return v;
  const double t = static_cast<double>(static_cast<int64_t>(v));
  return t + (v - t >= 0.5 ? 1.0 : 0.0);
}

// Two doubles at once, for the kinect_v1 row loops: SSE2 (the x86-64 baseline; no -march flag
// needed) where the compiler has it, else the same operations one element at a time. Addition,
// subtraction, multiplication, division and square root are correctly rounded IEEE operations at
// any vector width, and Min / Max / Select / the comparisons are defined lane by lane exactly as
// the scalar expressions they replace, so every result is bit for bit that of the scalar code.
struct D2 {
#if defined(__SSE2__)
  __m128d v;
  static D2 Set(double a) {
    return {_mm_set1_pd(a)};
  }
  static D2 Set(double lo, double hi) {
    return {_mm_set_pd(hi, lo)};
  }
  static D2 Load(const double* p) {
    return {_mm_loadu_pd(p)};
  }
  static D2 LoadFloats(const float* p) {  // (double) p[0], (double) p[1]
    return {_mm_cvtps_pd(_mm_castsi128_ps(_mm_loadl_epi64(reinterpret_cast<const __m128i*>(p))))};
  }
  void Store(double* p) const {
    _mm_storeu_pd(p, v);
  }
  void StoreFloats(float* p) const {  // (float) of each lane, rounded to nearest as a cast is
    _mm_storel_epi64(reinterpret_cast<__m128i*>(p), _mm_castps_si128(_mm_cvtpd_ps(v)));
  }
  D2 RoundedToFloat() const {
    return {_mm_cvtps_pd(_mm_cvtpd_ps(v))};
  }  // (double) (float) a
  double Lo() const {
    return _mm_cvtsd_f64(v);
  }
  double Hi() const {
    return _mm_cvtsd_f64(_mm_unpackhi_pd(v, v));
  }
  friend D2 operator+(D2 a, D2 b) {
    return {_mm_add_pd(a.v, b.v)};
  }
  friend D2 operator-(D2 a, D2 b) {
    return {_mm_sub_pd(a.v, b.v)};
  }
  friend D2 operator*(D2 a, D2 b) {
    return {_mm_mul_pd(a.v, b.v)};
  }
  friend D2 operator/(D2 a, D2 b) {
    return {_mm_div_pd(a.v, b.v)};
  }
  friend D2 Sqrt(D2 a) {
    return {_mm_sqrt_pd(a.v)};
  }
  friend D2 Abs(D2 a) {
    return {_mm_andnot_pd(_mm_set1_pd(-0.0), a.v)};
  }
  // a < b ? a : b and a > b ? a : b lane by lane (std::min(b, a) and std::max(b, a)).
  friend D2 Min(D2 a, D2 b) {
    return {_mm_min_pd(a.v, b.v)};
  }
  friend D2 Max(D2 a, D2 b) {
    return {_mm_max_pd(a.v, b.v)};
  }
  // Comparisons give all-ones or all-zero lanes.
  friend D2 operator<(D2 a, D2 b) {
    return {_mm_cmplt_pd(a.v, b.v)};
  }
  friend D2 operator<=(D2 a, D2 b) {
    return {_mm_cmple_pd(a.v, b.v)};
  }
  friend D2 operator>(D2 a, D2 b) {
    return {_mm_cmpgt_pd(a.v, b.v)};
  }
  friend D2 operator>=(D2 a, D2 b) {
    return {_mm_cmpge_pd(a.v, b.v)};
  }
  friend D2 operator&(D2 a, D2 b) {
    return {_mm_and_pd(a.v, b.v)};
  }
  friend D2 operator|(D2 a, D2 b) {
    return {_mm_or_pd(a.v, b.v)};
  }
  // mask ? a : b lane by lane.
  friend D2 Select(D2 mask, D2 a, D2 b) {
    return {_mm_or_pd(_mm_and_pd(mask.v, a.v), _mm_andnot_pd(mask.v, b.v))};
  }
  friend bool Any(D2 mask) {
    return _mm_movemask_pd(mask.v) != 0;
  }
  // The integer part (truncation towards zero) of lanes with |a| < 2^31.
  friend D2 Trunc31(D2 a) {
    return {_mm_cvtepi32_pd(_mm_cvttpd_epi32(a.v))};
  }
  // Lanes holding integers in [-2^31, 2^31) as int.
  void StoreInts(int* p) const {
    const __m128i i = _mm_cvttpd_epi32(v);
    p[0] = _mm_cvtsi128_si32(i);
    p[1] = _mm_cvtsi128_si32(_mm_shuffle_epi32(i, 1));
  }
#else
  double e[2];
  static D2 Set(double a) {
    return {{a, a}};
  }
  static D2 Set(double lo, double hi) {
    return {{lo, hi}};
  }
  static D2 Load(const double* p) {
    return {{p[0], p[1]}};
  }
  static D2 LoadFloats(const float* p) {
    return {{p[0], p[1]}};
  }
  void Store(double* p) const {
    p[0] = e[0], p[1] = e[1];
  }
  void StoreFloats(float* p) const {
    p[0] = static_cast<float>(e[0]), p[1] = static_cast<float>(e[1]);
  }
  D2 RoundedToFloat() const {
    return {{static_cast<float>(e[0]), static_cast<float>(e[1])}};
  }
  double Lo() const {
    return e[0];
  }
  double Hi() const {
    return e[1];
  }
  template <typename F>
  static D2 Map(D2 a, D2 b, F f) {
    return {{f(a.e[0], b.e[0]), f(a.e[1], b.e[1])}};
  }
  static double Mask(bool b) {
    return std::bit_cast<double>(b ? ~uint64_t{0} : uint64_t{0});
  }
  static bool IsSet(double m) {
    return std::bit_cast<uint64_t>(m) != 0;
  }
  friend D2 operator+(D2 a, D2 b) {
    return Map(a, b, [](double x, double y) { return x + y; });
  }
  friend D2 operator-(D2 a, D2 b) {
    return Map(a, b, [](double x, double y) { return x - y; });
  }
  friend D2 operator*(D2 a, D2 b) {
    return Map(a, b, [](double x, double y) { return x * y; });
  }
  friend D2 operator/(D2 a, D2 b) {
    return Map(a, b, [](double x, double y) { return x / y; });
  }
  friend D2 Sqrt(D2 a) {
    return {{std::sqrt(a.e[0]), std::sqrt(a.e[1])}};
  }
  friend D2 Abs(D2 a) {
    return {{std::abs(a.e[0]), std::abs(a.e[1])}};
  }
  friend D2 Min(D2 a, D2 b) {
    return Map(a, b, [](double x, double y) { return x < y ? x : y; });
  }
  friend D2 Max(D2 a, D2 b) {
    return Map(a, b, [](double x, double y) { return x > y ? x : y; });
  }
  friend D2 operator<(D2 a, D2 b) {
    return Map(a, b, [](double x, double y) { return Mask(x < y); });
  }
  friend D2 operator<=(D2 a, D2 b) {
    return Map(a, b, [](double x, double y) { return Mask(x <= y); });
  }
  friend D2 operator>(D2 a, D2 b) {
    return Map(a, b, [](double x, double y) { return Mask(x > y); });
  }
  friend D2 operator>=(D2 a, D2 b) {
    return Map(a, b, [](double x, double y) { return Mask(x >= y); });
  }
  friend D2 operator&(D2 a, D2 b) {
    return Map(a, b, [](double x, double y) { return Mask(IsSet(x) && IsSet(y)); });
  }
  friend D2 operator|(D2 a, D2 b) {
    return Map(a, b, [](double x, double y) { return Mask(IsSet(x) || IsSet(y)); });
  }
  friend D2 Select(D2 mask, D2 a, D2 b) {
    return {{IsSet(mask.e[0]) ? a.e[0] : b.e[0], IsSet(mask.e[1]) ? a.e[1] : b.e[1]}};
  }
  friend bool Any(D2 mask) {
    return IsSet(mask.e[0]) || IsSet(mask.e[1]);
  }
  friend D2 Trunc31(D2 a) {
    return {{static_cast<double>(static_cast<int>(a.e[0])),
             static_cast<double>(static_cast<int>(a.e[1]))}};
  }
  void StoreInts(int* p) const {
    p[0] = static_cast<int>(e[0]), p[1] = static_cast<int>(e[1]);
  }
#endif
};

// Nearest pixel to (x + dx, y + dy), clamped onto the image (dx, dy are noise of a few pixels;
// larger offsets are clamped before rounding, which lands on the same border pixel).
inline float LookUp(const core::Image<float>& image, int x, int y, double dx, double dy) {
  const double u = std::clamp(x + dx, -1.0, static_cast<double>(image.width()));
  const double v = std::clamp(y + dy, -1.0, static_cast<double>(image.height()));
  const int sx = std::clamp(RoundHalfAway(u), 0, image.width() - 1);
  const int sy = std::clamp(RoundHalfAway(v), 0, image.height() - 1);
  return image(sx, sy);
}

// Nguyen et al. 2012's sigma_z and sigma_L (KinectAxialSigma, KinectLateralSigmaPx), inline for
// the per-pixel loop.
inline double AxialSigma(double depth_m, double theta_rad) {
  const double a = std::numbers::pi / 2 - theta_rad;
  const double angle_term =
      a > 1e-6 ? (0.0001 / std::sqrt(depth_m)) * theta_rad * theta_rad / (a * a) : 1e6;
  return 0.0012 + 0.0019 * (depth_m - 0.4) * (depth_m - 0.4) + angle_term;
}
inline double LateralSigmaPx(double theta_rad) {
  const double a = std::max(std::numbers::pi / 2 - theta_rad, 1e-6);
  return 0.8 + 0.035 * theta_rad / a;
}

// The first n values of rng.Normal() on a fresh stream, bit for bit (Marsaglia's polar method as
// core/rng.cpp computes it: value 2i is u_i s_i, value 2i + 1 is v_i s_i for the i-th accepted
// pair), drawn for a whole row at once: the rejection loop without a branch per candidate, and
// the logarithm and square root only for the pairs whose values are used.
class RowNormals {
 public:
  // Values n .. n + 5 exist (as 0), so that the row loops can read a padding pixel's three.
  explicit RowNormals(int n)
      : n_(n), pairs_((n + 1) / 2), u_(pairs_ + 1), v_(pairs_ + 1), s_(pairs_ + 1), value_(n + 6) {}

  // Draws the values from `rng`; used(i) says whether value i will be read (the others are
  // consumed from the stream all the same but left undefined).
  template <typename Used>
  void Draw(core::Rng& rng, const Used& used) {
    for (size_t count = 0; count < pairs_;) {
      const double u = 2.0 * rng.Uniform() - 1.0;
      const double v = 2.0 * rng.Uniform() - 1.0;
      const double s = u * u + v * v;
      u_[count] = u, v_[count] = v, s_[count] = s;
      count += (s < 1.0 && s != 0.0) ? 1 : 0;
    }
    for (size_t i = 0; i < pairs_; ++i) {
      const int first = static_cast<int>(2 * i);
      if (!used(first) && !(first + 1 < n_ && used(first + 1))) continue;
      const double s = s_[i];
      const double scale = std::sqrt(-2.0 * std::log(s) / s);
      value_[2 * i] = u_[i] * scale;
      if (first + 1 < n_) value_[2 * i + 1] = v_[i] * scale;
    }
  }
  double operator[](int i) const { return value_[static_cast<size_t>(i)]; }

 private:
  int n_;
  size_t pairs_;
  std::vector<double> u_, v_, s_, value_;
};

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

class KinectV1Sensor final : public Sensor {
 public:
  explicit KinectV1Sensor(const KinectV1Options& o) : o_(o) {
    if (!(o.baseline_m > 0) || o.disparity_step_px < 0 || !(o.max_depth_m > o.min_depth_m))
      throw core::Error::BadInput("sensor kinect_v1",
                                  "needs baseline_m > 0, disparity_step_px "
                                  ">= 0 and min_depth_m < max_depth_m");
    if (o.dot_window_px < 0 || o.dot_window_px > 63 || o.dot_window_reference_width_px < 16 ||
        !(o.dot_density > 0 && o.dot_density <= 1) ||
        !(o.dot_min_valid_fraction >= 0 && o.dot_min_valid_fraction <= 1) ||
        !(o.dot_max_spread_px >= 0))
      throw core::Error::BadInput(
          "sensor kinect_v1",
          "needs 0 <= dot_window_px <= 63, dot_window_reference_width_px >= 16, "
          "0 < dot_density <= 1, "
          "0 <= dot_min_valid_fraction <= 1 and dot_max_spread_px >= 0");
  }
  std::string name() const override { return "kinect_v1"; }
  core::Json Parameters() const override {
    return {{"baseline_m", o_.baseline_m},
            {"disparity_step_px", o_.disparity_step_px},
            {"axial_noise", o_.axial_noise},
            {"lateral_noise", o_.lateral_noise},
            {"projector_shadow", o_.projector_shadow},
            {"max_incidence_deg", o_.max_incidence_deg},
            {"min_depth_m", o_.min_depth_m},
            {"max_depth_m", o_.max_depth_m},
            {"shadow_tolerance_m", o_.shadow_tolerance_m},
            {"dot_window_px", o_.dot_window_px},
            {"dot_window_reference_width_px", o_.dot_window_reference_width_px},
            {"dot_density", o_.dot_density},
            {"dot_min_valid_fraction", o_.dot_min_valid_fraction},
            {"dot_max_spread_px", o_.dot_max_spread_px}};
  }

  BufferSet IdealBuffers() const override {
    BufferSet buffers = Sensor::IdealBuffers();
    buffers.normal = true;
    return buffers;
  }
  SensorFrame Capture(Renderer& renderer, const core::Camera& camera, uint64_t seed,
                      uint64_t frame) const override {
    GBuffer ideal = RenderIdeal(renderer, camera, true);
    SensorFrame out = Model(renderer, camera, ideal.depth_m, ideal.normal_camera, seed, frame);
    out.ideal_depth_m = std::move(ideal.depth_m);
    return out;
  }
  SensorFrame CaptureFrom(Renderer& renderer, const core::Camera& camera, const GBuffer& ideal,
                          uint64_t seed, uint64_t frame) const override {
    CheckIdeal(ideal, camera, true, name());
    SensorFrame out = Model(renderer, camera, ideal.depth_m, ideal.normal_camera, seed, frame);
    out.ideal_depth_m = ideal.depth_m.Clone();
    return out;
  }

 private:
  // The model on the camera's noiseless depth and camera-frame normals; renders the projector
  // view itself. Leaves SensorFrame::ideal_depth_m to the caller.
  SensorFrame Model(Renderer& renderer, const core::Camera& camera,
                    const core::Image<float>& ideal_depth_m,
                    const core::Image<float>& normal_camera, uint64_t seed, uint64_t frame) const {
    const core::PinholeIntrinsics& k = camera.intrinsics;
    // The projector view: the camera moved baseline_m along +x, its image widened on the left by
    // the largest disparity in range, so it covers every point the camera can measure (a real
    // projector's field of view is wider than the camera's).
    // The projector's render goes into a buffer kept per thread (a 750 x 480 depth image per
    // view otherwise allocated and faulted in anew).
    thread_local GBuffer projector_render;
    const core::Image<float>& projector_depth = projector_render.depth_m;
    core::Camera projector = camera;
    if (o_.projector_shadow) {
      Eigen::Isometry3d T_camera_from_projector = Eigen::Isometry3d::Identity();
      T_camera_from_projector.translation() = Eigen::Vector3d(o_.baseline_m, 0, 0);
      projector.T_world_from_camera = camera.T_world_from_camera * T_camera_from_projector;
      const int pad = static_cast<int>(std::ceil(k.fx * o_.baseline_m / o_.min_depth_m)) + 2;
      projector.intrinsics.width += pad;
      projector.intrinsics.cx += pad;
      RenderRequest request;
      request.buffers.triangle_id = false;
      renderer.Render(projector, request, projector_render);
    }
    const double fb = k.fx * o_.baseline_m;
    const double max_theta = o_.max_incidence_deg * std::numbers::pi / 180.0;
    core::Image<float> depth(k.width, k.height);
    // The row loops take pixels in pairs (D2); an odd width gets one padding pixel per row, with
    // no surface.
    const int w = k.width;
    const auto padded = static_cast<size_t>((w + 1) / 2 * 2);
    // x of each column's viewing ray at z = 1, as PinholeIntrinsics::RayDirection computes it.
    std::vector<double> ray_x(padded, 0.0);
    for (int x = 0; x < w; ++x) ray_x[static_cast<size_t>(x)] = (x - k.cx) / k.fx;
    // Without the dot window the disparity quantisation and range cut are applied as each
    // sample is made (the same arithmetic as the separate pass after the window).
    const bool quantise_here = o_.dot_window_px <= 1;
    const core::PinholeIntrinsics& kp = projector.intrinsics;
    core::ParallelFor(0, k.height, 8, [&](int64_t begin, int64_t end) {
      // Per row: which pixels the pattern reaches (and their incidence angles), then the row's
      // normal draws, then the noisy samples. Pixel x takes draws 3x, 3x+1, 3x+2 (lateral x, y,
      // axial) of the row's stream, valid or not, so that one pixel's validity never shifts
      // another's noise. The arithmetic is the scalar model's, operation for operation (so the
      // bytes are too), arranged as branch-free passes over the row two pixels at a time; only
      // acos, the shadow map's look-ups, the lateral look-ups and the draws stay one by one.
      RowNormals normals(3 * w);
      std::vector<float> z_ideal(padded, 0.0f), normal_row(3 * padded, 0.0f), out(padded);
      std::vector<double> cos_theta(padded), projector_u(padded), projector_v(padded),
          theta(padded, 0.0);
      std::vector<uint8_t> lit(padded, 0);
      const D2 one = D2::Set(1.0), zero = D2::Set(0.0), half_pi = D2::Set(std::numbers::pi / 2);
      for (auto y = static_cast<int>(begin); y < end; ++y) {
        std::copy_n(&ideal_depth_m(0, y), w, z_ideal.begin());
        std::copy_n(&normal_camera(0, y, 0), 3 * w, normal_row.begin());
        const double ray_y = (y - k.cy) / k.fy;
        const D2 ry = D2::Set(ray_y);
        // The incidence angle's cosine |n . r / |r|| (clamped to 1) with r = (ray_x, ray_y, 1),
        // and where the surface point z r falls in the projector's image (Project of
        // core/camera.h).
        for (size_t x = 0; x < padded; x += 2) {
          const D2 rx = D2::Load(&ray_x[x]);
          const D2 norm = Sqrt((rx * rx + ry * ry) + one);
          const D2 ux = rx / norm, uy = ry / norm, uz = one / norm;
          const float* n = &normal_row[3 * x];
          const D2 nx = D2::Set(n[0], n[3]), ny = D2::Set(n[1], n[4]), nz = D2::Set(n[2], n[5]);
          Min(Abs((nx * ux + ny * uy) + nz * uz), one).Store(&cos_theta[x]);
          if (o_.projector_shadow) {
            const D2 z = D2::LoadFloats(&z_ideal[x]);
            const D2 px = rx * z - D2::Set(o_.baseline_m), py = ry * z;
            ((D2::Set(kp.fx) * px) / z + D2::Set(kp.cx)).Store(&projector_u[x]);
            ((D2::Set(kp.fy) * py) / z + D2::Set(kp.cy)).Store(&projector_v[x]);
          }
        }
        for (int x = 0; x < w; ++x) {
          const auto i = static_cast<size_t>(x);
          lit[i] = 0;
          theta[i] = 0.0;
          if (z_ideal[i] <= 0.0f) continue;
          const double t = std::acos(cos_theta[i]);
          if (t > max_theta) continue;  // Grazing angle: the pattern is not seen.
          // Whether the pattern reaches the surface is decided at the true surface point; the
          // lateral jitter then moves where the sensor samples it.
          if (o_.projector_shadow &&
              Shadowed(projector_u[i], projector_v[i], z_ideal[i], kp, projector_depth))
            continue;
          theta[i] = t;
          lit[i] = 1;
        }
        core::Rng rng = RowRng(seed, frame, 1, y);
        normals.Draw(rng, [&](int i) { return lit[static_cast<size_t>(i / 3)] != 0; });
        // The noisy samples (LateralSigmaPx, LookUp, AxialSigma and Quantise, pairwise).
        for (size_t x = 0; x < padded; x += 2) {
          const D2 valid = D2::Set(lit[x], lit[x + 1]) > zero;
          const D2 t = D2::Load(&theta[x]);
          const auto xi = static_cast<int>(x);
          D2 z = D2::LoadFloats(&z_ideal[x]);
          if (o_.lateral_noise) {
            const D2 sigma_l =
                D2::Set(0.8) + (D2::Set(0.035) * t) / Max(half_pi - t, D2::Set(1e-6));
            const D2 dx = sigma_l * D2::Set(normals[3 * xi], normals[3 * xi + 3]);
            const D2 dy = sigma_l * D2::Set(normals[3 * xi + 1], normals[3 * xi + 4]);
            int sx[2], sy[2];
            NearestIndex(D2::Set(xi, xi + 1) + dx, w).StoreInts(sx);
            NearestIndex(D2::Set(y) + dy, k.height).StoreInts(sy);
            z = D2::Set(lit[x] ? ideal_depth_m(sx[0], sy[0]) : 0.0f,
                        lit[x + 1] ? ideal_depth_m(sx[1], sy[1]) : 0.0f);
          }
          D2 keep = valid & (z > zero);
          if (o_.axial_noise) {
            const D2 a = half_pi - t, dz = z - D2::Set(0.4);
            const D2 angle_term = Select(
                a > D2::Set(1e-6), (((D2::Set(0.0001) / Sqrt(z)) * t) * t) / (a * a), D2::Set(1e6));
            const D2 sigma_z = (D2::Set(0.0012) + (D2::Set(0.0019) * dz) * dz) + angle_term;
            z = z + sigma_z * D2::Set(normals[3 * xi + 2], normals[3 * xi + 5]);
          }
          keep = keep & (z > zero);
          if (quantise_here) {
            z = z.RoundedToFloat();  // The float that the scalar model stored, then quantised.
            keep = keep & (z > zero);
            z = Quantise(fb, Select(keep, z, one));
            keep = keep & (z > zero);
          }
          Select(keep, z, zero).StoreFloats(&out[x]);
        }
        std::copy_n(out.begin(), w, &depth(0, y));
      }
    });
    if (!quantise_here) {
      ApplyDotWindow(fb, depth);
      core::ParallelFor(0, k.height, 8, [&](int64_t begin, int64_t end) {
        for (auto y = static_cast<int>(begin); y < end; ++y) {
          for (int x = 0; x < k.width; ++x) {
            if (depth(x, y) > 0.0f) depth(x, y) = Quantise(fb, depth(x, y));
          }
        }
      });
    }
    SensorFrame out;
    out.depth_m = std::move(depth);
    return out;
  }

  // A measured depth (> 0) as the sensor reports it: d = f b / z quantised to disparity_step_px,
  // back to depth, 0 outside [min_depth_m, max_depth_m].
  float Quantise(double fb, float depth_m) const {
    double z = depth_m;
    if (o_.disparity_step_px > 0) {
      const double d = RoundPositive(fb / z / o_.disparity_step_px) * o_.disparity_step_px;
      z = d > 0 ? fb / d : 0.0;
    }
    return (z < o_.min_depth_m || z > o_.max_depth_m) ? 0.0f : static_cast<float>(z);
  }

  // Quantise for two depths (> 0, and below 2^31 disparity steps unless handled one by one
  // below), as doubles: the same operations, so the same values.
  D2 Quantise(double fb, D2 z) const {
    if (o_.disparity_step_px > 0) {
      const D2 step = D2::Set(o_.disparity_step_px);
      const D2 v = (D2::Set(fb) / z) / step;
      D2 rounded;
      if (Any(v >= D2::Set(0x1p31))) {  // A depth within 1e-8 m of 0: RoundPositive itself.
        rounded = D2::Set(RoundPositive(v.Lo()), RoundPositive(v.Hi()));
      } else {
        const D2 t = Trunc31(v);
        rounded = t + Select(v - t >= D2::Set(0.5), D2::Set(1.0), D2::Set(0.0));
      }
      const D2 d = rounded * step;
      z = Select(d > D2::Set(0.0), D2::Set(fb) / d, D2::Set(0.0));
    }
    return Select((z < D2::Set(o_.min_depth_m)) | (z > D2::Set(o_.max_depth_m)), D2::Set(0.0), z);
  }

  // The pixel of an image `size` pixels long nearest to position p (LookUp's rounding and
  // clamping), as integer-valued doubles.
  static D2 NearestIndex(D2 p, int size) {
    const D2 clamped = Min(Max(p, D2::Set(-1.0)), D2::Set(size));
    const D2 t = Trunc31(clamped), fraction = clamped - t;
    const D2 rounded = t + Select(fraction >= D2::Set(0.5), D2::Set(1.0), D2::Set(0.0)) -
                       Select(fraction <= D2::Set(-0.5), D2::Set(1.0), D2::Set(0.0));
    return Min(Max(rounded, D2::Set(0.0)), D2::Set(size - 1));
  }

  // True when the projector (intrinsics kp, baseline_m along +x) cannot see the surface point at
  // depth z that falls on (u, v) of its image: all four projector pixels around (u, v) are
  // nearer by more than the tolerance (an occluder), or (u, v) lies outside the projector's
  // image. Taking the farthest of the four keeps steep but visible surfaces lit. InImage of
  // core/camera.h written out, with the same arithmetic.
  bool Shadowed(double u, double v, double z, const core::PinholeIntrinsics& kp,
                const core::Image<float>& projector_depth) const {
    if (!(u >= -0.5 && u < kp.width - 0.5 && v >= -0.5 && v < kp.height - 0.5)) return true;
    // floor of u, v >= -0.5 without the libm call.
    const int u0 = static_cast<int>(u) - (u < static_cast<int>(u) ? 1 : 0);
    const int v0 = static_cast<int>(v) - (v < static_cast<int>(v) ? 1 : 0);
    float farthest = 0.0f;
    for (int dv = 0; dv <= 1; ++dv) {
      for (int du = 0; du <= 1; ++du) {
        const int pu = std::clamp(u0 + du, 0, kp.width - 1);
        const int pv = std::clamp(v0 + dv, 0, kp.height - 1);
        farthest = std::max(farthest, projector_depth(pu, pv));
      }
    }
    return farthest < z - o_.shadow_tolerance_m;
  }

  // The structured-light matcher's window (ICL-NUIM / simkinect model, reference.md section 6):
  // a pixel keeps its depth only if, among the dots of the projected pattern inside the
  // dot_window_px x dot_window_px window around it (clipped at the image border), at least
  // dot_min_valid_fraction have a measurement and their disparities spread by at most
  // dot_max_spread_px (standard deviation). Depth edges, thin structures and patchy regions lose
  // their depth as on the real sensor. The pattern is a fixed pseudo-random set of pixels of
  // density dot_density (the same for every frame, as the projector's is). O(1) per pixel with
  // summed-area tables.
  void ApplyDotWindow(double fb, core::Image<float>& depth) const {
    const int w = depth.width(), h = depth.height();
    // The window is dot_window_px wide on an image dot_window_reference_width_px wide (Kinect's
    // 640 x 480 IR image); at other resolutions it covers the same angle: r = half width, >= 1.
    const double scaled_px =
        o_.dot_window_px * static_cast<double>(w) / o_.dot_window_reference_width_px;
    const int r = std::max(1, static_cast<int>(std::lround((scaled_px - 1.0) / 2.0)));
    const size_t stride = static_cast<size_t>(w) + 1;
    // Dots per window stay as on the reference image: a pixel of a smaller image covers
    // (reference / width)^2 reference pixels.
    const double density = o_.dot_density *
                           (o_.dot_window_reference_width_px / static_cast<double>(w)) *
                           (o_.dot_window_reference_width_px / static_cast<double>(w));
    const uint64_t threshold = density >= 1.0 ? std::numeric_limits<uint64_t>::max()
                                              : static_cast<uint64_t>(density * 0x1p64);
    // Summed-area tables over the dots: the dot count, and over the measured dots the moments
    // of (1, u, v, d) needed to fit a plane d = a + b u + c v by least squares, with u, v the
    // pixel offsets from the image centre.
    enum { kDots, kN, kU, kV, kUU, kUV, kVV, kD, kUD, kVD, kDD, kTables };
    std::vector<std::array<double, kTables>> table(stride * (h + 1), std::array<double, kTables>{});
    const double cu = 0.5 * w, cv = 0.5 * h;
    for (int y = 0; y < h; ++y) {
      std::array<double, kTables> row{};
      for (int x = 0; x < w; ++x) {
        const uint64_t hash = core::HashCombine(
            0x6b696e656374ull,  // "kinect": the pattern's seed.
            (uint64_t{static_cast<uint32_t>(y)} << 32) | static_cast<uint32_t>(x));
        if (hash < threshold) {
          row[kDots] += 1;
          if (depth(x, y) > 0.0f) {
            const double d = fb / depth(x, y), u = x - cu, v = y - cv;
            row[kN] += 1;
            row[kU] += u;
            row[kV] += v;
            row[kUU] += u * u;
            row[kUV] += u * v;
            row[kVV] += v * v;
            row[kD] += d;
            row[kUD] += u * d;
            row[kVD] += v * d;
            row[kDD] += d * d;
          }
        }
        auto& cell = table[(y + 1) * stride + (x + 1)];
        const auto& up = table[y * stride + (x + 1)];
        for (int t = 0; t < kTables; ++t) cell[t] = up[t] + row[t];
      }
    }
    const double max_sse_per_dot = o_.dot_max_spread_px * o_.dot_max_spread_px;
    core::Image<float> out(w, h, 1, 0.0f);
    core::ParallelFor(0, h, 8, [&](int64_t begin, int64_t end) {
      std::array<double, kTables> m{};
      for (auto y = static_cast<int>(begin); y < end; ++y) {
        const int y0 = std::max(0, y - r), y1 = std::min(h, y + r + 1);
        for (int x = 0; x < w; ++x) {
          if (depth(x, y) <= 0.0f) continue;
          const int x0 = std::max(0, x - r), x1 = std::min(w, x + r + 1);
          const auto& a = table[y1 * stride + x1];
          const auto& b = table[y0 * stride + x1];
          const auto& c = table[y1 * stride + x0];
          const auto& d = table[y0 * stride + x0];
          for (int t = 0; t < kTables; ++t) m[t] = a[t] - b[t] - c[t] + d[t];
          const double n = m[kN];
          if (m[kDots] < 1 || n < o_.dot_min_valid_fraction * m[kDots]) continue;
          // Centred moments; the residual sum of squares of the plane fit is
          // Sdd - s^T M^-1 s with M = [[Suu, Suv], [Suv, Svv]] and s = (Sud, Svd).
          const double suu = m[kUU] - m[kU] * m[kU] / n, suv = m[kUV] - m[kU] * m[kV] / n,
                       svv = m[kVV] - m[kV] * m[kV] / n, sud = m[kUD] - m[kU] * m[kD] / n,
                       svd = m[kVD] - m[kV] * m[kD] / n, sdd = m[kDD] - m[kD] * m[kD] / n;
          const double det = suu * svv - suv * suv;
          double sse = sdd;
          if (det > 1e-9 * (suu * svv + 1e-300)) {
            sse -= (svv * sud * sud - 2.0 * suv * sud * svd + suu * svd * svd) / det;
          }
          if (sse > max_sse_per_dot * n) continue;
          out(x, y) = depth(x, y);
        }
      }
    });
    depth = std::move(out);
  }

  KinectV1Options o_;
};

class TofSensor final : public Sensor {
 public:
  explicit TofSensor(const TofOptions& o) : o_(o) {}
  std::string name() const override { return "tof"; }
  core::Json Parameters() const override {
    return {{"pixel_shift_px", o_.pixel_shift_px},
            {"noise_base_m", o_.noise_base_m},
            {"noise_slope", o_.noise_slope},
            {"noise_onset_m", o_.noise_onset_m},
            {"flying_pixel_threshold_m", o_.flying_pixel_threshold_m}};
  }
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
    return {{"baseline_m", o_.baseline_m},
            {"num_disparities", o_.num_disparities},
            {"min_disparity", o_.min_disparity},
            {"block_size", o_.block_size},
            {"p1", P1()},
            {"p2", P2()},
            {"uniqueness_ratio", o_.uniqueness_ratio},
            {"speckle_window_size", o_.speckle_window_size},
            {"speckle_range", o_.speckle_range},
            {"disp12_max_diff", o_.disp12_max_diff},
            {"mode", o_.three_way ? "MODE_SGBM_3WAY" : "MODE_SGBM"},
            {"vertex_noise_albedo", o_.vertex_noise_albedo},
            {"mask_background", o_.mask_background}};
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

BufferSet Sensor::IdealBuffers() const {
  BufferSet buffers;
  buffers.triangle_id = false;
  return buffers;
}

SensorFrame Sensor::CaptureFrom(Renderer& renderer, const core::Camera& camera,
                                const GBuffer& /*ideal*/, uint64_t seed, uint64_t frame) const {
  return Capture(renderer, camera, seed, frame);
}

double KinectAxialSigma(double depth_m, double theta_rad) {
  return AxialSigma(depth_m, theta_rad);
}

double KinectLateralSigmaPx(double theta_rad) {
  return LateralSigmaPx(theta_rad);
}

std::vector<std::string> KnownSensors() {
  return {"ideal", "kinect_v1", "tof", "stereo"};
}

std::unique_ptr<Sensor> MakeKinectV1Sensor(const KinectV1Options& options) {
  return std::make_unique<KinectV1Sensor>(options);
}
std::unique_ptr<Sensor> MakeTofSensor(const TofOptions& options) {
  return std::make_unique<TofSensor>(options);
}
std::unique_ptr<Sensor> MakeStereoSensor(const StereoOptions& options) {
  return std::make_unique<StereoSensor>(options);
}

std::unique_ptr<Sensor> CreateSensor(std::string_view name, const core::ConfigNode* config) {
  const core::ConfigNode empty = core::ParseYamlConfig("{}", "sensor");
  const core::ConfigNode& c = config != nullptr ? *config : empty;
  std::unique_ptr<Sensor> sensor;
  if (name == "ideal") {
    sensor = std::make_unique<IdealSensor>();
  } else if (name == "kinect_v1") {
    KinectV1Options o;
    o.baseline_m = c.Get("baseline_m", o.baseline_m);
    o.disparity_step_px = c.Get("disparity_step_px", o.disparity_step_px);
    o.axial_noise = c.Get("axial_noise", o.axial_noise);
    o.lateral_noise = c.Get("lateral_noise", o.lateral_noise);
    o.projector_shadow = c.Get("projector_shadow", o.projector_shadow);
    o.max_incidence_deg = c.Get("max_incidence_deg", o.max_incidence_deg);
    o.min_depth_m = c.Get("min_depth_m", o.min_depth_m);
    o.max_depth_m = c.Get("max_depth_m", o.max_depth_m);
    o.shadow_tolerance_m = c.Get("shadow_tolerance_m", o.shadow_tolerance_m);
    o.dot_window_px = c.Get("dot_window_px", o.dot_window_px);
    o.dot_window_reference_width_px =
        c.Get("dot_window_reference_width_px", o.dot_window_reference_width_px);
    o.dot_density = c.Get("dot_density", o.dot_density);
    o.dot_min_valid_fraction = c.Get("dot_min_valid_fraction", o.dot_min_valid_fraction);
    o.dot_max_spread_px = c.Get("dot_max_spread_px", o.dot_max_spread_px);
    sensor = MakeKinectV1Sensor(o);
  } else if (name == "tof") {
    TofOptions o;
    o.pixel_shift_px = c.Get("pixel_shift_px", o.pixel_shift_px);
    o.noise_base_m = c.Get("noise_base_m", o.noise_base_m);
    o.noise_slope = c.Get("noise_slope", o.noise_slope);
    o.noise_onset_m = c.Get("noise_onset_m", o.noise_onset_m);
    o.flying_pixel_threshold_m = c.Get("flying_pixel_threshold_m", o.flying_pixel_threshold_m);
    sensor = MakeTofSensor(o);
  } else if (name == "stereo") {
    StereoOptions o;
    o.baseline_m = c.Get("baseline_m", o.baseline_m);
    o.num_disparities = c.Get("num_disparities", o.num_disparities);
    o.min_disparity = c.Get("min_disparity", o.min_disparity);
    o.block_size = c.Get("block_size", o.block_size);
    o.uniqueness_ratio = c.Get("uniqueness_ratio", o.uniqueness_ratio);
    o.speckle_window_size = c.Get("speckle_window_size", o.speckle_window_size);
    o.speckle_range = c.Get("speckle_range", o.speckle_range);
    o.disp12_max_diff = c.Get("disp12_max_diff", o.disp12_max_diff);
    o.three_way = c.Get("three_way", o.three_way);
    o.vertex_noise_albedo = c.Get("vertex_noise_albedo", o.vertex_noise_albedo);
    o.mask_background = c.Get("mask_background", o.mask_background);
    sensor = MakeStereoSensor(o);
  } else {
    throw core::Error::BadInput(
        core::StrCat("sensor '", name, "'"),
        core::StrCat("unknown; choose one of ", core::StrJoin(KnownSensors(), ", ")));
  }
  c.RejectUnknownKeys();
  return sensor;
}

}  // namespace posebench::render
