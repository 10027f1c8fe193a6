# pose_sources: does a procedural pose source help where mocap runs out? At the quick suite's scale,
# shotton_parts trained on two mocap clips alone and on the same two clips with half of the pose
# library procedural (poses drawn within the anatomical joint limits, self-intersection rejected),
# both tested on the third clip's motion and on body shapes training never saw. The two test sets
# are the same config (one per training set, since a declared test set belongs to one training
# set); only the training poses differ.
name: pose_sources
bootstrap: {resamples: 1000, seed: 1}
datasets:
  train_mocap:
    config: ../../scenes/configs/human_depth_quick.yaml
    frames: 320
    set:
      - "body.shapes=[0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11]"
      - "pose.clips=[bvh_01_01, bvh_01_03]"
      - seed=211
      - output.correspondences=false
  train_mocap_procedural:
    config: ../../scenes/configs/human_depth_quick.yaml
    frames: 320
    set:
      - "body.shapes=[0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11]"
      - "pose.clips=[bvh_01_01, bvh_01_03]"
      - pose.procedural_fraction=0.5
      - seed=211
      - output.correspondences=false
  test_for_mocap:
    config: ../../scenes/configs/human_depth_quick.yaml
    frames: 100
    set:
      - "body.shapes=[12, 13, 14]"
      - "pose.clips=[bvh_boxing_toes]"
      - seed=212
      - output.correspondences=false
    test_of: train_mocap
  test_for_mocap_procedural:
    config: ../../scenes/configs/human_depth_quick.yaml
    frames: 100
    set:
      - "body.shapes=[12, 13, 14]"
      - "pose.clips=[bvh_boxing_toes]"
      - seed=212
      - output.correspondences=false
    test_of: train_mocap_procedural
runs:
  - method: shotton_parts
    train: train_mocap
    test: test_for_mocap
    params: &shotton_params
      num_trees: 3
      max_depth: 18
      pixels_per_image: 500
      candidate_features: 200
      candidate_thresholds: 24
      validation_fraction: 0.2
  - method: shotton_parts
    train: train_mocap_procedural
    test: test_for_mocap_procedural
    params: *shotton_params
  - method: mean_pose
    train: train_mocap
    test: test_for_mocap
  - method: mean_pose
    train: train_mocap_procedural
    test: test_for_mocap_procedural
