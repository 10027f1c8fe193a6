"""posebench.generate writes the same dataset as `posebench generate`, byte for byte, for any
thread count and sharding; bad configs raise the CLI's message and leave the output alone."""
import json

import pytest

import posebench
from conftest import cli_error, run_cli


def manifest_files(root):
    return json.loads((root / "manifest.json").read_text())["files"]


def test_generate_equals_the_cli(data, tmp_path, capfd):
    config = data / "human.yaml"
    summary = posebench.generate(config, tmp_path / "py", frames=3, threads=2, quiet=True)
    assert summary["kind"] == "human_depth" and summary["frames_generated"] == 3
    assert summary["summary"].startswith("human_depth: 3 frame(s) generated (shard 0/1, 3 frames)")
    assert capfd.readouterr().err == ""  # quiet
    code, out, err = run_cli("--quiet", "generate", config, "--out", tmp_path / "cli",
                             "--frames", 3, "--threads", 1)
    assert code == 0, err
    assert out.startswith("human_depth: 3 frame(s) generated (shard 0/1, 3 frames)")
    files = manifest_files(tmp_path / "cli")
    assert manifest_files(tmp_path / "py") == files and len(files) > 10
    for name in files:
        assert (tmp_path / "py" / name).read_bytes() == (tmp_path / "cli" / name).read_bytes()
    assert len(posebench.Dataset(tmp_path / "py")) == 3


def test_shards_and_resume(data, tmp_path, capfd):
    config = data / "human.yaml"
    a = posebench.generate(config, tmp_path / "s0", frames=3, shard="0/2", quiet=True)
    b = posebench.generate(config, tmp_path / "s1", frames=3, shard=(1, 2))
    assert (a["frames_in_shard"], b["frames_in_shard"]) == (1, 2)
    assert b["shard"] == "1/2"
    assert "generate human_depth: 2/2" in capfd.readouterr().err  # the progress' final line
    again = posebench.generate(config, tmp_path / "s1", frames=3, shard=(1, 2), resume=True,
                               quiet=True)
    assert (again["frames_generated"], again["frames_skipped"]) == (0, 2)


def test_bad_configs_raise_the_cli_message(data, tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text((data / "human.yaml").read_text().replace("  width: 160", "  width: -4"))
    out = tmp_path / "out"
    with pytest.raises(posebench.BadInputError) as e:
        posebench.generate(bad, out)
    assert str(e.value) == cli_error("generate", bad, "--out", out)
    assert "camera.width" in str(e.value) and not out.exists()
    with pytest.raises(posebench.BadInputError) as e:
        posebench.generate(tmp_path / "missing.yaml", out)
    assert str(e.value) == cli_error("generate", tmp_path / "missing.yaml", "--out", out)
    with pytest.raises(posebench.BadInputError) as e:
        posebench.generate(data / "human.yaml", out, shard="3/2")
    assert str(e.value) == cli_error("generate", data / "human.yaml", "--out", out, "--shard",
                                     "3/2").replace("--shard", "shard")
    # An existing dataset is never overwritten.
    with pytest.raises(posebench.BadInputError) as e:
        posebench.generate(data / "human.yaml", data / "hd", frames=2, quiet=True)
    assert str(e.value) == cli_error("generate", data / "human.yaml", "--out", data / "hd",
                                     "--frames", 2)
    with pytest.raises(posebench.BadInputError, match="threads"):
        posebench.generate(data / "human.yaml", out, threads=0)
    assert "human_depth" in posebench.kinds()
