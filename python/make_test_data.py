"""Writes the inputs of the python tests (CTest fixture python_data) with the posebench CLI:

  hd/          human_depth, 8 frames of 160x120 with correspondences (scenes/configs quick config)
  objects/     object_rgbd, 2 scenes x 2 views of 160x120
  parts.model  a tiny shotton_parts forest trained on hd/
  pred.jsonl   its joint predictions for hd/; eval.json  `posebench eval --json` of them

Usage: make_test_data.py OUT_DIR (environment: POSEBENCH_CLI, POSEBENCH_SOURCE_DIR).
"""
import os
import pathlib
import shutil
import subprocess
import sys

CLI = os.environ["POSEBENCH_CLI"]
SOURCE = pathlib.Path(os.environ["POSEBENCH_SOURCE_DIR"])

# Smaller versions of the committed quick configs: (key line in the file, replacement).
HUMAN_EDITS = [("  width: 320", "  width: 160"), ("  height: 240", "  height: 120")]
OBJECT_EDITS = HUMAN_EDITS
FOREST_PARAMS = """num_trees: 1
max_depth: 10
pixels_per_image: 200
candidate_features: 60
candidate_thresholds: 12
validation_fraction: 0.25
grid: {probability_thresholds: [0.14], bandwidths_m: [0.065], push_backs_m: [0.039]}
"""


def edited_config(name, edits, out):
    text = (SOURCE / "scenes" / "configs" / name).read_text()
    for old, new in edits:
        if text.count(old + "\n") != 1:
            sys.exit(f"make_test_data: {name} has no line '{old}' any more; update HUMAN_EDITS")
        text = text.replace(old + "\n", new + "\n")
    out.write_text(text)
    return out


def posebench(*args):
    print("+ posebench", *args, flush=True)
    subprocess.run([CLI, "--quiet", *map(str, args)], check=True)


def main():
    out = pathlib.Path(sys.argv[1])
    if out.exists():
        shutil.rmtree(out)
    out.mkdir(parents=True)
    human = edited_config("human_depth_quick.yaml", HUMAN_EDITS, out / "human.yaml")
    objects = edited_config("object_rgbd_quick.yaml", OBJECT_EDITS, out / "objects.yaml")
    (out / "forest.yaml").write_text(FOREST_PARAMS)
    posebench("generate", human, "--out", out / "hd", "--frames", 8)
    posebench("generate", objects, "--out", out / "objects", "--frames", 2)
    posebench("train", "--method", "shotton_parts", "--dataset", out / "hd",
              "--out", out / "parts.model", "--params", out / "forest.yaml")
    posebench("predict", "--method", "shotton_parts", "--model", out / "parts.model",
              "--dataset", out / "hd", "--out", out / "pred.jsonl")
    posebench("eval", "--task", "human_joints", "--dataset", out / "hd",
              "--predictions", out / "pred.jsonl", "--bootstrap-resamples", 200,
              "--json", out / "eval.json")


if __name__ == "__main__":
    main()
