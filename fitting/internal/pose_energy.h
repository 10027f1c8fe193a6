// The energy of the MSIG paper's Eq. 22 as a function of θ for fixed correspondences, with its
// exact gradient, by reverse accumulation: each correspondence's term is differentiated by Ceres
// jets (6 wide) in its skinned position and blended normal; the transpose of skinning (Eq. 16 is
// linear in the limb transforms) carries those derivatives to the limb transforms; and the reverse
// pass of the forward kinematics (kinematics_adjoint.h, jets through lbs.h's quaternion
// matrices) carries them to θ. So a correspondence costs a few hundred flops and the kinematics a
// few thousand, instead of 96-wide jets through the whole skinning.
#pragma once

#include <memory>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "bodymodels/lbs.h"
#include "fitting/correspondence.h"
#include "fitting/fit_body.h"
#include "fitting/fit_pose.h"
#include "fitting/pose_prior.h"

namespace posebench::fitting::internal {

// One term of Eq. 19.
struct DataPoint {
  Eigen::Vector3d point_m;  // x_i, camera frame.
  Eigen::Vector3d ray;      // A_i: unit viewing ray of x_i (the camera centre is the origin).
  uint32_t vertex = 0;
  double weight = 0.0;  // w_i: z_i² (or 1) x confidence x the subsampling factor.
};

// The usable correspondences (finite point with z > 0, weight > 0), evenly subsampled to
// options.max_correspondences; `usable` (when not null) receives the count before subsampling.
// Throws a bad-input Error
// naming the first correspondence whose vertex is not in the body.
std::vector<DataPoint> MakeDataPoints(std::span<const Correspondence> correspondences,
                                      size_t num_vertices, const FitOptions& options,
                                      int* usable = nullptr);

// w_i of a point: z² when depth weighting, else 1.
double DepthWeight(const Eigen::Vector3d& point_m, const FitOptions& options);
// The unit viewing ray of a point (camera at the origin).
Eigen::Vector3d ViewingRay(const Eigen::Vector3d& point_m);

// The rest normal turned by the skinning blend of the limbs' linear parts, unnormalised: the
// posed normal of the visibility term (exact where one limb moves the vertex).
Eigen::Vector3d BlendNormal(const bodymodels::LimbTransforms<double>& limbs,
                            const Eigen::Vector3f& rest_normal,
                            const bodymodels::VertexWeights& weights);

// Geman–McClure ρ(e) = e² / (e² + η²) of a squared distance.
template <typename T>
T GemanMcClure(const T& squared_distance, double eta_sq) {
  return squared_distance / (squared_distance + T(eta_sq));
}

// One bracket of Eq. 19: V ρ(‖x - y‖) + (1 - V) τ with V = σ_β(-n̂ᵀA), n̂ = m / ‖m‖; x the
// skinned vertex and m its blended (unnormalised) normal.
template <typename T>
T PointEnergy(const Eigen::Matrix<T, 3, 1>& x, const Eigen::Matrix<T, 3, 1>& m, const DataPoint& p,
              double eta_sq, double beta, double tau) {
  using std::exp;
  const T rho = GemanMcClure<T>((x - p.point_m.cast<T>()).squaredNorm(), eta_sq);
  const T facing = m.dot(p.ray.cast<T>()) / m.norm();
  const T visible = T(1.0) / (T(1.0) + exp(T(beta) * facing));
  return visible * rho + (T(1.0) - visible) * T(tau);
}

class PoseEnergy {
 public:
  PoseEnergy(const FitBody& body, const GaussianPosePrior& prior, const FitOptions& options);

  // Replaces the correspondences; `constant_data` is added to the data term as it is (ICP's
  // dropped pairs).
  void SetDataPoints(std::vector<DataPoint> points, double constant_data = 0.0);
  const std::vector<DataPoint>& data_points() const { return points_; }

  // E(θ) of Eq. 22 for the 96 values at theta; when gradient is not null, dE/dθ (96 values).
  double Evaluate(const double* theta, double* gradient, FitEnergy* terms = nullptr) const;

 private:
  const FitBody* body_;
  const GaussianPosePrior* prior_;
  FitOptions options_;
  std::vector<DataPoint> points_;
  double constant_data_ = 0.0;
};

}  // namespace posebench::fitting::internal
