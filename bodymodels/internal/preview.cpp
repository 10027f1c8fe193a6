#include "bodymodels/internal/preview.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace posebench::bodymodels::internal {

PreviewCanvas::PreviewCanvas(int width, int height, Eigen::Vector3f background)
    : image_(width, height, 3),
      depth_(static_cast<size_t>(width) * static_cast<size_t>(height),
             -std::numeric_limits<float>::infinity()) {
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x)
      for (int c = 0; c < 3; ++c)
        image_(x, y, c) = static_cast<uint8_t>(std::lround(255.0f * background[c]));
}

Eigen::Vector2f PreviewCanvas::Project(const Eigen::Vector3f& p, const Eigen::Matrix3f& rotation,
                                       float scale, Eigen::Vector2f offset) const {
  const Eigen::Vector3f q = rotation * p;
  return offset + scale * Eigen::Vector2f(q.x(), -q.y());
}

void PreviewCanvas::DrawMesh(const core::TriangleMesh& mesh,
                             const std::vector<Eigen::Vector3f>& vertex_rgb,
                             const Eigen::Matrix3f& rotation, float scale_px_per_m,
                             Eigen::Vector2f offset_px) {
  const int w = image_.width(), h = image_.height();
  const Eigen::Vector3f light = Eigen::Vector3f(0.3f, 0.5f, 1.0f).normalized();
  for (const auto& t : mesh.triangles) {
    Eigen::Vector3f q[3];
    for (int k = 0; k < 3; ++k) q[k] = rotation * mesh.positions[t[static_cast<size_t>(k)]];
    const Eigen::Vector3f n = (q[1] - q[0]).cross(q[2] - q[0]);
    if (n.z() <= 0.0f) continue;  // Back-facing (triangles are counter-clockwise from outside).
    const float shade = 0.3f + 0.7f * std::max(0.0f, n.normalized().dot(light));
    Eigen::Vector2f s[3];
    for (int k = 0; k < 3; ++k)
      s[k] = offset_px + scale_px_per_m * Eigen::Vector2f(q[k].x(), -q[k].y());
    const int x0 =
        std::max(0, static_cast<int>(std::floor(std::min({s[0].x(), s[1].x(), s[2].x()}))));
    const int x1 =
        std::min(w - 1, static_cast<int>(std::ceil(std::max({s[0].x(), s[1].x(), s[2].x()}))));
    const int y0 =
        std::max(0, static_cast<int>(std::floor(std::min({s[0].y(), s[1].y(), s[2].y()}))));
    const int y1 =
        std::min(h - 1, static_cast<int>(std::ceil(std::max({s[0].y(), s[1].y(), s[2].y()}))));
    const float area =
        (s[1] - s[0]).x() * (s[2] - s[0]).y() - (s[1] - s[0]).y() * (s[2] - s[0]).x();
    if (std::abs(area) < 1e-12f) continue;
    for (int y = y0; y <= y1; ++y) {
      for (int x = x0; x <= x1; ++x) {
        const Eigen::Vector2f p(static_cast<float>(x), static_cast<float>(y));
        float b[3];
        for (int k = 0; k < 3; ++k) {
          const Eigen::Vector2f& u = s[(k + 1) % 3];
          const Eigen::Vector2f& v = s[(k + 2) % 3];
          b[k] = ((v - u).x() * (p - u).y() - (v - u).y() * (p - u).x()) / area;
        }
        if (b[0] < 0 || b[1] < 0 || b[2] < 0) continue;
        const float z = b[0] * q[0].z() + b[1] * q[1].z() + b[2] * q[2].z();
        float& depth =
            depth_[static_cast<size_t>(y) * static_cast<size_t>(w) + static_cast<size_t>(x)];
        if (z <= depth) continue;
        depth = z;
        Eigen::Vector3f rgb = Eigen::Vector3f::Zero();
        for (int k = 0; k < 3; ++k) rgb += b[k] * vertex_rgb[t[static_cast<size_t>(k)]];
        for (int c = 0; c < 3; ++c)
          image_(x, y, c) =
              static_cast<uint8_t>(std::clamp(std::lround(255.0f * shade * rgb[c]), 0l, 255l));
      }
    }
  }
}

void PreviewCanvas::DrawDisc(const Eigen::Vector3f& p, const Eigen::Matrix3f& rotation,
                             float scale_px_per_m, Eigen::Vector2f offset_px, float radius_px,
                             const Eigen::Vector3f& rgb) {
  const Eigen::Vector2f c = Project(p, rotation, scale_px_per_m, offset_px);
  const int r = static_cast<int>(std::ceil(radius_px));
  for (int y = static_cast<int>(c.y()) - r; y <= static_cast<int>(c.y()) + r; ++y)
    for (int x = static_cast<int>(c.x()) - r; x <= static_cast<int>(c.x()) + r; ++x) {
      if (!image_.view().Contains(x, y)) continue;
      if ((Eigen::Vector2f(static_cast<float>(x), static_cast<float>(y)) - c).norm() > radius_px)
        continue;
      for (int k = 0; k < 3; ++k)
        image_(x, y, k) = static_cast<uint8_t>(std::lround(255.0f * rgb[k]));
    }
}

void PreviewCanvas::DrawLine(const Eigen::Vector3f& a, const Eigen::Vector3f& b,
                             const Eigen::Matrix3f& rotation, float scale_px_per_m,
                             Eigen::Vector2f offset_px, const Eigen::Vector3f& rgb) {
  const Eigen::Vector2f pa = Project(a, rotation, scale_px_per_m, offset_px);
  const Eigen::Vector2f pb = Project(b, rotation, scale_px_per_m, offset_px);
  const int steps = std::max(1, static_cast<int>((pb - pa).norm() * 2.0f));
  for (int i = 0; i <= steps; ++i) {
    const Eigen::Vector2f p = pa + (pb - pa) * (static_cast<float>(i) / static_cast<float>(steps));
    const int x = static_cast<int>(std::lround(p.x())), y = static_cast<int>(std::lround(p.y()));
    if (!image_.view().Contains(x, y)) continue;
    for (int k = 0; k < 3; ++k)
      image_(x, y, k) = static_cast<uint8_t>(std::lround(255.0f * rgb[k]));
  }
}

Eigen::Matrix3f FrontView() {
  return Eigen::Matrix3f::Identity();
}

Eigen::Matrix3f BackView() {
  Eigen::Matrix3f r = Eigen::Matrix3f::Identity();
  r(0, 0) = -1.0f;
  r(2, 2) = -1.0f;
  return r;
}

Eigen::Vector3f HeatColour(float t) {
  t = std::clamp(t, 0.0f, 1.0f);
  const Eigen::Vector3f stops[5] = {{0.1f, 0.2f, 0.9f},
                                    {0.1f, 0.8f, 0.9f},
                                    {0.2f, 0.85f, 0.2f},
                                    {0.95f, 0.9f, 0.1f},
                                    {0.9f, 0.1f, 0.1f}};
  const float x = t * 4.0f;
  const int i = std::min(3, static_cast<int>(x));
  return stops[i] + (x - static_cast<float>(i)) * (stops[i + 1] - stops[i]);
}

Eigen::Vector3f LabelColour(int k) {
  // 32 hand-picked colours; neighbouring part indices differ strongly.
  static const uint32_t kPalette[32] = {
      0xe6194b, 0x3cb44b, 0xffe119, 0x4363d8, 0xf58231, 0x911eb4, 0x46f0f0, 0xf032e6,
      0xbcf60c, 0xfabebe, 0x008080, 0xe6beff, 0x9a6324, 0xfffac8, 0x800000, 0xaaffc3,
      0x808000, 0xffd8b1, 0x000075, 0x808080, 0x1f77b4, 0xff7f0e, 0x2ca02c, 0xd62728,
      0x9467bd, 0x8c564b, 0xe377c2, 0x7f7f7f, 0xbcbd22, 0x17becf, 0x393b79, 0xffffff};
  const uint32_t c = kPalette[static_cast<uint32_t>(k) % 32u];
  return Eigen::Vector3f(static_cast<float>((c >> 16) & 255u), static_cast<float>((c >> 8) & 255u),
                         static_cast<float>(c & 255u)) /
         255.0f;
}

}  // namespace posebench::bodymodels::internal
