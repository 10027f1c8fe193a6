#include "render/silhouette.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <vector>

#include "core/error.h"

namespace posebench::render {
namespace {

using Eigen::Vector2d;

// floor and ceil for |v| < 2^31 without libm's calls (the truncation is exact in that range).
inline int FloorToInt(double v) {
  const int t = static_cast<int>(v);
  return t - (static_cast<double>(t) > v);
}
inline int CeilToInt(double v) {
  const int t = static_cast<int>(v);
  return t + (static_cast<double>(t) < v);
}

// Whether pixel x of a row lies on the inner side of the edge from e0 with direction (e.x, e_y):
// sign ((e1 - e0).x (p - e0).y - (e1 - e0).y (p - e0).x) >= 0, with row_e the row's product
// (e.x (y - e0.y)).
inline bool InsideEdge(double sign, double row_e, double e_y, double e0_x, int x) {
  return !(sign * (row_e - e_y * (x - e0_x)) < 0);
}

// Narrows [lo, hi] to the pixels of the row inside the edge (InsideEdge's arguments). Each IEEE
// operation in the edge value is monotone in x, so those pixels are an interval: its end is
// guessed from the real crossing and then moved until InsideEdge holds inside and fails just
// outside, so the span is exactly InsideEdge's (when the edge values are finite).
inline void ClipSpan(double sign, double row_e, double e_y, double e0_x, int& lo, int& hi) {
  if (lo > hi) return;
  auto inside = [&](int x) { return InsideEdge(sign, row_e, e_y, e0_x, x); };
  const double slope = -sign * e_y;
  if (slope == 0) {
    if (!inside(lo)) hi = lo - 1;
    return;
  }
  const double cross = e0_x + row_e / e_y;
  if (slope > 0) {  // Inside from some x on.
    int g = cross <= lo ? lo : cross > hi ? hi + 1 : CeilToInt(cross);
    while (g > lo && inside(g - 1)) --g;
    while (g <= hi && !inside(g)) ++g;
    lo = g;
  } else {  // Inside up to some x.
    int g = cross >= hi ? hi : cross < lo ? lo - 1 : FloorToInt(cross);
    while (g < hi && inside(g + 1)) ++g;
    while (g >= lo && !inside(g)) --g;
    hi = g;
  }
}

}  // namespace

Silhouette RasterizeSilhouette(std::span<const Eigen::Vector3d> p_camera,
                               std::span<const core::TriangleMesh::Triangle> triangles,
                               const core::PinholeIntrinsics& k, core::Image<uint8_t>& mask) {
  POSEBENCH_CHECK(mask.width() == k.width && mask.height() == k.height && mask.channels() == 1);
  Silhouette s;
  thread_local std::vector<Vector2d> uv;  // Kept per thread: no allocation per call.
  uv.resize(p_camera.size());
  for (size_t i = 0; i < p_camera.size(); ++i) uv[i] = k.Project(p_camera[i]);
  const int x_lo = -k.width, x_hi = 2 * k.width - 1, y_lo = -k.height, y_hi = 2 * k.height - 1;
  int bx0 = x_hi + 1, by0 = y_hi + 1, bx1 = x_lo - 1, by1 = y_lo - 1;
  for (const auto& tri : triangles) {
    if (p_camera[tri[0]].z() <= 0 || p_camera[tri[1]].z() <= 0 || p_camera[tri[2]].z() <= 0)
      continue;  // Not projectable; callers keep their meshes in front of the camera.
    const Vector2d& a = uv[tri[0]];
    const Vector2d& b = uv[tri[1]];
    const Vector2d& c = uv[tri[2]];
    // Pixel centres are the integer points. Most model triangles are smaller than a pixel, so
    // the ones whose bounding box holds no pixel centre of the search range are skipped first
    // (they set nothing; NaN boxes go on to the area test, which drops them).
    const double min_x = std::min({a.x(), b.x(), c.x()}), max_x = std::max({a.x(), b.x(), c.x()});
    const double min_y = std::min({a.y(), b.y(), c.y()}), max_y = std::max({a.y(), b.y(), c.y()});
    if (max_x < x_lo || min_x > x_hi || max_y < y_lo || min_y > y_hi) continue;
    // ceil and floor of the box clamped to the search range (as ints: the same as std::ceil and
    // std::floor there; a NaN coordinate clamps to the range's end).
    const int x0 = std::max(x_lo, CeilToInt(std::max(x_lo - 1.0, min_x)));
    const int x1 = std::min(x_hi, FloorToInt(std::min(x_hi + 1.0, max_x)));
    const int y0 = std::max(y_lo, CeilToInt(std::max(y_lo - 1.0, min_y)));
    const int y1 = std::min(y_hi, FloorToInt(std::min(y_hi + 1.0, max_y)));
    if (x0 > x1 || y0 > y1) continue;
    const double area = (b - a).x() * (c - a).y() - (b - a).y() * (c - a).x();
    if (area == 0.0 || !std::isfinite(area)) continue;
    const double sign = area > 0 ? 1.0 : -1.0;
    const Vector2d ab = b - a, bc = c - b, ca = a - c;
    // Rows of 4 or more candidate pixels go by spans (the coordinate bound keeps every edge value
    // finite, so the spans are exact).
    constexpr double kSpanBound = 1e7;
    const bool wide =
        x1 - x0 >= 3 && std::max({std::abs(a.x()), std::abs(a.y()), std::abs(b.x()),
                                  std::abs(b.y()), std::abs(c.x()), std::abs(c.y())}) < kSpanBound;
    for (int y = y0; y <= y1; ++y) {
      // Edge functions sign ((e1 - e0).x (p - e0).y - (e1 - e0).y (p - e0).x) with the row's
      // product taken out of the loop (the same arithmetic per pixel).
      const double row_ab = ab.x() * (y - a.y()), row_bc = bc.x() * (y - b.y()),
                   row_ca = ca.x() * (y - c.y());
      uint8_t* row = y >= 0 && y < k.height ? &mask(0, y) : nullptr;
      int first = x1 + 1, last = x0 - 1;
      if (wide) {
        // The row's pixels inside all three edges, found edge by edge from the real crossing
        // and checked at the ends with the per-pixel test.
        first = x0, last = x1;
        ClipSpan(sign, row_ab, ab.y(), a.x(), first, last);
        ClipSpan(sign, row_bc, bc.y(), b.x(), first, last);
        ClipSpan(sign, row_ca, ca.y(), c.x(), first, last);
        const int begin = std::max(first, 0), end = std::min(last, k.width - 1);
        if (row != nullptr && begin <= end)
          std::memset(row + begin, 255, static_cast<size_t>(end - begin + 1));
      } else {
        for (int x = x0; x <= x1; ++x) {
          if (!InsideEdge(sign, row_ab, ab.y(), a.x(), x) ||
              !InsideEdge(sign, row_bc, bc.y(), b.x(), x) ||
              !InsideEdge(sign, row_ca, ca.y(), c.x(), x))
            continue;
          first = std::min(first, x), last = x;
          if (row != nullptr && x >= 0 && x < k.width) row[x] = 255;
        }
      }
      if (last >= first) {
        bx0 = std::min(bx0, first), bx1 = std::max(bx1, last), by0 = std::min(by0, y),
        by1 = std::max(by1, y);
      }
    }
  }
  if (bx1 >= bx0) {
    s.bbox = {bx0, by0, bx1 - bx0, by1 - by0};
    s.col_begin = std::clamp(bx0, 0, k.width), s.col_end = std::clamp(bx1 + 1, 0, k.width);
    s.row_begin = std::clamp(by0, 0, k.height), s.row_end = std::clamp(by1 + 1, 0, k.height);
  }
  for (int y = s.row_begin; y < s.row_end; ++y) {
    const uint8_t* row = &mask(0, y);
    for (int x = s.col_begin; x < s.col_end; ++x) s.px_count += row[x] != 0;
  }
  return s;
}

}  // namespace posebench::render
