#include "bodymodels/geodesics.h"

#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <queue>

#include "bodymodels/cache.h"
#include "bodymodels/internal/geometry.h"
#include "core/error.h"
#include "core/thread_pool.h"

namespace posebench::bodymodels {
namespace {

constexpr char kKernelMagic[8] = {'P', 'B', 'K', 'E', 'R', 'N', '0', '1'};
constexpr double kInfinity = std::numeric_limits<double>::infinity();

using QueueEntry = std::pair<double, uint32_t>;
using MinQueue = std::priority_queue<QueueEntry, std::vector<QueueEntry>, std::greater<>>;

// Dijkstra from `source` that only lowers entries of `distance` (a multi-source update); calls
// visit(v) for every vertex whose distance it lowered.
template <typename Visit>
void LowerDistances(const MeshGraph& graph, uint32_t source, double max_distance_m,
                    std::vector<double>& distance, const Visit& visit) {
  MinQueue queue;
  distance[source] = 0.0;
  visit(source);
  queue.emplace(0.0, source);
  while (!queue.empty()) {
    const auto [d, u] = queue.top();
    queue.pop();
    if (d > distance[u]) continue;
    for (uint32_t e = graph.offsets[u]; e < graph.offsets[u + 1]; ++e) {
      const uint32_t w = graph.neighbours[e];
      const double nd = d + graph.lengths_m[e];
      if (nd < distance[w] && nd <= max_distance_m) {
        distance[w] = nd;
        visit(w);
        queue.emplace(nd, w);
      }
    }
  }
}

}  // namespace

MeshGraph BuildMeshGraph(const core::TriangleMesh& mesh) {
  const auto lists = internal::VertexNeighbours(mesh);
  MeshGraph graph;
  graph.offsets.push_back(0);
  for (size_t v = 0; v < lists.size(); ++v) {
    for (uint32_t w : lists[v]) {
      graph.neighbours.push_back(w);
      graph.lengths_m.push_back(
          (mesh.positions[v].cast<double>() - mesh.positions[w].cast<double>()).norm());
    }
    graph.offsets.push_back(static_cast<uint32_t>(graph.neighbours.size()));
  }
  return graph;
}

std::vector<double> GeodesicDistances(const MeshGraph& graph, uint32_t source,
                                      double max_distance_m) {
  std::vector<double> distance(graph.num_vertices(), kInfinity);
  LowerDistances(graph, source, max_distance_m, distance, [](uint32_t) {});
  return distance;
}

GeodesicKernel BuildGeodesicKernel(const core::TriangleMesh& mesh,
                                   const GeodesicKernelOptions& options) {
  const MeshGraph graph = BuildMeshGraph(mesh);
  const size_t n = graph.num_vertices();
  if (options.num_points < 1 || static_cast<size_t>(options.num_points) > n)
    throw core::Error::BadInput("geodesic kernel: num_points",
                                core::StrCat("must be in [1, ", n, "]"));
  if (options.first_point >= n)
    throw core::Error::BadInput("geodesic kernel: first_point", "out of range");
  GeodesicKernel kernel;
  kernel.options = options;
  // Farthest-point sampling: each new point lowers the distance-to-U' field with a bounded
  // Dijkstra; the next point is the vertex furthest from U' (lowest index on ties).
  std::vector<double> distance(n, kInfinity);
  kernel.alpha.assign(n, 0);
  uint32_t next = options.first_point;
  for (int i = 0; i < options.num_points; ++i) {
    const auto index = static_cast<uint32_t>(i);
    kernel.point_vertices.push_back(next);
    LowerDistances(graph, next, kInfinity, distance, [&](uint32_t v) { kernel.alpha[v] = index; });
    double far = -1.0;
    for (uint32_t v = 0; v < n; ++v)
      if (distance[v] > far) {
        far = distance[v];
        next = v;
      }
    kernel.max_vertex_to_point_m = far;
  }
  if (!std::isfinite(kernel.max_vertex_to_point_m))
    throw core::Error::BadInput("geodesic kernel", "mesh is not connected");

  // Kernel rows (Eq. 9), each from a Dijkstra bounded at the cut-off; rows are independent, so
  // they run in parallel and land in per-row buffers (identical for any thread count).
  std::vector<int32_t> point_of_vertex(n, -1);
  for (size_t i = 0; i < kernel.point_vertices.size(); ++i)
    point_of_vertex[kernel.point_vertices[i]] = static_cast<int32_t>(i);
  const double cutoff = options.cutoff_sigmas * options.sigma_m;
  const size_t m = kernel.point_vertices.size();
  std::vector<std::vector<std::pair<uint32_t, float>>> rows(m);
  core::ParallelFor(0, static_cast<int64_t>(m), 16, [&](int64_t b, int64_t e) {
    std::vector<double> d(n, kInfinity);
    std::vector<uint32_t> touched;
    for (int64_t i = b; i < e; ++i) {
      touched.clear();
      LowerDistances(graph, kernel.point_vertices[static_cast<size_t>(i)], cutoff, d,
                     [&](uint32_t v) { touched.push_back(v); });
      std::vector<std::pair<uint32_t, double>> entries;
      for (uint32_t v : touched) {
        if (point_of_vertex[v] < 0 || d[v] == kInfinity) continue;
        entries.emplace_back(static_cast<uint32_t>(point_of_vertex[v]),
                             std::exp(-d[v] * d[v] / (2.0 * options.sigma_m * options.sigma_m)));
        d[v] = kInfinity;
      }
      for (uint32_t v : touched) d[v] = kInfinity;
      std::sort(entries.begin(), entries.end());
      entries.erase(std::unique(entries.begin(), entries.end(),
                                [](const auto& x, const auto& y) { return x.first == y.first; }),
                    entries.end());
      double z = 0.0;
      for (const auto& [j, k] : entries) z += k;
      auto& row = rows[static_cast<size_t>(i)];
      for (const auto& [j, k] : entries) row.emplace_back(j, static_cast<float>(k / z));
    }
  });
  std::vector<int32_t> row_begin = {0}, neighbour;
  std::vector<double> weight;  // Float-rounded, as the kernel files store them.
  for (const auto& row : rows) {
    for (const auto& [j, k] : row) {
      neighbour.push_back(static_cast<int32_t>(j));
      weight.push_back(k);
    }
    row_begin.push_back(static_cast<int32_t>(neighbour.size()));
  }
  kernel.matrix = core::SparseKernel::FromRows(static_cast<int>(m), std::move(row_begin),
                                               std::move(neighbour), std::move(weight));
  for (uint32_t v : kernel.point_vertices) kernel.embedding_m.push_back(mesh.positions[v]);
  return kernel;
}

namespace {
template <typename T>
void PutVector(ByteWriter& w, const std::vector<T>& values) {
  w.Put(static_cast<uint64_t>(values.size()));
  w.PutBytes(values.data(), values.size() * sizeof(T));
}
template <typename T>
bool GetVector(ByteReader& r, std::vector<T>& values) {
  uint64_t size = 0;
  if (!r.Get(size) || size > (uint64_t{1} << 32)) return false;
  values.resize(static_cast<size_t>(size));
  return r.GetBytes(values.data(), values.size() * sizeof(T));
}
}  // namespace

std::string EncodeGeodesicKernel(const GeodesicKernel& kernel, uint64_t key) {
  ByteWriter w;
  w.PutBytes(kKernelMagic, sizeof(kKernelMagic));
  w.Put(key);
  w.Put(static_cast<int64_t>(kernel.options.num_points));
  w.Put(kernel.options.sigma_m);
  w.Put(kernel.options.cutoff_sigmas);
  w.Put(kernel.options.first_point);
  w.Put(kernel.max_vertex_to_point_m);
  PutVector(w, kernel.point_vertices);
  PutVector(w, kernel.alpha);
  const core::SparseKernel& k = kernel.matrix;
  PutVector(w, std::vector<uint32_t>(k.row_begin.begin(), k.row_begin.end()));
  PutVector(w, std::vector<uint32_t>(k.neighbour.begin(), k.neighbour.end()));
  PutVector(w, std::vector<float>(k.weight.begin(), k.weight.end()));  // Exact: float-valued.
  std::vector<float> embedding;
  for (const auto& p : kernel.embedding_m) embedding.insert(embedding.end(), {p.x(), p.y(), p.z()});
  PutVector(w, embedding);
  return w.bytes();
}

bool DecodeGeodesicKernel(const std::string& bytes, uint64_t key, GeodesicKernel& kernel) {
  ByteReader r(bytes);
  char magic[sizeof(kKernelMagic)];
  uint64_t file_key = 0;
  if (!r.GetBytes(magic, sizeof(magic)) || std::memcmp(magic, kKernelMagic, sizeof(magic)) != 0)
    return false;
  if (!r.Get(file_key) || file_key != key) return false;
  GeodesicKernel out;
  int64_t num_points = 0;
  std::vector<float> embedding, values;
  std::vector<uint32_t> row_offsets, neighbours;
  if (!r.Get(num_points) || !r.Get(out.options.sigma_m) || !r.Get(out.options.cutoff_sigmas) ||
      !r.Get(out.options.first_point) || !r.Get(out.max_vertex_to_point_m) ||
      !GetVector(r, out.point_vertices) || !GetVector(r, out.alpha) || !GetVector(r, row_offsets) ||
      !GetVector(r, neighbours) || !GetVector(r, values) || !GetVector(r, embedding) || !r.AtEnd())
    return false;
  out.options.num_points = static_cast<int>(num_points);
  if (embedding.size() != 3 * out.point_vertices.size() ||
      row_offsets.size() != out.point_vertices.size() + 1 || out.point_vertices.empty() ||
      out.point_vertices.size() > static_cast<size_t>(std::numeric_limits<int32_t>::max()))
    return false;
  for (const uint32_t x : row_offsets)
    if (x > static_cast<uint32_t>(std::numeric_limits<int32_t>::max())) return false;
  try {
    // A damaged file's rows are refused like any other damage: the kernel is then rebuilt.
    out.matrix =
        core::SparseKernel::FromRows(static_cast<int>(out.point_vertices.size()),
                                     std::vector<int32_t>(row_offsets.begin(), row_offsets.end()),
                                     std::vector<int32_t>(neighbours.begin(), neighbours.end()),
                                     std::vector<double>(values.begin(), values.end()));
  } catch (const core::Error&) {
    return false;
  }
  for (size_t i = 0; i < out.point_vertices.size(); ++i)
    out.embedding_m.emplace_back(embedding[3 * i], embedding[3 * i + 1], embedding[3 * i + 2]);
  kernel = std::move(out);
  return true;
}

uint64_t GeodesicKernelKey(const core::TriangleMesh& mesh, const GeodesicKernelOptions& options) {
  ByteWriter w;
  w.Put(kKernelAlgorithmVersion);
  w.Put(static_cast<int64_t>(options.num_points));
  w.Put(options.sigma_m);
  w.Put(options.cutoff_sigmas);
  w.Put(options.first_point);
  return HashBytes(w.bytes(), HashMesh(mesh));
}

GeodesicKernel LoadOrBuildGeodesicKernel(const core::TriangleMesh& mesh, const std::string& name,
                                         const GeodesicKernelOptions& options, bool rebuild,
                                         bool* from_cache) {
  const uint64_t key = GeodesicKernelKey(mesh, options);
  char hex[17];
  std::snprintf(hex, sizeof(hex), "%016llx", static_cast<unsigned long long>(key));
  const std::filesystem::path file =
      CacheDirectory() / core::StrCat("kernel-", name, "-", hex, ".bin");
  GeodesicKernel kernel;
  if (!rebuild) {
    if (const auto bytes = ReadCacheFile(file);
        bytes && DecodeGeodesicKernel(*bytes, key, kernel)) {
      if (from_cache != nullptr) *from_cache = true;
      return kernel;
    }
  }
  kernel = BuildGeodesicKernel(mesh, options);
  WriteCacheFile(file, EncodeGeodesicKernel(kernel, key));
  if (from_cache != nullptr) *from_cache = false;
  return kernel;
}

}  // namespace posebench::bodymodels
