// The "kinect_v1" sensor (structured light): Nguyen et al. 2012's lateral jitter and axial noise,
// the matcher's dot window, 1/8 px disparity quantisation of d = f b / z, projector shadow and
// grazing-angle dropout; row loops two pixels at a time (D2), bit for bit the scalar model.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <numbers>
#include <utility>
#include <vector>

#include "core/error.h"
#include "core/thread_pool.h"
#include "render/internal/double2.h"
#include "render/internal/row_normals.h"
#include "render/internal/sensor_factories.h"
#include "render/internal/sensor_options.h"
#include "render/internal/sensor_support.h"

namespace posebench::render {
namespace internal {

template <>
struct OptionTable<KinectV1Options> {
  template <typename O, typename F>
  static void ForEach(O& o, F&& f) {
    f("baseline_m", o.baseline_m);
    f("disparity_step_px", o.disparity_step_px);
    f("axial_noise", o.axial_noise);
    f("lateral_noise", o.lateral_noise);
    f("projector_shadow", o.projector_shadow);
    f("max_incidence_deg", o.max_incidence_deg);
    f("min_depth_m", o.min_depth_m);
    f("max_depth_m", o.max_depth_m);
    f("shadow_tolerance_m", o.shadow_tolerance_m);
    f("dot_window_px", o.dot_window_px);
    f("dot_window_reference_width_px", o.dot_window_reference_width_px);
    f("dot_density", o.dot_density);
    f("dot_min_valid_fraction", o.dot_min_valid_fraction);
    f("dot_max_spread_px", o.dot_max_spread_px);
  }
};

namespace {

// std::round for 0 <= v < 2^63 (or +inf, which it returns), without the libm call: v - trunc(v) is
// exact.
inline double RoundPositive(double v) {
  if (!(v < 0x1p63)) return v;
  const double t = static_cast<double>(static_cast<int64_t>(v));
  return t + (v - t >= 0.5 ? 1.0 : 0.0);
}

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
  core::Json Parameters() const override { return RecordOptions(o_); }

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
        // The noisy samples (KinectLateralSigmaPx, the nearest-pixel look-up, KinectAxialSigma and
        // Quantise, pairwise).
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

  // The pixel of an image `size` pixels long nearest to position p (the tof model's LookUp's
  // rounding and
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

  // The structured-light matcher's window (the ICL-NUIM / simkinect model):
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

}  // namespace

std::unique_ptr<Sensor> CreateKinectV1Sensor(const core::ConfigNode& config) {
  return MakeKinectV1Sensor(ReadOptions<KinectV1Options>(config));
}

}  // namespace internal

std::unique_ptr<Sensor> MakeKinectV1Sensor(const KinectV1Options& options) {
  return std::make_unique<internal::KinectV1Sensor>(options);
}

// Nguyen, Izadi, Lovell 2012, "Modeling Kinect Sensor Noise for Improved 3D Reconstruction and
// Tracking": the axial and lateral noise models as sensors.h states them.
double KinectAxialSigma(double depth_m, double theta_rad) {
  const double a = std::numbers::pi / 2 - theta_rad;
  const double angle_term =
      a > 1e-6 ? (0.0001 / std::sqrt(depth_m)) * theta_rad * theta_rad / (a * a) : 1e6;
  return 0.0012 + 0.0019 * (depth_m - 0.4) * (depth_m - 0.4) + angle_term;
}

double KinectLateralSigmaPx(double theta_rad) {
  const double a = std::max(std::numbers::pi / 2 - theta_rad, 1e-6);
  return 0.8 + 0.035 * theta_rad / a;
}

}  // namespace posebench::render
