#include "bodymodels/internal/geometry.h"

#include <algorithm>
#include <map>
#include <numeric>
#include <utility>

namespace posebench::bodymodels::internal {

std::vector<SectionLoop> CrossSection(const core::TriangleMesh& mesh, const Eigen::Vector3d& origin,
                                      const Eigen::Vector3d& normal) {
  const size_t nt = mesh.num_triangles();
  std::vector<double> s(mesh.num_vertices());
  for (size_t v = 0; v < s.size(); ++v)
    s[v] = (mesh.positions[v].cast<double>() - origin).dot(normal);
  std::vector<uint32_t> parent(nt);
  std::iota(parent.begin(), parent.end(), 0u);
  auto find = [&](uint32_t x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  };
  std::map<std::pair<uint32_t, uint32_t>, uint32_t> edge_owner;
  std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> segment(nt);
  std::vector<bool> crossed(nt, false);
  for (uint32_t t = 0; t < nt; ++t) {
    const auto& tri = mesh.triangles[t];
    Eigen::Vector3d points[2];
    int n = 0;
    for (int k = 0; k < 3; ++k) {
      const uint32_t a = tri[static_cast<size_t>(k)], b = tri[static_cast<size_t>((k + 1) % 3)];
      if ((s[a] >= 0.0) == (s[b] >= 0.0)) continue;
      const double u = s[a] / (s[a] - s[b]);
      if (n < 2)
        points[n++] = mesh.positions[a].cast<double>() +
                      u * (mesh.positions[b] - mesh.positions[a]).cast<double>();
      const auto key = std::minmax(a, b);
      const auto [it, inserted] = edge_owner.emplace(key, t);
      if (!inserted) {
        const uint32_t x = find(it->second), y = find(t);
        if (x != y) parent[std::max(x, y)] = std::min(x, y);
      }
    }
    if (n == 2) {
      crossed[t] = true;
      segment[t] = {points[0], points[1]};
    }
  }
  std::map<uint32_t, SectionLoop> loops;
  for (uint32_t t = 0; t < nt; ++t) {
    if (!crossed[t]) continue;
    SectionLoop& loop = loops[find(t)];
    const auto& [a, b] = segment[t];
    const double len = (b - a).norm();
    loop.centroid += len * 0.5 * (a + b);
    loop.length_m += len;
    loop.min = loop.min.cwiseMin(a).cwiseMin(b);
    loop.max = loop.max.cwiseMax(a).cwiseMax(b);
  }
  std::vector<SectionLoop> result;
  for (auto& [root, loop] : loops) {
    if (loop.length_m <= 0.0) continue;
    loop.centroid /= loop.length_m;
    result.push_back(loop);
  }
  return result;
}

namespace {

// Crossings of the ray p + t d (t > 0) with the mesh (Moller-Trumbore).
int RayCrossings(const core::TriangleMesh& mesh, const Eigen::Vector3d& p,
                 const Eigen::Vector3d& d) {
  int crossings = 0;
  for (const auto& tri : mesh.triangles) {
    const Eigen::Vector3d a = mesh.positions[tri[0]].cast<double>();
    const Eigen::Vector3d e1 = mesh.positions[tri[1]].cast<double>() - a;
    const Eigen::Vector3d e2 = mesh.positions[tri[2]].cast<double>() - a;
    const Eigen::Vector3d h = d.cross(e2);
    const double det = e1.dot(h);
    if (std::abs(det) < 1e-15) continue;
    const Eigen::Vector3d s = p - a;
    const double u = s.dot(h) / det;
    if (u < 0.0 || u > 1.0) continue;
    const Eigen::Vector3d q = s.cross(e1);
    const double v = d.dot(q) / det;
    if (v < 0.0 || u + v > 1.0) continue;
    if (e2.dot(q) / det > 0.0) ++crossings;
  }
  return crossings;
}

}  // namespace

bool PointInsideMesh(const core::TriangleMesh& mesh, const Eigen::Vector3d& point) {
  // Three fixed generic directions, so that no ray runs along the mesh's planes of symmetry.
  const Eigen::Vector3d directions[3] = {Eigen::Vector3d(0.5773, 0.6071, 0.5461).normalized(),
                                         Eigen::Vector3d(-0.7071, 0.1312, 0.6947).normalized(),
                                         Eigen::Vector3d(0.2113, -0.9487, 0.2352).normalized()};
  int votes = 0;
  for (const auto& d : directions) votes += RayCrossings(mesh, point, d) % 2;
  return votes >= 2;
}

double DistanceToSegment(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                         const Eigen::Vector3d& b, double* t) {
  const Eigen::Vector3d ab = b - a;
  const double len2 = ab.squaredNorm();
  double u = len2 > 0.0 ? (p - a).dot(ab) / len2 : 0.0;
  u = std::clamp(u, 0.0, 1.0);
  if (t != nullptr) *t = u;
  return (a + u * ab - p).norm();
}

std::vector<std::vector<uint32_t>> VertexNeighbours(const core::TriangleMesh& mesh) {
  std::vector<std::vector<uint32_t>> neighbours(mesh.num_vertices());
  for (const auto& t : mesh.triangles) {
    for (int k = 0; k < 3; ++k) {
      const uint32_t a = t[static_cast<size_t>(k)], b = t[static_cast<size_t>((k + 1) % 3)];
      neighbours[a].push_back(b);
      neighbours[b].push_back(a);
    }
  }
  for (auto& list : neighbours) {
    std::sort(list.begin(), list.end());
    list.erase(std::unique(list.begin(), list.end()), list.end());
  }
  return neighbours;
}

}  // namespace posebench::bodymodels::internal
