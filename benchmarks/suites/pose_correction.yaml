# pose_correction: the pose-correction paper's comparison (Regularity Guaranteed Human Pose
# Correction, §5: K-SYS nearest neighbour, random forest regression, the Gaussian pairwise prior
# and the vMF prior, Fig. 3; the λ and K sweeps of Fig. 5) on estimated skeletons from three
# sources, scored by msJE (docs/methods_correction.md).
#
# Sources 1 and 2, real estimators: shotton_parts, and the MSIG paper's msig_corr_fit, trained on
# rendered depth, predicting the joints of two further human_depth sets; their estimates (ES) and
# the sets' ground truth (GS) are the correction's training and test pairs. Source 3, the
# skeleton_pairs simulator (fast, rule-based).
#
# Splits (docs/benchmarks.md, "Protocol"), by body shape and by frame range of every clip:
#   estimator training      shapes 0-6    frames [0, 0.5)   (both estimators)
#   correction training     shapes 7-10   frames [0.5, 0.75)
#   correction test         shapes 11-14  frames [0.75, 1]
# so the estimator never saw a correction pair's body or mocap frame, and correction training
# and test share neither. The pair counts are the paper's: 3,720 training and 12,095 test. The
# simulator's pairs: shapes 0-10 [0, 0.75) train, 11-14 [0.75, 1] test.
name: pose_correction
bootstrap: {resamples: 1000, seed: 1}
datasets:
  estimator_train:
    config: ../../scenes/configs/human_depth_quick.yaml
    frames: 4000
    set:
      - "body.shapes=[0, 1, 2, 3, 4, 5, 6]"
      - "pose.frame_range=[0, 0.5]"
      - seed=301
  estimator_test:
    config: ../../scenes/configs/human_depth_quick.yaml
    frames: 100
    set:
      - "body.shapes=[11, 12, 13, 14]"
      - "pose.frame_range=[0.75, 1]"
      - crop.probability=0
      - seed=302
    test_of: estimator_train
  correction_train:
    config: ../../scenes/configs/human_depth_quick.yaml
    frames: 3720
    set:
      - "body.shapes=[7, 8, 9, 10]"
      - "pose.frame_range=[0.5, 0.75]"
      - pose.min_mean_joint_distance_m=0.03
      - crop.probability=0
      - seed=303
  correction_test:
    config: ../../scenes/configs/human_depth_quick.yaml
    frames: 12095
    set:
      - "body.shapes=[11, 12, 13, 14]"
      - "pose.frame_range=[0.75, 1]"
      - pose.min_mean_joint_distance_m=0.03
      - crop.probability=0
      - seed=304
    test_of: correction_train
  # The MSIG paper's estimator trains on correspondences: a smaller set of its own, same split.
  msig_estimator_train:
    config: ../../scenes/configs/human_depth_quick.yaml
    frames: 1000
    set:
      - "body.shapes=[0, 1, 2, 3, 4, 5, 6]"
      - "pose.frame_range=[0, 0.5]"
      - output.correspondences=true
      - seed=307
  msig_estimator_test:
    config: ../../scenes/configs/human_depth_quick.yaml
    frames: 50
    set:
      - "body.shapes=[11, 12, 13, 14]"
      - "pose.frame_range=[0.75, 1]"
      - crop.probability=0
      - seed=308
    test_of: msig_estimator_train
  pairs_train:
    config: ../../scenes/configs/skeleton_pairs_quick.yaml
    frames: 3720
    set:
      - "body.shapes=[0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10]"
      - "motion.frame_range=[0, 0.75]"
      - motion.frame_stride=2
      - motion.sequence_frames=30
      - output.write_depth=false
      - seed=305
  pairs_test:
    config: ../../scenes/configs/skeleton_pairs_quick.yaml
    frames: 12095
    set:
      - "body.shapes=[11, 12, 13, 14]"
      - "motion.frame_range=[0.75, 1]"
      - motion.frame_stride=2
      - motion.sequence_frames=30
      - output.write_depth=false
      - seed=306
    test_of: pairs_train
runs:
  # The estimator (the role of the Kinect SDK's skeleton tracker in the paper).
  - id: shotton
    method: shotton_parts
    train: estimator_train
    test: estimator_test
    params:
      num_trees: 3
      max_depth: 20
      pixels_per_image: 500
      candidate_features: 200
      candidate_thresholds: 24
      validation_fraction: 0.2
  # The paper's comparison (Fig. 3) on the estimator's skeletons, with the uncorrected ES.
  - method: identity
    task: skeleton_correction
    train: correction_train
    test: correction_test
    inputs: {estimates: shotton@correction_test}
  - method: ksys_nn
    train: correction_train
    test: correction_test
    inputs: {estimates: shotton@correction_test}
  - method: rfr_correction
    train: correction_train
    test: correction_test
    inputs: {estimates: shotton@correction_test}
  - method: gdpm_correction
    train: correction_train
    test: correction_test
    inputs: {estimates: shotton@correction_test}
  - method: vmf_correction
    train: correction_train
    test: correction_test
    inputs: {estimates: shotton@correction_test}
  # Fig. 5a: the weight λ of the prior (λ = 1 above); large λ tends to a nearest-neighbour
  # correction, small λ to the regression alone.
  - {method: vmf_correction, train: correction_train, test: correction_test,
     inputs: {estimates: shotton@correction_test}, params: {lambda: 0.01}}
  - {method: vmf_correction, train: correction_train, test: correction_test,
     inputs: {estimates: shotton@correction_test}, params: {lambda: 0.1}}
  - {method: vmf_correction, train: correction_train, test: correction_test,
     inputs: {estimates: shotton@correction_test}, params: {lambda: 10}}
  - {method: vmf_correction, train: correction_train, test: correction_test,
     inputs: {estimates: shotton@correction_test}, params: {lambda: 100}}
  # Fig. 5b: the number of clusters K (16 above), up to the paper's K = 100.
  - {method: vmf_correction, train: correction_train, test: correction_test,
     inputs: {estimates: shotton@correction_test}, params: {clusters: 1}}
  - {method: vmf_correction, train: correction_train, test: correction_test,
     inputs: {estimates: shotton@correction_test}, params: {clusters: 4}}
  - {method: vmf_correction, train: correction_train, test: correction_test,
     inputs: {estimates: shotton@correction_test}, params: {clusters: 32}}
  - {method: vmf_correction, train: correction_train, test: correction_test,
     inputs: {estimates: shotton@correction_test}, params: {clusters: 100}}
  # The same comparison on the skeletons of the MSIG paper's pipeline: msig_corr correspondences
  # and a body-model fit (docs/methods_msig.md), without ICP.
  - id: msig
    method: msig_corr_fit
    train: msig_estimator_train
    test: msig_estimator_test
    params:
      max_depth: 20
      num_trees: 3
      pixels_per_image: 1000
      candidate_features: 300
      candidate_thresholds: 24
      min_samples_leaf: 10
      structure_fraction: 0.25
      repopulate_pixels_per_image: 1000
      icp_iterations: 0
  - method: identity
    task: skeleton_correction
    train: correction_train
    test: correction_test
    inputs: {estimates: msig@correction_test}
  - method: ksys_nn
    train: correction_train
    test: correction_test
    inputs: {estimates: msig@correction_test}
  - method: rfr_correction
    train: correction_train
    test: correction_test
    inputs: {estimates: msig@correction_test}
  - method: gdpm_correction
    train: correction_train
    test: correction_test
    inputs: {estimates: msig@correction_test}
  - method: vmf_correction
    train: correction_train
    test: correction_test
    inputs: {estimates: msig@correction_test}
  # The same comparison on the simulator's skeletons.
  - id: simulator
    method: skeleton_simulator
    train: pairs_train
    test: pairs_test
  - method: identity
    task: skeleton_correction
    train: pairs_train
    test: pairs_test
    inputs: {estimates: simulator}
  - method: ksys_nn
    train: pairs_train
    test: pairs_test
    inputs: {estimates: simulator}
  - method: rfr_correction
    train: pairs_train
    test: pairs_test
    inputs: {estimates: simulator}
  - method: gdpm_correction
    train: pairs_train
    test: pairs_test
    inputs: {estimates: simulator}
  - method: vmf_correction
    train: pairs_train
    test: pairs_test
    inputs: {estimates: simulator}
