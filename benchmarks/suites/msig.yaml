# msig: the MSIG paper's comparison (Metric Regression Forests for Correspondence Estimation,
# §5.1, Figs. 8-10) on posebench's own data: PARTS (vitruvian_parts) against MSIG (msig_corr)
# correspondence forests grown on the same training images with the same settings at four depths
# (the paper's 17-20, scaled to this data), scored by the geodesic correspondence error curve; and
# the body model fitted to the deepest forests' correspondences, without and with articulated ICP,
# scored by worst-joint accuracy. Far below the paper's scale (it grows each tree on 5,000 images
# and repopulates from 20,000): here 500 images grow the trees and 1,500 repopulate them, 300 test
# frames; about 25 minutes on 2 cores (release build).
name: msig
bootstrap: {resamples: 1000, seed: 1}
# A disjoint split (docs/benchmarks.md, "Protocol"): body shapes 0-11 and the first 80% of every
# clip's frames train, shapes 12-14 and the last 20% test.
datasets:
  msig_train:
    config: ../../scenes/configs/human_depth_quick.yaml
    frames: 2000
    set:
      - "body.shapes=[0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11]"
      - "pose.frame_range=[0, 0.8]"
      - seed=401
      - output.correspondences=true
  msig_test:
    config: ../../scenes/configs/human_depth_quick.yaml
    frames: 300
    set:
      - "body.shapes=[12, 13, 14]"
      - "pose.frame_range=[0.8, 1]"
      - seed=402
      - output.correspondences=true
    test_of: msig_train
runs:
  - id: parts_d8
    method: vitruvian_parts
    task: human_correspondences
    train: msig_train
    test: msig_test
    params:
      max_depth: 8
      num_trees: 3
      pixels_per_image: 1000
      candidate_features: 300
      candidate_thresholds: 24
      min_samples_leaf: 10
      structure_fraction: 0.25
      repopulate_pixels_per_image: 1000
  - id: msig_d8
    method: msig_corr
    task: human_correspondences
    train: msig_train
    test: msig_test
    params:
      max_depth: 8
      num_trees: 3
      pixels_per_image: 1000
      candidate_features: 300
      candidate_thresholds: 24
      min_samples_leaf: 10
      structure_fraction: 0.25
      repopulate_pixels_per_image: 1000
  - id: parts_d12
    method: vitruvian_parts
    task: human_correspondences
    train: msig_train
    test: msig_test
    params:
      max_depth: 12
      num_trees: 3
      pixels_per_image: 1000
      candidate_features: 300
      candidate_thresholds: 24
      min_samples_leaf: 10
      structure_fraction: 0.25
      repopulate_pixels_per_image: 1000
  - id: msig_d12
    method: msig_corr
    task: human_correspondences
    train: msig_train
    test: msig_test
    params:
      max_depth: 12
      num_trees: 3
      pixels_per_image: 1000
      candidate_features: 300
      candidate_thresholds: 24
      min_samples_leaf: 10
      structure_fraction: 0.25
      repopulate_pixels_per_image: 1000
  - id: parts_d16
    method: vitruvian_parts
    task: human_correspondences
    train: msig_train
    test: msig_test
    params:
      max_depth: 16
      num_trees: 3
      pixels_per_image: 1000
      candidate_features: 300
      candidate_thresholds: 24
      min_samples_leaf: 10
      structure_fraction: 0.25
      repopulate_pixels_per_image: 1000
  - id: msig_d16
    method: msig_corr
    task: human_correspondences
    train: msig_train
    test: msig_test
    params:
      max_depth: 16
      num_trees: 3
      pixels_per_image: 1000
      candidate_features: 300
      candidate_thresholds: 24
      min_samples_leaf: 10
      structure_fraction: 0.25
      repopulate_pixels_per_image: 1000
  - id: parts_d20
    method: vitruvian_parts
    task: human_correspondences
    train: msig_train
    test: msig_test
    params:
      max_depth: 20
      num_trees: 3
      pixels_per_image: 1000
      candidate_features: 300
      candidate_thresholds: 24
      min_samples_leaf: 10
      structure_fraction: 0.25
      repopulate_pixels_per_image: 1000
  - id: msig_d20
    method: msig_corr
    task: human_correspondences
    train: msig_train
    test: msig_test
    params:
      max_depth: 20
      num_trees: 3
      pixels_per_image: 1000
      candidate_features: 300
      candidate_thresholds: 24
      min_samples_leaf: 10
      structure_fraction: 0.25
      repopulate_pixels_per_image: 1000
  - id: parts_fit_d20
    method: vitruvian_parts_fit
    train: msig_train
    test: msig_test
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
  - id: parts_fit_icp_d20
    method: vitruvian_parts_fit
    train: msig_train
    test: msig_test
    params:
      max_depth: 20
      num_trees: 3
      pixels_per_image: 1000
      candidate_features: 300
      candidate_thresholds: 24
      min_samples_leaf: 10
      structure_fraction: 0.25
      repopulate_pixels_per_image: 1000
      icp_iterations: 10
  - id: msig_fit_d20
    method: msig_corr_fit
    train: msig_train
    test: msig_test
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
  - id: msig_fit_icp_d20
    method: msig_corr_fit
    train: msig_train
    test: msig_test
    params:
      max_depth: 20
      num_trees: 3
      pixels_per_image: 1000
      candidate_features: 300
      candidate_thresholds: 24
      min_samples_leaf: 10
      structure_fraction: 0.25
      repopulate_pixels_per_image: 1000
      icp_iterations: 10
