// 6D object pose errors and detection scores: ADD and ADI (Hinterstoisser et al. 2012, "Model
// based training, detection and pose estimation of texture-less 3D objects"), 5 cm / 5 deg and the
// F-measure of the Hough-forest paper §IV.
// Units are in the names and never mixed: translations and distances in metres, angles in degrees.
// BOP files store millimetres; convert where they are read, not here.
#pragma once

#include <cstdint>
#include <map>
#include <span>
#include <vector>

#include <Eigen/Core>

namespace posebench::metrics {

// p_camera = R * p_model + t_m.
struct RigidPose {
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d t_m = Eigen::Vector3d::Zero();
};

struct ObjectModel {
  std::vector<Eigen::Vector3d>
      points_m;             // Model vertices (or a sample of the surface), model frame.
  double diameter_m = 0.0;  // Largest distance between two model points.
  bool symmetric = false;   // Scored with ADI instead of ADD.
};

// Largest distance between two points, O(n^2); metres in, metres out.
double ModelDiameter_m(std::span<const Eigen::Vector3d> points_m);

// ADD (Hinterstoisser et al. 2012): mean over model points x of ||(R_est x + t_est) - (R_gt x +
// t_gt)||.
double AddError_m(std::span<const Eigen::Vector3d> points_m, const RigidPose& estimate,
                  const RigidPose& truth);
// ADI / ADD-S: mean over ground-truth-posed points of the distance to the nearest estimate-posed
// point.
double AdiError_m(std::span<const Eigen::Vector3d> points_m, const RigidPose& estimate,
                  const RigidPose& truth);
// Angle of R_est * R_gt^T: arccos((trace - 1) / 2), degrees in [0, 180].
double RotationError_deg(const Eigen::Matrix3d& R_estimate, const Eigen::Matrix3d& R_truth);
double TranslationError_m(const Eigen::Vector3d& t_estimate_m, const Eigen::Vector3d& t_truth_m);

struct PoseCriterion {
  enum class Kind {
    kAdd,  // ADD (ADI for symmetric models) below add_fraction_of_diameter * diameter.
    kTranslationRotation,  // Translation below max_translation_m and rotation below
                           // max_rotation_deg.
  };
  Kind kind = Kind::kAdd;
  double add_fraction_of_diameter = 0.1;
  double max_translation_m = 0.05;  // "5 cm / 5 degrees": 0.05 m, not 5 mm.
  double max_rotation_deg = 5.0;
};

bool PoseCorrect(const PoseCriterion& criterion, const ObjectModel& model,
                 const RigidPose& estimate, const RigidPose& truth);

struct Detection {
  int64_t image = 0;
  int object_id = 0;
  double score = 0.0;
  RigidPose pose;
};

struct GroundTruthInstance {
  int64_t image = 0;
  int object_id = 0;
  RigidPose pose;
};

struct DetectionScores {
  int64_t true_positives = 0;
  int64_t detections = 0;
  int64_t instances = 0;
  double precision = 0.0;  // true_positives / detections (0 without detections).
  double recall = 0.0;     // true_positives / instances.
  double f_measure = 0.0;  // Harmonic mean of precision and recall (0 when both are 0).
};

// Greedy matching by score: in each image, detections in decreasing score each match the unmatched
// ground-truth instance of their object whose pose satisfies the criterion with the smallest
// ADD/ADI error (or translation error); a match is a true positive. Throws a bad-input Error for a
// detection whose object_id has no model.
DetectionScores ScoreDetections(std::span<const Detection> detections,
                                std::span<const GroundTruthInstance> truths,
                                const std::map<int, ObjectModel>& models,
                                const PoseCriterion& criterion);

}  // namespace posebench::metrics
