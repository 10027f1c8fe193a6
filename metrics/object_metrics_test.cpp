#include "metrics/object_metrics.h"

#include <numbers>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "core/error.h"

namespace posebench::metrics {
namespace {

Eigen::Matrix3d RotZ(double deg) {
  return Eigen::AngleAxisd(deg * std::numbers::pi / 180.0, Eigen::Vector3d::UnitZ())
      .toRotationMatrix();
}

// A square in the z = 0 plane: symmetric under 90 degree rotations about z.
std::vector<Eigen::Vector3d> Square() {
  return {{0.1, 0, 0}, {0, 0.1, 0}, {-0.1, 0, 0}, {0, -0.1, 0}};
}

TEST(PoseErrors, AddOfAPureTranslationIsItsLength) {
  RigidPose truth;
  RigidPose estimate;
  estimate.t_m = Eigen::Vector3d(0.03, 0.04, 0.0);
  EXPECT_NEAR(AddError_m(Square(), estimate, truth), 0.05, 1e-12);
  EXPECT_NEAR(TranslationError_m(estimate.t_m, truth.t_m), 0.05, 1e-12);
}

TEST(PoseErrors, AdiForgivesASymmetryThatAddPunishes) {
  RigidPose truth;
  RigidPose estimate;
  estimate.R = RotZ(90);
  EXPECT_NEAR(AdiError_m(Square(), estimate, truth), 0.0, 1e-12);
  EXPECT_NEAR(AddError_m(Square(), estimate, truth), 0.1 * std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(RotationError_deg(estimate.R, truth.R), 90.0, 1e-9);
  EXPECT_NEAR(RotationError_deg(RotZ(30) * RotZ(7), RotZ(30)), 7.0, 1e-9);
  EXPECT_NEAR(RotationError_deg(RotZ(180), Eigen::Matrix3d::Identity()), 180.0, 1e-6);
}

TEST(PoseCriterion, FiveCentimetresFiveDegreesUsesMetres) {
  const ObjectModel model{Square(), ModelDiameter_m(Square()), false};
  EXPECT_NEAR(model.diameter_m, 0.2, 1e-12);
  PoseCriterion criterion;
  criterion.kind = PoseCriterion::Kind::kTranslationRotation;
  RigidPose truth;
  RigidPose estimate;
  estimate.t_m =
      Eigen::Vector3d(0.02, 0, 0);  // 2 cm: correct (a millimetre mix-up would reject it).
  estimate.R = RotZ(4.0);
  EXPECT_TRUE(PoseCorrect(criterion, model, estimate, truth));
  estimate.t_m = Eigen::Vector3d(0.06, 0, 0);
  EXPECT_FALSE(PoseCorrect(criterion, model, estimate, truth));
  estimate.t_m.setZero();
  estimate.R = RotZ(6.0);
  EXPECT_FALSE(PoseCorrect(criterion, model, estimate, truth));
  // ADD below 10% of the 0.2 m diameter: 0.019 m passes, 0.021 m fails.
  criterion.kind = PoseCriterion::Kind::kAdd;
  estimate = RigidPose();
  estimate.t_m.x() = 0.019;
  EXPECT_TRUE(PoseCorrect(criterion, model, estimate, truth));
  estimate.t_m.x() = 0.021;
  EXPECT_FALSE(PoseCorrect(criterion, model, estimate, truth));
}

TEST(ScoreDetections, GreedyMatchingGivesTheHandComputedFMeasure) {
  const std::map<int, ObjectModel> models = {{1, {Square(), 0.2, false}},
                                             {2, {Square(), 0.2, true}}};
  auto at = [](double x) {
    RigidPose pose;
    pose.t_m = Eigen::Vector3d(x, 0, 1);
    return pose;
  };
  const std::vector<GroundTruthInstance> truths = {
      {0, 1, at(0.0)}, {0, 1, at(0.5)}, {1, 2, at(0.0)}, {1, 1, at(0.0)}};
  const std::vector<Detection> detections = {
      {0, 1, 0.9, at(0.001)},  // TP (first instance)
      {0, 1, 0.8, at(0.002)},  // FP: the only instance it fits is taken
      {0, 1, 0.7, at(0.501)},  // TP (second instance)
      {1, 2, 0.6, at(0.3)},    // FP: too far
  };
  PoseCriterion criterion;
  const DetectionScores s = ScoreDetections(detections, truths, models, criterion);
  EXPECT_EQ(s.true_positives, 2);
  EXPECT_DOUBLE_EQ(s.precision, 0.5);
  EXPECT_DOUBLE_EQ(s.recall, 0.5);
  EXPECT_DOUBLE_EQ(s.f_measure, 0.5);
  const std::vector<Detection> unknown = {{0, 7, 1.0, at(0)}};
  EXPECT_THROW(ScoreDetections(unknown, truths, models, criterion), core::Error);
}

}  // namespace
}  // namespace posebench::metrics
