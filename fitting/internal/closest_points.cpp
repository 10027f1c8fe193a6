#include "fitting/internal/closest_points.h"

#include <cmath>

#include <nanoflann.hpp>

namespace posebench::fitting::internal {
namespace {

struct VertexCloud {
  const std::vector<Eigen::Vector3d>* points;
  size_t kdtree_get_point_count() const { return points->size(); }
  double kdtree_get_pt(size_t index, size_t dim) const {
    return (*points)[index][static_cast<Eigen::Index>(dim)];
  }
  template <class Box>
  bool kdtree_get_bbox(Box&) const {
    return false;
  }
};

using KdTree =
    nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, VertexCloud>,
                                        VertexCloud, 3, uint32_t>;

}  // namespace

ClosestPoints ClosestVisibleVertices(const FitBody& body, const bodymodels::PoseVector& theta,
                                     std::span<const Eigen::Vector3d> depth_points_m,
                                     const FitOptions& options) {
  const bodymodels::BodyModel& model = body.body();
  bodymodels::LimbTransforms<double> limbs;
  bodymodels::ForwardKinematics<double>(model.rig.joints_m, theta.data(), &limbs, nullptr);
  // Posed vertices facing the camera: blended normal · viewing ray < 0 (the hard test of Eq. 18).
  std::vector<Eigen::Vector3d> visible;
  std::vector<uint32_t> visible_vertex;
  for (size_t v = 0; v < model.rest_mesh.num_vertices(); ++v) {
    const bodymodels::VertexWeights& vw = model.rig.weights[v];
    const Eigen::Vector3d x = bodymodels::SkinVertex(limbs, model.rest_mesh.positions[v], vw);
    if (BlendNormal(limbs, body.rest_normals()[v], vw).dot(x) < 0.0) {
      visible.push_back(x);
      visible_vertex.push_back(static_cast<uint32_t>(v));
    }
  }
  ClosestPoints out;
  if (visible.empty()) return out;
  const VertexCloud cloud{&visible};
  KdTree tree(3, cloud, nanoflann::KDTreeSingleIndexAdaptorParams(10));
  tree.buildIndex();

  std::vector<size_t> usable;
  for (size_t i = 0; i < depth_points_m.size(); ++i)
    if (depth_points_m[i].allFinite() && depth_points_m[i].z() > 0.0) usable.push_back(i);
  size_t keep = usable.size();
  if (options.max_correspondences > 0)
    keep = std::min(keep, static_cast<size_t>(options.max_correspondences));
  if (keep == 0) return out;
  const double factor = static_cast<double>(usable.size()) / static_cast<double>(keep);
  const double max_sq = options.icp_max_distance_m * options.icp_max_distance_m;
  const double eta_sq = options.geman_mcclure_scale_m * options.geman_mcclure_scale_m;
  const double dropped_rho = GemanMcClure(max_sq, eta_sq);
  out.points.reserve(keep);
  for (size_t k = 0; k < keep; ++k) {
    const Eigen::Vector3d& y = depth_points_m[usable[k * usable.size() / keep]];
    const double weight = DepthWeight(y, options) * factor;
    uint32_t index = 0;
    double distance_sq = 0.0;
    tree.knnSearch(y.data(), 1, &index, &distance_sq);
    if (distance_sq > max_sq) {
      out.dropped_energy += weight * dropped_rho;
      continue;
    }
    out.points.push_back({y, ViewingRay(y), visible_vertex[index], weight});
  }
  return out;
}

}  // namespace posebench::fitting::internal
