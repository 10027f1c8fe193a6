"""posebench.evaluate gives exactly the numbers of `posebench eval --json`; prediction files
written from numpy score as expected; bad prediction files raise the CLI's message."""
import json

import numpy as np
import pytest

import posebench
from conftest import cli_error, run_cli


def test_evaluate_equals_posebench_eval_json(data):
    expected = json.loads((data / "eval.json").read_text())
    got = posebench.evaluate("human_joints", str(data / "hd"), str(data / "pred.jsonl"),
                             bootstrap_resamples=200)
    assert got == expected
    assert got["frames"] == 8 and len(got["metrics"]) > 0
    for m in got["metrics"].values():
        assert set(m) >= {"value", "ci_low", "ci_high"}


def test_evaluate_reports_leakage_as_posebench_eval_does(data, tmp_path):
    # The dataset as its own training set: every test pose has a training pose at distance 0.
    code, _, err = run_cli("eval", "--task", "human_joints", "--dataset", data / "hd",
                           "--predictions", data / "pred.jsonl", "--train-dataset", data / "hd",
                           "--bootstrap-resamples", 200, "--json", tmp_path / "eval.json")
    assert code == 0, err
    expected = json.loads((tmp_path / "eval.json").read_text())
    got = posebench.evaluate("human_joints", str(data / "hd"), str(data / "pred.jsonl"),
                             bootstrap_resamples=200, train_dataset=str(data / "hd"))
    assert got == expected
    assert got["leakage"]["nearest_train_pose_m"]["p50"] == 0.0
    assert got["leakage"]["flagged"] is True
    assert got["split"] is None


def test_evaluate_is_independent_of_threads(data):
    a = posebench.evaluate("human_joints", data / "hd", data / "pred.jsonl", threads=1)
    b = posebench.evaluate("human_joints", data / "hd", data / "pred.jsonl", threads=2)
    assert a == b


def test_ground_truth_written_from_numpy_scores_perfectly(data, tmp_path):
    d = posebench.Dataset(data / "hd", correspondences=False)
    joints = np.stack([f.joints for f in d])  # (8, 20, 3)
    path = tmp_path / "gt.jsonl"
    posebench.write_joint_predictions(path, joints)
    back = posebench.read_joint_predictions(path)
    assert sorted(back) == list(range(8))
    np.testing.assert_array_equal(back[3], joints[3])
    perfect = posebench.evaluate("human_joints", data / "hd", path, bootstrap_resamples=50)
    assert perfect["missing_frames"] == 0
    assert perfect["metrics"]["mAP@0.10"]["value"] == pytest.approx(1.0)
    # The CLI scores the same file the same way.
    out = tmp_path / "eval.json"
    code, _, err = run_cli("eval", "--task", "human_joints", "--dataset", data / "hd",
                           "--predictions", path, "--bootstrap-resamples", 50, "--json", out)
    assert code == 0, err
    cli = json.loads(out.read_text())
    assert cli["metrics"] == perfect["metrics"] and cli["curves"] == perfect["curves"]
    # A dict of frames, NaN rows for joints not predicted, and a missing frame.
    shifted = {k: joints[k] + 0.5 for k in range(7)}
    shifted[0][4] = np.nan
    posebench.write_joint_predictions(tmp_path / "bad.jsonl", shifted)
    assert json.loads((tmp_path / "bad.jsonl").read_text().splitlines()[0])["joints"][4] is None
    worse = posebench.evaluate("human_joints", data / "hd", tmp_path / "bad.jsonl",
                               bootstrap_resamples=50)
    assert worse["missing_frames"] == 1
    assert worse["metrics"]["mAP@0.10"]["value"] < 0.1


def test_bad_predictions_raise_the_cli_message(data, tmp_path):
    bad = tmp_path / "bad.jsonl"
    bad.write_text('{"frame": 0, "joints": [[1, 2]]}\n')
    with pytest.raises(posebench.BadInputError) as e:
        posebench.evaluate("human_joints", data / "hd", bad)
    assert str(e.value) == cli_error("eval", "--task", "human_joints", "--dataset", data / "hd",
                                     "--predictions", bad)
    with pytest.raises(posebench.BadInputError) as e:
        posebench.evaluate("no_such_task", data / "hd", data / "pred.jsonl")
    assert str(e.value) == cli_error("eval", "--task", "no_such_task", "--dataset", data / "hd",
                                     "--predictions", data / "pred.jsonl")
    with pytest.raises(posebench.BadInputError, match="joints"):
        posebench.write_joint_predictions(tmp_path / "x.jsonl", np.zeros((4, 20)))
    assert "human_joints" in posebench.tasks()
