// The canonical body of a human dataset, what correspondences are predicted and scored on: the
// base body named by the dataset's dataset.json ("body": makehuman or capsule) in its rest pose
// (the 'Vitruvian' embedding of the MSIG paper, §5.1.1), its MSIG discretisation of
// "discretisation_points" points (bodymodels/geodesics.h; alpha maps every vertex to a point), the
// table of geodesic distances between every pair of points (Dijkstra on the mesh's edge graph, as
// the MSIG paper does, §3), the body-part label of every vertex and snapping of canonical points
// to their nearest rest-pose vertex. The table (V'^2 floats, 36 MB at 3,000 points) takes a few
// seconds to build and is cached in the user cache folder (bodymodels/cache.h) under a key of the
// mesh, the discretisation and kGeodesicTableVersion.
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "bodymodels/geodesics.h"
#include "core/mesh.h"
#include "metrics/correspondence_metrics.h"

namespace posebench::methods {

inline constexpr uint64_t kGeodesicTableVersion = 1;

class CanonicalBody {
 public:
  // Loads (and caches in-process) the body of the dataset in `dataset_dir`. Bad-input Error naming
  // dataset.json when it has no correspondences ("discretisation_points" 0) or names an unknown
  // body.
  static std::shared_ptr<const CanonicalBody> ForDataset(const std::filesystem::path& dataset_dir);
  // The body by name ("makehuman", "capsule") with a discretisation of num_points points.
  static std::shared_ptr<const CanonicalBody> Load(const std::string& body_name, int num_points);

  const std::string& name() const { return name_; }
  const core::TriangleMesh& rest_mesh() const { return rest_mesh_; }
  const bodymodels::GeodesicKernel& kernel() const { return kernel_; }
  const metrics::GeodesicTable& table() const { return table_; }
  const std::vector<int32_t>& vertex_parts() const { return vertex_parts_; }
  size_t num_vertices() const { return rest_mesh_.positions.size(); }
  // The discretisation point of a vertex (alpha).
  uint32_t PointOfVertex(uint32_t vertex) const { return kernel_.alpha[vertex]; }
  // The rest-pose vertex nearest to a canonical point (Euclidean, metres).
  uint32_t NearestVertex(const Eigen::Vector3f& canonical_m) const;

  ~CanonicalBody();

 private:
  CanonicalBody() = default;
  struct Index;
  std::string name_;
  core::TriangleMesh rest_mesh_;
  bodymodels::GeodesicKernel kernel_;
  metrics::GeodesicTable table_;
  std::vector<int32_t> vertex_parts_;
  std::unique_ptr<Index> index_;
};

// The geodesic distance table between the points of `kernel` on `mesh` (uncached).
metrics::GeodesicTable BuildGeodesicTable(const core::TriangleMesh& mesh,
                                          const bodymodels::GeodesicKernel& kernel);

}  // namespace posebench::methods
