# stereo: the stereo paper's experiments (Human Pose Estimation in Stereo Images, §4.2-4.3) on
# posebench's human_stereo data (SGBM depth and the stereo foreground mask, with their errors;
# docs/methods_stereo.md):
#   - orientation classification (Fig. 2b; §4.2: grid 81.4% / 89.9% against depth comparisons
#     64.6% / 72.3% at K = 10 / 30): stereo_grid (the grid feature of Eq. 1, 5 x 3 cells) against
#     stereo_depthcmp (Shotton's depth comparisons) at K = 10 and 30 orientation clusters, task
#     human_orientation (orientation_acc, direction8_acc);
#   - the grid sizes of Fig. 2b at K = 30: rows 3, 5, 7 at 3 columns and columns 3, 5, 7 at 5 rows
#     (the leaderboard plots each as a sweep);
#   - pose estimation (Fig. 3a; §4.3: 75.8% / 84.9% against 71.3% / 80.0% of the joints within
#     10 cm): both pipelines' joints at K = 10 and 30 from the same models, task human_joints
#     (joint_acc@0.10); stereo_depthcmp's pose forests take the clusters of a grid-feature
#     orientation forest, as §4.3 does for a fair regression comparison. Baselines: girshick_offsets
#     (the single regression forest the paper reimplements, §1) and shotton_parts (body parts);
#   - far range, the role of §4.2's pedestrian evaluation (78% of the 8 directions right on images
#     whose silhouettes are mostly under half the training height): fold A's models on bodies
#     8-12 m from the camera after training at 2-6 m: at 320x240 their joints span a median of
#     about 36 pixels from top to bottom against 88 on average in training (60 frames of each),
#     about 40% of the training height, smaller than the paper's test images; scored by
#     direction8_acc, orientation_acc and joint_acc@0.10.
# Scale, against the paper's 10 people and 5 trees of depth 20 per forest: 600 training
# frames per fold at 320x240, 200 pixels per training frame and 100 per predicted frame, the
# paper's forests (5 trees of depth 20, 100 k-means restarts), but 150 depth-comparison candidates
# per node (20 thresholds) instead of §4.2's 500, for stereo_depthcmp and the two baselines alike;
# about 25-30 minutes on 2 cores (release build).
name: stereo
bootstrap: {resamples: 1000, seed: 1}
# Cross-validation by person (§4.2: train on 8 people, test on the remaining 2), two folds, each
# also split by frame range: the first 80% of every clip's frames train, the last 20% test
# (docs/benchmarks.md, "Protocol"). Fold A: the even body shapes train, shapes 5 and 9 test;
# fold B: the odd shapes and 14 train, 4 and 10 test. The shapes are 1.00-2.00 m tall in equal
# steps, so each fold's test bodies lie within its training heights rather than beyond them.
# Training and near test sets: camera 2-6 m from the body; the far test set (fold A's test shapes
# and frames): 8-12 m. 64 disparities reach 2 m (fx · baseline / 1.5 m = 57 px).
datasets:
  stereo_a_train:
    config: ../../scenes/configs/human_stereo_quick.yaml
    frames: 600
    set:
      - "body.shapes=[0, 2, 4, 6, 8, 10, 12, 14]"
      - "pose.frame_range=[0, 0.8]"
      - camera.distance_max_m=6.0
      - seed=601
  stereo_a_test:
    config: ../../scenes/configs/human_stereo_quick.yaml
    frames: 200
    set:
      - "body.shapes=[5, 9]"
      - "pose.frame_range=[0.8, 1]"
      - camera.distance_max_m=6.0
      - seed=602
    test_of: stereo_a_train
  stereo_a_far:
    config: ../../scenes/configs/human_stereo_quick.yaml
    frames: 200
    set:
      - "body.shapes=[5, 9]"
      - "pose.frame_range=[0.8, 1]"
      - camera.distance_min_m=8.0
      - camera.distance_max_m=12.0
      - seed=603
    test_of: stereo_a_train
  stereo_b_train:
    config: ../../scenes/configs/human_stereo_quick.yaml
    frames: 600
    set:
      - "body.shapes=[1, 3, 5, 7, 9, 11, 13, 14]"
      - "pose.frame_range=[0, 0.8]"
      - camera.distance_max_m=6.0
      - seed=604
  stereo_b_test:
    config: ../../scenes/configs/human_stereo_quick.yaml
    frames: 200
    set:
      - "body.shapes=[4, 10]"
      - "pose.frame_range=[0.8, 1]"
      - camera.distance_max_m=6.0
      - seed=605
    test_of: stereo_b_train
runs:
  # Fold A. Each model (method, params, training set) is trained once and scored under both
  # tasks, on the near and the far test set.
  - id: grid_k10_a
    method: stereo_grid
    train: stereo_a_train
    test: stereo_a_test
    params: &grid_k10
      num_clusters: 10
      grid_rows: 5
      grid_cols: 3
      pixels_per_image: 200
      predict_pixels: 100
      stage1_trees: 5
      stage1_depth: 20
      stage2_trees: 5
      stage2_depth: 20
  - {method: stereo_grid, task: human_orientation, train: stereo_a_train, test: stereo_a_test,
     params: *grid_k10}
  - id: grid_k30_a
    method: stereo_grid
    train: stereo_a_train
    test: stereo_a_test
    params: &grid_k30
      num_clusters: 30
      grid_rows: 5
      grid_cols: 3
      pixels_per_image: 200
      predict_pixels: 100
      stage1_trees: 5
      stage1_depth: 20
      stage2_trees: 5
      stage2_depth: 20
  - {method: stereo_grid, task: human_orientation, train: stereo_a_train, test: stereo_a_test,
     params: *grid_k30}
  - id: depthcmp_k10_a
    method: stereo_depthcmp
    train: stereo_a_train
    test: stereo_a_test
    params: &depthcmp_k10
      num_clusters: 10
      grid_rows: 5
      grid_cols: 3
      pixels_per_image: 200
      predict_pixels: 100
      stage1_trees: 5
      stage1_depth: 20
      stage2_trees: 5
      stage2_depth: 20
      depth_candidate_features: 150
      depth_candidate_thresholds: 20
  - {method: stereo_depthcmp, task: human_orientation, train: stereo_a_train, test: stereo_a_test,
     params: *depthcmp_k10}
  - id: depthcmp_k30_a
    method: stereo_depthcmp
    train: stereo_a_train
    test: stereo_a_test
    params: &depthcmp_k30
      num_clusters: 30
      grid_rows: 5
      grid_cols: 3
      pixels_per_image: 200
      predict_pixels: 100
      stage1_trees: 5
      stage1_depth: 20
      stage2_trees: 5
      stage2_depth: 20
      depth_candidate_features: 150
      depth_candidate_thresholds: 20
  - {method: stereo_depthcmp, task: human_orientation, train: stereo_a_train, test: stereo_a_test,
     params: *depthcmp_k30}
  # The regression baselines on the same pixels per frame: one depth-comparison forest voting for
  # all joints (no orientation stage), and Shotton's body-part forest.
  - id: girshick_a
    method: girshick_offsets
    train: stereo_a_train
    test: stereo_a_test
    params: &girshick
      num_trees: 3
      max_depth: 20
      pixels_per_image: 200
      candidate_features: 150
      candidate_thresholds: 20
      predict_pixels: 100
  - id: shotton_a
    method: shotton_parts
    train: stereo_a_train
    test: stereo_a_test
    params: &shotton
      num_trees: 3
      max_depth: 20
      pixels_per_image: 200
      candidate_features: 150
      candidate_thresholds: 20
  # Far range: fold A's models on bodies 8-12 m away.
  - {method: stereo_grid, task: human_orientation, train: stereo_a_train, test: stereo_a_far,
     params: *grid_k10}
  - {method: stereo_grid, train: stereo_a_train, test: stereo_a_far, params: *grid_k10}
  - {method: stereo_grid, task: human_orientation, train: stereo_a_train, test: stereo_a_far,
     params: *grid_k30}
  - {method: stereo_grid, train: stereo_a_train, test: stereo_a_far, params: *grid_k30}
  - {method: stereo_depthcmp, task: human_orientation, train: stereo_a_train, test: stereo_a_far,
     params: *depthcmp_k10}
  - {method: stereo_depthcmp, train: stereo_a_train, test: stereo_a_far, params: *depthcmp_k10}
  - {method: stereo_depthcmp, task: human_orientation, train: stereo_a_train, test: stereo_a_far,
     params: *depthcmp_k30}
  - {method: stereo_depthcmp, train: stereo_a_train, test: stereo_a_far, params: *depthcmp_k30}
  - {method: girshick_offsets, train: stereo_a_train, test: stereo_a_far, params: *girshick}
  # Fig. 2b's grid sizes (rows x columns) at K = 30 on fold A, orientation only; with the 5 x 3
  # runs above they make a sweep of grid_rows at 3 columns and one of grid_cols at 5 rows.
  - {method: stereo_grid, task: human_orientation, train: stereo_a_train, test: stereo_a_test,
     params: {num_clusters: 30, grid_rows: 3, grid_cols: 3, pixels_per_image: 200,
              predict_pixels: 100, stage1_trees: 5, stage1_depth: 20, stage2_trees: 5,
              stage2_depth: 20}}
  - {method: stereo_grid, task: human_orientation, train: stereo_a_train, test: stereo_a_test,
     params: {num_clusters: 30, grid_rows: 7, grid_cols: 3, pixels_per_image: 200,
              predict_pixels: 100, stage1_trees: 5, stage1_depth: 20, stage2_trees: 5,
              stage2_depth: 20}}
  - {method: stereo_grid, task: human_orientation, train: stereo_a_train, test: stereo_a_test,
     params: {num_clusters: 30, grid_rows: 5, grid_cols: 5, pixels_per_image: 200,
              predict_pixels: 100, stage1_trees: 5, stage1_depth: 20, stage2_trees: 5,
              stage2_depth: 20}}
  - {method: stereo_grid, task: human_orientation, train: stereo_a_train, test: stereo_a_test,
     params: {num_clusters: 30, grid_rows: 5, grid_cols: 7, pixels_per_image: 200,
              predict_pixels: 100, stage1_trees: 5, stage1_depth: 20, stage2_trees: 5,
              stage2_depth: 20}}
  # Fold B: the same models on the other split.
  - id: grid_k10_b
    method: stereo_grid
    train: stereo_b_train
    test: stereo_b_test
    params: *grid_k10
  - {method: stereo_grid, task: human_orientation, train: stereo_b_train, test: stereo_b_test,
     params: *grid_k10}
  - id: grid_k30_b
    method: stereo_grid
    train: stereo_b_train
    test: stereo_b_test
    params: *grid_k30
  - {method: stereo_grid, task: human_orientation, train: stereo_b_train, test: stereo_b_test,
     params: *grid_k30}
  - id: depthcmp_k10_b
    method: stereo_depthcmp
    train: stereo_b_train
    test: stereo_b_test
    params: *depthcmp_k10
  - {method: stereo_depthcmp, task: human_orientation, train: stereo_b_train, test: stereo_b_test,
     params: *depthcmp_k10}
  - id: depthcmp_k30_b
    method: stereo_depthcmp
    train: stereo_b_train
    test: stereo_b_test
    params: *depthcmp_k30
  - {method: stereo_depthcmp, task: human_orientation, train: stereo_b_train, test: stereo_b_test,
     params: *depthcmp_k30}
  - id: girshick_b
    method: girshick_offsets
    train: stereo_b_train
    test: stereo_b_test
    params: *girshick
  - id: shotton_b
    method: shotton_parts
    train: stereo_b_train
    test: stereo_b_test
    params: *shotton
