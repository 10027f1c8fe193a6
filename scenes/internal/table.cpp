#include "scenes/internal/table.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include <Eigen/Core>

#include "core/rng.h"

namespace posebench::scenes::internal {
namespace {

using Eigen::Vector3d;
using Eigen::Vector3f;

constexpr double kPi = std::numbers::pi;

// Periodic value noise in [0, 1] on a lattice of `cells` x `cells` (wraps at u, v = 1).
class PeriodicNoise {
 public:
  PeriodicNoise(core::Rng& rng, int cells) : cells_(cells), values_(cells * cells) {
    for (auto& v : values_) v = rng.Uniform();
  }
  double operator()(double u, double v) const {
    const double x = u * cells_, y = v * cells_;
    const int x0 = static_cast<int>(std::floor(x)), y0 = static_cast<int>(std::floor(y));
    const double ax = Smooth(x - x0), ay = Smooth(y - y0);
    auto at = [&](int i, int j) {
      return values_[static_cast<size_t>(((j % cells_) + cells_) % cells_ * cells_ +
                                         ((i % cells_) + cells_) % cells_)];
    };
    const double top = (1 - ax) * at(x0, y0) + ax * at(x0 + 1, y0);
    const double bottom = (1 - ax) * at(x0, y0 + 1) + ax * at(x0 + 1, y0 + 1);
    return (1 - ay) * top + ay * bottom;
  }

 private:
  static double Smooth(double t) { return t * t * (3 - 2 * t); }
  int cells_;
  std::vector<double> values_;
};

}  // namespace

std::shared_ptr<const core::Image<uint8_t>> MakeTableTexture(uint64_t seed, int64_t frame,
                                                             int size_px) {
  core::Rng rng = core::Rng::ForItem(seed, core::RngStream::kTexture, static_cast<uint64_t>(frame));
  auto colour = [&] {
    return Vector3d(rng.Uniform(0.15, 0.95), rng.Uniform(0.15, 0.95), rng.Uniform(0.15, 0.95));
  };
  const Vector3d a = colour(), b = colour();
  const auto pattern = rng.UniformInt(4);
  const PeriodicNoise coarse(rng, 4), medium(rng, 8), fine(rng, 32);
  const int checks = 2 * static_cast<int>(rng.UniformInt(1, 4));
  auto image = std::make_shared<core::Image<uint8_t>>(size_px, size_px, 3);
  for (int y = 0; y < size_px; ++y) {
    for (int x = 0; x < size_px; ++x) {
      const double u = (x + 0.5) / size_px, v = (y + 0.5) / size_px;
      double t = 0.0;
      switch (pattern) {
        case 0:  // Wood: rings along u bent by noise.
          t = 0.5 + 0.5 * std::sin(2 * kPi * (6 * v + 1.5 * coarse(u, v) + 0.3 * medium(u, v)));
          t = 0.7 * t + 0.3 * fine(u, v);
          break;
        case 1:  // Checker with a little noise.
          t = ((static_cast<int>(u * checks) + static_cast<int>(v * checks)) % 2 == 0) ? 0.15
                                                                                       : 0.85;
          t = 0.85 * t + 0.15 * fine(u, v);
          break;
        case 2:  // Cloth: a fine weave.
          t = 0.5 + 0.25 * std::sin(2 * kPi * 32 * u) * std::sin(2 * kPi * 32 * v) +
              0.25 * (medium(u, v) - 0.5);
          break;
        default:  // Stone: fractal noise.
          t = 0.5 * coarse(u, v) + 0.3 * medium(u, v) + 0.2 * fine(u, v);
          break;
      }
      t = std::clamp(t, 0.0, 1.0);
      const Vector3d c = (1 - t) * a + t * b;
      for (int k = 0; k < 3; ++k)
        (*image)(x, y, k) = static_cast<uint8_t>(std::lround(255.0 * std::clamp(c[k], 0.0, 1.0)));
    }
  }
  return image;
}

core::TriangleMesh MakeTable(double size_m, double period_m,
                             std::shared_ptr<const core::Image<uint8_t>> texture) {
  core::TriangleMesh mesh;
  const auto h = static_cast<float>(0.5 * size_m);
  const auto tiles = static_cast<float>(size_m / period_m);
  mesh.positions = {{-h, -h, 0}, {h, -h, 0}, {h, h, 0}, {-h, h, 0}};
  mesh.normals.assign(4, Vector3f::UnitZ());
  mesh.uvs = {{0, 0}, {tiles, 0}, {tiles, tiles}, {0, tiles}};
  mesh.triangles = {{0, 1, 2}, {0, 2, 3}};
  core::Material material;
  material.name = "table";
  material.diffuse_rgb = Vector3f::Ones();
  material.diffuse_texture = std::move(texture);
  mesh.materials.push_back(std::move(material));
  return mesh;
}

}  // namespace posebench::scenes::internal
