"""Part and correspondence prediction folders written from numpy score as posebench's own: the
ground truth scores perfectly, a damaged copy worse; bad arrays raise naming the argument."""
import numpy as np
import pytest

import posebench


def test_ground_truth_parts_written_from_numpy_score_perfectly(data, tmp_path):
    d = posebench.Dataset(data / "hd", correspondences=False)
    parts = np.stack([f.parts for f in d])  # (8, H, W), 255 off the body
    path = tmp_path / "parts"
    posebench.write_parts_predictions(path, parts)
    perfect = posebench.evaluate("human_parts", data / "hd", path, bootstrap_resamples=20)
    assert perfect["missing_frames"] == 0
    assert perfect["metrics"]["part_acc"]["value"] == pytest.approx(1.0)
    # Every body pixel relabelled to part 0: worse, and only frames 0..3 given (a dict).
    wrong = {k: np.where(parts[k] != 255, 0, 255).astype(np.uint8) for k in range(4)}
    posebench.write_parts_predictions(path, wrong)
    worse = posebench.evaluate("human_parts", data / "hd", path, bootstrap_resamples=20)
    assert worse["missing_frames"] == 4
    assert worse["metrics"]["part_acc"]["value"] < 0.5


def test_ground_truth_correspondences_written_from_numpy_score_perfectly(data, tmp_path):
    d = posebench.Dataset(data / "hd", correspondences=True)
    frames = list(d)
    points = np.stack([f.correspondences for f in frames]).astype(np.float32)
    off_body = np.stack([f.vertex_index for f in frames]) == 0xFFFFFFFF
    points[off_body] = np.nan
    path = tmp_path / "corr"
    posebench.write_correspondence_predictions(path, points)
    by_point = posebench.evaluate("human_correspondences", data / "hd", path,
                                  bootstrap_resamples=20)
    # Points are snapped to their nearest rest-pose vertex by the scorer, which on thin parts is
    # now and then a vertex geodesically far from the true one.
    assert by_point["metrics"]["corr_acc@0.05"]["value"] > 0.99
    vertices = {k: f.vertex_index for k, f in enumerate(frames)}
    posebench.write_correspondence_predictions(path, points, vertex_index=vertices)
    by_vertex = posebench.evaluate("human_correspondences", data / "hd", path,
                                   bootstrap_resamples=20)
    assert by_vertex["metrics"]["corr_mean_error_m"]["value"] == pytest.approx(0.0, abs=1e-6)


def test_bad_arrays_raise_naming_the_argument(tmp_path):
    with pytest.raises(posebench.BadInputError, match="parts"):
        posebench.write_parts_predictions(tmp_path / "p", np.zeros((4, 4), np.uint8))
    with pytest.raises(posebench.BadInputError, match=r"parts\[0\].*label 31"):
        posebench.write_parts_predictions(tmp_path / "p", {0: np.full((4, 4), 31, np.uint8)})
    with pytest.raises(posebench.BadInputError, match="points"):
        posebench.write_correspondence_predictions(tmp_path / "c", np.zeros((1, 4, 4, 2)))
    with pytest.raises(posebench.BadInputError, match=r"vertex_index\[0\]"):
        posebench.write_correspondence_predictions(
            tmp_path / "c", {0: np.zeros((4, 4, 3), np.float32)},
            vertex_index={0: np.zeros((3, 4), np.uint32)})
    assert not (tmp_path / "p").exists() and not (tmp_path / "c").exists()
