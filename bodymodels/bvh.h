// BVH motion capture files (Biovision hierarchy): a joint tree with offsets and channels, then one
// line of channel values per frame. Rotations are Euler angles in degrees applied in the order the
// CHANNELS line lists them (R = R_first R_second R_third), translation channels only on the root.
// End sites become joints named "<parent>_End" without channels. Malformed files give a bad-input
// Error naming the file and line.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

namespace posebench::bodymodels {

struct BvhJoint {
  std::string name;
  int parent = -1;
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();  // File units.
  std::vector<int> channels;  // 0..2 = X/Y/Z position, 3..5 = X/Y/Z rotation.
  int first_channel = 0;      // Index of this joint's first value in a frame.
};

struct BvhMotion {
  std::string source;            // File name, for messages.
  std::vector<BvhJoint> joints;  // Parents precede children.
  int num_channels = 0;
  double frame_time_s = 0.0;
  std::vector<std::vector<double>> frames;  // num_frames x num_channels.

  // Index of the joint with this name, or -1.
  int FindJoint(std::string_view name) const;
  // Global joint positions (file units) of frame `frame`; frame -1 gives the rest pose (all
  // channels zero).
  std::vector<Eigen::Vector3d> GlobalPositions(int frame) const;
};

BvhMotion ParseBvh(std::string_view text, std::string_view source);
BvhMotion ReadBvhFile(const std::filesystem::path& path);

}  // namespace posebench::bodymodels
