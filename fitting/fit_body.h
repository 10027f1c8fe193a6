// A body prepared for fitting: the rest mesh's vertex normals (for the visibility term, MSIG
// Eq. 19) and the leg intersection spheres (Eq. 21), computed once per body instead of once per
// frame. It refers to the BodyModel, which must outlive it.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "bodymodels/body_model.h"
#include "bodymodels/spheres.h"

namespace posebench::fitting {

class FitBody {
 public:
  explicit FitBody(const bodymodels::BodyModel& body,
                   const bodymodels::SphereOptions& sphere_options = {});
  // It keeps a pointer to the body: a temporary would dangle.
  explicit FitBody(bodymodels::BodyModel&& body,
                   const bodymodels::SphereOptions& sphere_options = {}) = delete;

  const bodymodels::BodyModel& body() const { return *body_; }
  size_t num_vertices() const { return body_->rest_mesh.num_vertices(); }
  // Area-weighted unit vertex normals of the rest mesh (the mesh's own when it has them).
  const std::vector<Eigen::Vector3f>& rest_normals() const { return rest_normals_; }
  // 2 x 15 spheres, left leg first (bodymodels::LegIntersectionSpheres).
  const std::vector<bodymodels::IntersectionSphere>& spheres() const { return spheres_; }

 private:
  const bodymodels::BodyModel* body_;
  std::vector<Eigen::Vector3f> rest_normals_;
  std::vector<bodymodels::IntersectionSphere> spheres_;
};

}  // namespace posebench::fitting
