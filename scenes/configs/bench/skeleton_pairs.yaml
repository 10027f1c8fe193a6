# posebench bench generate: skeleton_pairs at the benchmark resolution (320x240); otherwise as skeleton_pairs_quick.yaml.
kind: skeleton_pairs
seed: 1
frames: 48
camera:
  width: 320
  height: 240
  horizontal_fov_deg: 58.5
  min_distance_m: 2.0
  max_distance_m: 4.0
  min_height_m: 0.8
  max_height_m: 1.6
  max_yaw_deg: 180.0
motion:
  clips: [bvh_01_01, bvh_01_03, bvh_boxing_toes]
  frame_stride: 8
  sequence_frames: 12
body:
  shapes: [0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14]
estimator:
  name: simulator
  occlusion_margin_m: 0.10
  occluded_push_back_m: 0.04
  sigma_occluded_m: 0.05
  visible_bias_toward_camera_m: 0.025
  sigma_visible_m: 0.015
  shrink_toward_parent: 0.06
  swap_probability_from_behind: 0.3
output:
  write_depth: true
