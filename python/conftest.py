"""Shared fixtures of the python tests (python/*_test.py): the posebench CLI, the data written by
make_test_data.py, and a small PNG decoder so that tests compare the module's arrays with the files
themselves rather than with another posebench reader."""
import os
import pathlib
import struct
import subprocess
import zlib

import numpy as np
import pytest

CLI = os.environ.get("POSEBENCH_CLI", "")
DATA = pathlib.Path(os.environ.get("POSEBENCH_PYTHON_TEST_DATA", "/nonexistent"))
SOURCE = pathlib.Path(os.environ.get("POSEBENCH_SOURCE_DIR", "."))


@pytest.fixture(scope="session")
def data():
    if not (DATA / "eval.json").is_file():
        pytest.fail(f"{DATA}: no test data; run the CTest fixture python.setup first")
    return DATA


def run_cli(*args):
    """Runs `posebench ARGS`; returns (exit code, stdout, stderr)."""
    r = subprocess.run([CLI, *map(str, args)], capture_output=True, text=True)
    return r.returncode, r.stdout, r.stderr


def cli_error(*args):
    """The message of a failing CLI run, without the "posebench: error: " prefix."""
    code, _, err = run_cli(*args)
    assert code == 2, (code, err)
    line = err.strip().splitlines()[-1]
    prefix = "posebench: error: "
    assert line.startswith(prefix), err
    return line[len(prefix):]


def read_png(path):
    """8- or 16-bit grey / RGB PNG (non-interlaced) as a numpy array, decoded from the bytes."""
    raw = pathlib.Path(path).read_bytes()
    assert raw[:8] == b"\x89PNG\r\n\x1a\n", path
    pos, idat, header = 8, b"", None
    while pos < len(raw):
        (length,) = struct.unpack(">I", raw[pos:pos + 4])
        kind = raw[pos + 4:pos + 8]
        body = raw[pos + 8:pos + 8 + length]
        pos += 12 + length
        if kind == b"IHDR":
            header = struct.unpack(">IIBBBBB", body)
        elif kind == b"IDAT":
            idat += body
    width, height, depth, colour, _, _, interlace = header
    assert interlace == 0 and depth in (8, 16) and colour in (0, 2), (path, header)
    channels = 3 if colour == 2 else 1
    bpp = channels * depth // 8
    stride = width * bpp
    data = zlib.decompress(idat)
    rows = np.zeros((height, stride), dtype=np.int32)
    prev = np.zeros(stride, dtype=np.int32)
    for y in range(height):
        line = data[y * (stride + 1):(y + 1) * (stride + 1)]
        kind, cur = line[0], np.frombuffer(line[1:], dtype=np.uint8).astype(np.int32)
        if kind == 0:
            out = cur
        elif kind == 2:
            out = (cur + prev) & 0xFF
        elif kind == 1:
            out = (np.cumsum(cur.reshape(width, bpp), axis=0) & 0xFF).reshape(stride)
        else:
            out = np.zeros(stride, dtype=np.int32)
            for x in range(stride):
                a = int(out[x - bpp]) if x >= bpp else 0
                b = int(prev[x])
                c = int(prev[x - bpp]) if x >= bpp else 0
                if kind == 3:
                    p = (a + b) // 2
                else:
                    pa, pb, pc = abs(b - c), abs(a - c), abs(a + b - 2 * c)
                    p = a if pa <= pb and pa <= pc else (b if pb <= pc else c)
                out[x] = (int(cur[x]) + p) & 0xFF
        rows[y] = prev = out
    pixels = rows.astype(np.uint8).reshape(height, width, bpp)
    if depth == 16:
        pixels = pixels.view(">u2").astype(np.uint16)
    return pixels.reshape(height, width, channels).squeeze(axis=2) if channels == 1 else \
        pixels.reshape(height, width, channels)
