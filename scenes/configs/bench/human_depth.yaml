# posebench bench generate: human_depth at the benchmark resolution (320x240); otherwise as human_depth_quick.yaml.
kind: human_depth
seed: 1
frames: 32
body:
  model: makehuman          # makehuman | capsule
  shapes: [0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14]
  kernel_points: 3000       # MSIG discretisation V'
pose:
  clips: [bvh_01_01, bvh_01_03, bvh_boxing_toes]
  min_mean_joint_distance_m: 0.05
  perturbation_deg: 8.0
  perturbations_per_pose: 1
  mirror: true
camera:
  width: 320
  height: 240
  horizontal_fov_deg: 58.5
  distance_min_m: 1.5
  distance_max_m: 4.0
  height_min_m: 0.8
  height_max_m: 1.8
  yaw_min_deg: 0.0
  yaw_max_deg: 360.0
  roll_max_deg: 5.0
  pitch_max_deg: 5.0
crop:
  probability: 0.2
  max_offset_fraction: 0.9
floor:
  enabled: true
clutter:
  max_boxes: 3
  probability: 0.5
  size_min_m: 0.2
  size_max_m: 0.8
  distance_min_m: 0.6
  distance_max_m: 2.0
joints:
  occlusion_tolerance_m: 0.12
sensor:
  model: ideal              # ideal | kinect_v1 | tof
output:
  correspondences: true
  exr_compression: rle      # none | rle | zip_fast | zip | piz
  png_compression_level: 1
render:
  backend: embree
