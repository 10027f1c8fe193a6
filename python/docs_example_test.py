"""docs/python.md's example runs as written, and its documented import command prints the frame's
(height, width) and float32."""
import os
import re
import subprocess
import sys

from conftest import SOURCE


def docs():
    return (SOURCE / "docs" / "python.md").read_text()


def test_the_example_runs_as_written(tmp_path):
    blocks = re.findall(r"```python\n(.*?)```", docs(), flags=re.S)
    assert len(blocks) == 1, "docs/python.md should hold exactly one python example"
    (tmp_path / "scenes").mkdir()
    os.symlink(SOURCE / "scenes" / "configs", tmp_path / "scenes" / "configs")
    r = subprocess.run([sys.executable, "-c", blocks[0]], cwd=tmp_path, capture_output=True,
                       text=True)
    assert r.returncode == 0, r.stderr
    lines = r.stdout.splitlines()
    assert lines[0] == "(8, 240, 320) float32 (8, 240, 320) (8, 20, 3) (8, 20)", r.stdout
    assert any(line.startswith("mAP@0.10: ") for line in lines), r.stdout
    assert (tmp_path / "pred.jsonl").is_file() and (tmp_path / "hd" / "manifest.json").is_file()


def test_the_documented_command_names_debian_python(data):
    command = re.search(r"^PYTHONPATH=build/release/python (/usr/bin/python3) -c \"(.*)\"$",
                        docs(), flags=re.M)
    assert command, "docs/python.md lost its PYTHONPATH=... /usr/bin/python3 -c command"
    code = command.group(2).replace("data/hd", str(data / "hd"))
    r = subprocess.run([command.group(1), "-c", code], capture_output=True, text=True,
                       check=True)
    assert r.stdout.strip() == "(120, 160) float32"
