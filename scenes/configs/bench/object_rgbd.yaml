# posebench bench generate: object_rgbd at 640x480 (the target resolution); otherwise as object_rgbd_quick.yaml.
kind: object_rgbd
seed: 1
frames: 8
objects:
  # obj_id = 1 + position in this list (models/obj_000001.ply is the first).
  names: [duck, bunny, cat, milk_carton, juice_carton, cup, shampoo, camera, joystick, can]
  count_min: 3
  count_max: 8
  repeats: true             # several instances of one object may share a scene
  lying_probability: 0.2    # chance to rest on a side face instead of upright
  colour_jitter: 0.15       # per-channel albedo scale in [1 - j, 1 + j]
distractors:                # unannotated boxes, cylinders, ellipsoids
  count_min: 0
  count_max: 3
  size_min_m: 0.03
  size_max_m: 0.12
table:
  size_m: 2.0
  placement_radius_m: 0.35  # object centres lie in this disc
  min_gap_m: 0.005          # between footprint circles
  texture_px: 128
  texture_period_m: 0.3
camera:
  width: 640
  height: 480
  horizontal_fov_deg: 58.0
  views_per_scene: 2
  distance_min_m: 0.5
  distance_max_m: 1.5
  elevation_min_deg: 30.0
  elevation_max_deg: 80.0
  target_jitter_m: 0.05
lighting:
  ambient_min: 0.2
  ambient_max: 0.5
  elevation_min_deg: 30.0
sensor:
  model: kinect_v1          # ideal | kinect_v1 | tof
  # render's 9x9 dot-window validity test drops ~60% of object pixels at 0.5-1.5 m (docs)
  dot_window_px: 1
output:
  split: train
  depth_scale_mm: 0.1       # depth PNG value * depth_scale = millimetres
  png_compression_level: 1
render:
  backend: embree
