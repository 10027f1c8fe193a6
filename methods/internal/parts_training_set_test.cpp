#include "methods/internal/parts_training_set.h"

#include <vector>

#include <gtest/gtest.h>

namespace posebench::methods::internal {
namespace {

JointOffsets Constant(double x, double y, double z) {
  JointOffsets offsets;
  offsets.fill(Eigen::Vector3d(x, y, z));
  return offsets;
}

TEST(MeanJointOffsets, AveragesTheFramesWithAForeground) {
  // Frames (1, 2, 3) and (3, 2, 1); the frame without foreground does not count.
  const std::vector<std::optional<JointOffsets>> frames = {Constant(1, 2, 3), std::nullopt,
                                                           Constant(3, 2, 1)};
  const JointOffsets mean = MeanJointOffsets(frames);
  for (const Eigen::Vector3d& m : mean) EXPECT_EQ(m, Eigen::Vector3d(2, 2, 2));
}

TEST(MeanJointOffsets, IsZeroWithoutForeground) {
  const std::vector<std::optional<JointOffsets>> frames = {std::nullopt, std::nullopt};
  for (const Eigen::Vector3d& m : MeanJointOffsets(frames)) EXPECT_EQ(m, Eigen::Vector3d::Zero());
}

}  // namespace
}  // namespace posebench::methods::internal
