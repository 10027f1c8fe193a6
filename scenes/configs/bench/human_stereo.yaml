# posebench bench generate: human_stereo at the benchmark resolution (320x240); otherwise as human_stereo_quick.yaml.
kind: human_stereo
seed: 1
frames: 16
body:
  model: makehuman          # makehuman | capsule
  shapes: [0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14]
  kernel_points: 3000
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
  distance_min_m: 2.0
  distance_max_m: 10.0
  height_min_m: 1.0
  height_max_m: 2.0
  yaw_min_deg: 0.0
  yaw_max_deg: 360.0
  roll_max_deg: 3.0
  pitch_max_deg: 3.0
crop:
  probability: 0.1
  max_offset_fraction: 0.9
floor:
  enabled: true
clutter:
  max_boxes: 2
  probability: 0.3
  size_min_m: 0.2
  size_max_m: 0.8
  distance_min_m: 0.6
  distance_max_m: 2.0
joints:
  occlusion_tolerance_m: 0.12
stereo:
  baseline_m: 0.3
  num_disparities: 64       # a multiple of 16, >= fx * baseline / (distance_min_m - 0.5)
  min_disparity: 0
  block_size: 5
  uniqueness_ratio: 10
  speckle_window_size: 100
  speckle_range: 2
  disp12_max_diff: 1
  three_way: true
  mask_background: true
texture:
  size_px: 64
  tile_m: 0.3
  stripe_probability: 0.4
  check_probability: 0.3
  noise_amplitude: 0.35
  long_sleeve_probability: 0.5
background:
  wall_probability: 0.8
  wall_distance_min_m: 1.0
  wall_distance_max_m: 6.0
  floor_tile_m: 1.0
mask:
  margin_m: 0.15
  floor_margin_m: 0.05
output:
  correspondences: false
  exr_compression: rle      # none | rle | zip_fast | zip | piz
  png_compression_level: 1
render:
  backend: embree
