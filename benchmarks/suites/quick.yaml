# quick: the main job's suite (scripts/main.sh), <= 10 minutes on 2 cores. Forest and data far
# below paper scale (Shotton 2011: 3 trees of depth 20 on hundreds of thousands of images).
name: quick
bootstrap: {resamples: 1000, seed: 1}
# Disjoint splits (docs/benchmarks.md, "Protocol"): the test set is declared test_of the training
# set, which posebench checks: body shapes 0-11 train, 12-14 test (cross-validation by person, as
# the stereo paper does); the first 80% of every clip's frames train, the last 20% test (split by
# frame ranges within a clip, as the pose-correction paper splits its sequences).
datasets:
  human_depth_quick_train:
    config: ../../scenes/configs/human_depth_quick.yaml
    frames: 320
    set:
      - "body.shapes=[0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11]"
      - "pose.frame_range=[0, 0.8]"
      - seed=201
      - output.correspondences=true   # the correspondence forests train on them
  human_depth_quick_test:
    config: ../../scenes/configs/human_depth_quick.yaml
    frames: 100
    set:
      - "body.shapes=[12, 13, 14]"
      - "pose.frame_range=[0.8, 1]"
      - seed=202
      - output.correspondences=true
    test_of: human_depth_quick_train
runs:
  # One shotton_parts model (same method, params and training set) scored under its three tasks.
  - id: shotton
    method: shotton_parts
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
  # A chained run (docs/chained_runs.md): the shotton run's joints, unchanged — the uncorrected
  # baseline of pose correction, and a check that the chain reproduces the upstream scores.
  - method: identity
    train: human_depth_quick_train
    test: human_depth_quick_test
    inputs: {estimates: shotton@human_depth_quick_test}
  # The MSIG paper's correspondence forests (same data and settings, PARTS vs MSIG structure) and
  # the body-model fits to their correspondences (docs/methods_msig.md).
  - method: vitruvian_parts
    task: human_correspondences
    train: human_depth_quick_train
    test: human_depth_quick_test
    params: &corr_params
      num_trees: 3
      max_depth: 18
      pixels_per_image: 500
      candidate_features: 200
      candidate_thresholds: 24
      min_samples_leaf: 10
      repopulate_pixels_per_image: 500
  - method: msig_corr
    task: human_correspondences
    train: human_depth_quick_train
    test: human_depth_quick_test
    params: *corr_params
  - method: vitruvian_parts_fit
    train: human_depth_quick_train
    test: human_depth_quick_test
    params: &fit_params
      num_trees: 3
      max_depth: 18
      pixels_per_image: 500
      candidate_features: 200
      candidate_thresholds: 24
      min_samples_leaf: 10
      repopulate_pixels_per_image: 500
      icp_iterations: 10
  - method: msig_corr_fit
    train: human_depth_quick_train
    test: human_depth_quick_test
    params: *fit_params
