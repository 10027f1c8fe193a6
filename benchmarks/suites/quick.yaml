# quick: the main job's suite (scripts/main.sh), <= 10 minutes on 2 cores. Forest and data far
# below paper scale (Shotton 2011: 3 trees of depth 20 on hundreds of thousands of images).
name: quick
bootstrap: {resamples: 1000, seed: 1}
datasets:
  human_depth_quick_train:
    config: ../../scenes/configs/human_depth_quick.yaml
    frames: 320
    set: [seed=201, output.correspondences=false]
  human_depth_quick_test:
    config: ../../scenes/configs/human_depth_quick.yaml
    frames: 100
    set: [seed=202, output.correspondences=true]
runs:
  # One shotton_parts model (same method, params and training set) scored under its three tasks.
  - method: shotton_parts
    train: human_depth_quick_train
    test: human_depth_quick_test
    params: &shotton_params
      num_trees: 3
      max_depth: 18
      pixels_per_image: 500
      candidate_features: 200
      candidate_thresholds: 24
      validation_fraction: 0.2
  - method: shotton_parts
    task: human_parts
    train: human_depth_quick_train
    test: human_depth_quick_test
    params: *shotton_params
  - method: shotton_parts
    task: human_correspondences
    train: human_depth_quick_train
    test: human_depth_quick_test
    params: *shotton_params
  - method: mean_pose
    train: human_depth_quick_train
    test: human_depth_quick_test
