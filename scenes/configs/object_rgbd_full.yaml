# object_rgbd at paper-like scale: the Hough-forest paper trains on 100k rendered RGB-D images
# (Sec. III-A); 25,000 scenes x 4 views at Kinect v1 resolution. One frame is one BOP scene.
# Every key is documented in docs/datasets.md.
kind: object_rgbd
seed: 1
frames: 25000
objects:
  # obj_id = 1 + position in this list. The Debian meshes, then the procedural shapes.
  names: [duck, teapot, spider, wuson, bunny, cat, horse,
          milk_carton, juice_carton, cup, shampoo, camera, joystick, can]
  count_min: 3
  count_max: 8
  repeats: true
  lying_probability: 0.2
  colour_jitter: 0.15
distractors:
  count_min: 0
  count_max: 4
  size_min_m: 0.03
  size_max_m: 0.12
table:
  size_m: 2.0
  placement_radius_m: 0.35
  min_gap_m: 0.005
  texture_px: 256
  texture_period_m: 0.3
camera:
  width: 640
  height: 480
  horizontal_fov_deg: 58.0
  views_per_scene: 4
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
  model: kinect_v1
  dot_window_px: 1          # see object_rgbd_quick.yaml
output:
  split: train
  depth_scale_mm: 0.1
  png_compression_level: 1
render:
  backend: embree
