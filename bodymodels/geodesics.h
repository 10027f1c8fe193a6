// Surface metric of the MSIG paper (§3): geodesic distances by Dijkstra on the mesh's edge graph
// (as the paper does), a near-uniform discretisation U' of V' vertices by farthest-point sampling,
// the map alpha from every vertex to its nearest discretisation point, the sparse kernel matrix K
// of Eq. 9-10, and the 'Vitruvian' embedding (rest-pose positions) used for leaf modes (§5.1.1).
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/mesh.h"
#include "core/sparse_kernel.h"

namespace posebench::bodymodels {

// The edge graph of a mesh in compressed rows: neighbours of v are
// neighbours[offsets[v] .. offsets[v + 1]), with edge lengths in metres.
struct MeshGraph {
  std::vector<uint32_t> offsets;
  std::vector<uint32_t> neighbours;
  std::vector<double> lengths_m;
  size_t num_vertices() const { return offsets.empty() ? 0 : offsets.size() - 1; }
};
MeshGraph BuildMeshGraph(const core::TriangleMesh& mesh);

// Dijkstra from `source`: shortest edge-path length to every vertex (infinity if unreachable).
// Stops exploring beyond max_distance_m (those vertices stay at infinity).
std::vector<double> GeodesicDistances(const MeshGraph& graph, uint32_t source,
                                      double max_distance_m = 1e300);

struct GeodesicKernelOptions {
  int num_points = 3000;       // V', the discretisation size.
  double sigma_m = 0.03;       // Kernel bandwidth, paper §3: 3 cm.
  double cutoff_sigmas = 3.0;  // Entries with d > cutoff_sigmas * sigma are dropped (the
                               // unnormalised kernel there is below exp(-4.5) = 0.011).
  uint32_t first_point = 0;    // Vertex the farthest-point sampling starts from.
};

struct GeodesicKernel {
  GeodesicKernelOptions options;
  std::vector<uint32_t> point_vertices;  // U': vertex index of each discretisation point.
  std::vector<uint32_t> alpha;           // Per vertex: index of its nearest point (geodesically).
  // K (Eq. 10 with a variable neighbour count): row i holds the points j with d(u'_i, u'_j) <=
  // cutoff, in increasing j, weights exp(-d^2 / (2 sigma^2)) / Z_i rounded to float, Z_i making
  // the row sum 1. The matrix forest::MsigObjective scores with, alpha giving each sample's bin.
  core::SparseKernel matrix;
  // The Vitruvian embedding: rest-pose position (metres) of each discretisation point.
  std::vector<Eigen::Vector3f> embedding_m;
  double max_vertex_to_point_m = 0.0;  // Covering radius of the discretisation.

  size_t num_points() const { return point_vertices.size(); }
  size_t num_nonzeros() const { return matrix.num_nonzeros(); }
};

GeodesicKernel BuildGeodesicKernel(const core::TriangleMesh& mesh,
                                   const GeodesicKernelOptions& options = {});

// Kernel files: "PBKERN" magic, version, key, then the arrays (K's rows as uint32 offsets,
// uint32 neighbours and float weights). Same kernel -> same bytes.
std::string EncodeGeodesicKernel(const GeodesicKernel& kernel, uint64_t key);
bool DecodeGeodesicKernel(const std::string& bytes, uint64_t key, GeodesicKernel& kernel);

inline constexpr uint64_t kKernelAlgorithmVersion = 1;
uint64_t GeodesicKernelKey(const core::TriangleMesh& mesh, const GeodesicKernelOptions& options);

// The kernel for `mesh` from the user cache, built and written when absent or stale (or when
// rebuild is set). `from_cache` tells which happened.
GeodesicKernel LoadOrBuildGeodesicKernel(const core::TriangleMesh& mesh, const std::string& name,
                                         const GeodesicKernelOptions& options, bool rebuild,
                                         bool* from_cache = nullptr);

}  // namespace posebench::bodymodels
