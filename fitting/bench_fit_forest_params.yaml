{max_depth: 20, num_trees: 3, pixels_per_image: 1000, candidate_features: 300, candidate_thresholds: 24, min_samples_leaf: 10, structure_fraction: 0.25, repopulate_pixels_per_image: 1000}
