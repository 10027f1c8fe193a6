# full: paper-scale settings (Shotton 2011: 3 trees of depth 20, 2,000 pixels per image, 2,000
# candidate features and 50 thresholds per node) for bigger machines; hours on 2 cores.
name: full
bootstrap: {resamples: 1000, seed: 1}
# Disjoint splits (docs/benchmarks.md, "Protocol"): the test set is declared test_of the training
# set, which posebench checks: body shapes 0-11 train, 12-14 test (cross-validation by person, as
# the stereo paper does); the first 80% of every clip's frames train, the last 20% test (split by
# frame ranges within a clip, as the pose-correction paper splits its sequences).
datasets:
  human_depth_full_train:
    config: ../../scenes/configs/human_depth_full.yaml
    frames: 20000
    set:
      - "body.shapes=[0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11]"
      - "pose.frame_range=[0, 0.8]"
      - seed=301
      - output.correspondences=false
  human_depth_full_test:
    config: ../../scenes/configs/human_depth_full.yaml
    frames: 2000
    set:
      - "body.shapes=[12, 13, 14]"
      - "pose.frame_range=[0.8, 1]"
      - seed=302
      - output.correspondences=true
    test_of: human_depth_full_train
runs:
  # One shotton_parts model (same method, params and training set) scored under its three tasks.
  - method: shotton_parts
    train: human_depth_full_train
    test: human_depth_full_test
    params: &shotton_params
      num_trees: 3
      max_depth: 20
      pixels_per_image: 2000
      candidate_features: 2000
      candidate_thresholds: 50
      validation_fraction: 0.05
  - method: shotton_parts
    task: human_parts
    train: human_depth_full_train
    test: human_depth_full_test
    params: *shotton_params
  - method: shotton_parts
    task: human_correspondences
    train: human_depth_full_train
    test: human_depth_full_test
    params: *shotton_params
  - method: mean_pose
    train: human_depth_full_train
    test: human_depth_full_test
