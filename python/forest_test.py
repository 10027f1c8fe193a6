"""posebench.Forest runs a shotton_parts model (trained by the CLI) over whole depth images."""
import numpy as np
import pytest

import posebench
from conftest import cli_error


def test_predict_gives_part_probabilities(data):
    forest = posebench.Forest.load(data / "parts.model")
    assert forest.leaf_size == 31 and forest.num_trees == 1
    assert forest.tags["feature"] and forest.metadata["format"] == "posebench.shotton_parts"
    d = posebench.Dataset(data / "hd", correspondences=False)
    correct = total = 0
    for f in d:
        p = forest.predict(f.depth)
        assert p.shape == (120, 160, 31) and p.dtype == np.float32
        body = f.depth > 0
        np.testing.assert_allclose(p[body].sum(axis=1), 1.0, atol=1e-4)
        fg = f.mask == 1
        correct += int((p[fg].argmax(axis=1) == f.parts[fg]).sum())
        total += int(fg.sum())
    # A tiny forest (1 tree, depth 10) trained on these frames: well above the 1/31 of chance.
    assert correct / total > 0.12, correct / total


def test_background_and_input_conversion(data):
    forest = posebench.Forest.load(data / "parts.model")
    f = posebench.Dataset(data / "hd", correspondences=False)[0]
    depth = f.depth.copy()
    depth[:, :10] = 0.0
    p = forest.predict(depth)
    assert np.all(p[:, :10] == 0.0)
    everything = forest.predict(depth, skip_background=False)
    np.testing.assert_allclose(everything[:, :10].sum(axis=2), 1.0, atol=1e-4)
    # float64 and non-contiguous input are converted; same result.
    np.testing.assert_array_equal(forest.predict(depth.astype(np.float64)), p)
    wide = np.zeros((120, 320), dtype=np.float32)
    wide[:, ::2] = depth
    np.testing.assert_array_equal(forest.predict(wide[:, ::2]), p)
    with pytest.raises(posebench.BadInputError, match="height, width"):
        forest.predict(np.zeros((2, 3, 4), dtype=np.float32))


def test_bad_model_files_raise_the_cli_message(data, tmp_path):
    bad = tmp_path / "bad.model"
    bad.write_bytes((data / "parts.model").read_bytes()[:100])
    with pytest.raises(posebench.BadInputError) as e:
        posebench.Forest.load(bad)
    assert str(e.value) == cli_error("forest", "info", bad)
    with pytest.raises(posebench.BadInputError) as e:
        posebench.Forest.load(tmp_path / "missing.model")
    assert str(e.value) == cli_error("forest", "info", tmp_path / "missing.model")
