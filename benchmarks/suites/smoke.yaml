# smoke: the CI suite (scripts/test.sh runs it and compares with results/smoke/results.json).
# Tiny on purpose: 1-2 minutes on 2 cores with a release build. Numbers mean little; what CI checks
# is that they do not change unnoticed.
name: smoke
bootstrap: {resamples: 200, seed: 1}
# Disjoint splits (docs/benchmarks.md, "Protocol"): the test set is declared test_of the training
# set, which posebench checks: body shapes 0-11 train, 12-14 test (cross-validation by person, as
# the stereo paper does); the first 80% of every clip's frames train, the last 20% test (split by
# frame ranges within a clip, as the pose-correction paper splits its sequences).
datasets:
  human_depth_smoke_train:
    config: ../../scenes/configs/human_depth_quick.yaml
    frames: 48
    set:
      - "body.shapes=[0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11]"
      - "pose.frame_range=[0, 0.8]"
      - seed=101
      - camera.width=160
      - camera.height=120
      - output.correspondences=true   # the correspondence forests train on them
  human_depth_smoke_test:
    config: ../../scenes/configs/human_depth_quick.yaml
    frames: 16
    set:
      - "body.shapes=[12, 13, 14]"
      - "pose.frame_range=[0.8, 1]"
      - seed=102
      - camera.width=160
      - camera.height=120
      - output.correspondences=true
    test_of: human_depth_smoke_train
runs:
  # One shotton_parts model (same method, params and training set) scored under its three tasks.
  - id: shotton
    method: shotton_parts
    train: human_depth_smoke_train
    test: human_depth_smoke_test
    params: &shotton_params
      num_trees: 1
      max_depth: 12
      pixels_per_image: 300
      candidate_features: 100
      candidate_thresholds: 16
      validation_fraction: 0.25
      grid: {probability_thresholds: [0.05, 0.14], bandwidths_m: [0.065, 0.1], push_backs_m: [0.0, 0.039]}
  - method: shotton_parts
    task: human_parts
    train: human_depth_smoke_train
    test: human_depth_smoke_test
    params: *shotton_params
  - method: shotton_parts
    task: human_correspondences
    train: human_depth_smoke_train
    test: human_depth_smoke_test
    params: *shotton_params
  - method: mean_pose
    train: human_depth_smoke_train
    test: human_depth_smoke_test
  # A chained run (docs/chained_runs.md): the shotton run's joints, unchanged — the uncorrected
  # baseline of pose correction, and a check that the chain reproduces the upstream scores.
  - method: identity
    train: human_depth_smoke_train
    test: human_depth_smoke_test
    inputs: {estimates: shotton@human_depth_smoke_test}
  # The MSIG paper's correspondence forests (same data and settings, PARTS vs MSIG structure) and
  # the body-model fits to their correspondences (docs/methods_msig.md).
  - method: vitruvian_parts
    task: human_correspondences
    train: human_depth_smoke_train
    test: human_depth_smoke_test
    params: &corr_params
      num_trees: 1
      max_depth: 12
      pixels_per_image: 300
      candidate_features: 100
      candidate_thresholds: 16
      repopulate_pixels_per_image: 300
  - method: msig_corr
    task: human_correspondences
    train: human_depth_smoke_train
    test: human_depth_smoke_test
    params: *corr_params
  - method: vitruvian_parts_fit
    train: human_depth_smoke_train
    test: human_depth_smoke_test
    params: &fit_params
      num_trees: 1
      max_depth: 12
      pixels_per_image: 300
      candidate_features: 100
      candidate_thresholds: 16
      repopulate_pixels_per_image: 300
      icp_iterations: 3
  - method: msig_corr_fit
    train: human_depth_smoke_train
    test: human_depth_smoke_test
    params: *fit_params
