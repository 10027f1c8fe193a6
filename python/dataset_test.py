"""posebench.Dataset against the files on disk: human_depth frames and BOP (object_rgbd) images,
zero-copy views, deterministic pixel sampling, and errors with the CLI's messages."""
import json
import subprocess
import sys

import numpy as np
import pytest

import posebench
from conftest import cli_error, read_png


def frame_json(root, k):
    return json.loads((root / "frames" / f"{k:06d}" / "frame.json").read_text())


def test_contract_prints_height_width_and_float32(data):
    # docs/python.md's one-liner as documented: a fresh interpreter, PYTHONPATH from CTest.
    code = ("import posebench; d = posebench.Dataset(%r); f = d[0]; "
            "print(f.depth.shape, f.depth.dtype)") % str(data / "hd")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "(120, 160) float32"


def test_human_frames_match_the_files(data):
    root = data / "hd"
    d = posebench.Dataset(root)
    assert (d.kind, len(d), d.width, d.height) == ("human_depth", 8, 160, 120)
    assert len(d.joint_names) == 20 and len(d.part_names) == 31
    for k in (0, 5):
        f = d[k]
        j = frame_json(root, k)
        folder = root / "frames" / f"{k:06d}"
        assert f.frame == k
        assert f.depth.dtype == np.float32 and f.depth.shape == (120, 160)
        # depth.png is the same depth in millimetres, rounded (docs/datasets.md).
        depth_mm = read_png(folder / "depth.png")
        np.testing.assert_array_equal(
            np.minimum(np.round(f.depth.astype(np.float64) * 1000.0), 65535).astype(np.uint16),
            depth_mm)
        assert f.parts.dtype == np.uint8
        np.testing.assert_array_equal(f.parts, read_png(folder / "parts.png"))
        np.testing.assert_array_equal(f.mask, (read_png(folder / "mask.png") != 0).astype(np.uint8))
        assert f.mask.sum() > 0 and set(np.unique(f.parts[f.mask == 1])) <= set(range(31))
        assert np.all(f.parts[f.mask == 0] == 255)
        np.testing.assert_array_equal(f.gt_depth, f.depth)  # ideal sensor
        assert f.joints.shape == (20, 3) and f.joints.dtype == np.float64
        np.testing.assert_array_equal(f.joints, np.array(j["joints_camera_m"]))
        np.testing.assert_array_equal(f.joints_px, np.array(j["joints_px"]))
        np.testing.assert_array_equal(f.joint_visible, np.array(j["joint_visible"]) != 0)
        assert f.joint_visible.dtype == np.bool_
        i = j["intrinsics"]
        assert f.intrinsics == {key: i[key] for key in ("fx", "fy", "cx", "cy", "width", "height")}
        np.testing.assert_array_equal(
            f.K, [[i["fx"], 0, i["cx"]], [0, i["fy"], i["cy"]], [0, 0, 1]])
        np.testing.assert_array_equal(f.T_world_from_camera, np.array(j["T_world_from_camera"]))
        assert f.shape_id == j["shape_id"] and f.mocap_source == j["mocap_source"]
        np.testing.assert_array_equal(f.theta, j["theta"])
        # Correspondences are read when the dataset has them.
        assert f.correspondences.shape == (120, 160, 3) and f.correspondences.dtype == np.float32
        assert f.vertex_index.dtype == np.uint32 and f.region_index.dtype == np.uint32
        off = f.mask == 0
        assert np.all(f.vertex_index[off] == 0xFFFFFFFF) and np.all(f.correspondences[off] == 0)
        on = f.mask == 1
        assert np.all(f.region_index[on] < 3000)
        assert f.left_rgb is None and f.disparity is None  # not a stereo dataset


def test_read_loads_only_the_buffers_asked_for(data):
    d = posebench.Dataset(data / "hd", correspondences=False)
    f = d[1]
    assert f.correspondences is None and f.depth is not None
    g = d.read(1, depth=False, parts=False, mask=True)
    assert g.depth is None and g.parts is None and g.correspondences is None
    np.testing.assert_array_equal(g.mask, f.mask)
    np.testing.assert_array_equal(g.joints, f.joints)


def test_arrays_view_the_frame_without_copies(data):
    f = posebench.Dataset(data / "hd")[2]
    a, b = f.depth, f.depth
    assert a.base is not None and not a.flags.owndata
    assert np.shares_memory(a, b)
    for name in ("parts", "mask", "correspondences", "vertex_index", "joints", "theta"):
        x = getattr(f, name)
        assert not x.flags.owndata and np.shares_memory(x, getattr(f, name)), name
    # The frame stays alive as long as an array onto it.
    depth = posebench.Dataset(data / "hd")[2].depth
    np.testing.assert_array_equal(depth, a)
    assert a.flags.c_contiguous and a.strides == (160 * 4, 4)


def test_len_iteration_and_indexing(data):
    d = posebench.Dataset(data / "hd", correspondences=False)
    frames = [f.frame for f in d]
    assert frames == list(range(8))
    assert d[-1].frame == 7
    with pytest.raises(IndexError):
        d[8]
    with pytest.raises(IndexError):
        d[-9]
    # Ready for a training loop: stacking is one copy into the batch.
    batch = np.stack([f.depth for f in d])
    assert batch.shape == (8, 120, 160) and batch.dtype == np.float32


def test_pixel_sampling_is_deterministic_and_in_the_mask(data):
    d = posebench.Dataset(data / "hd")
    f = d[3]
    xy = d.sample_pixels(3, 500)
    assert xy.dtype == np.int32 and xy.shape == (min(500, int(f.mask.sum())), 2)
    np.testing.assert_array_equal(xy, posebench.Dataset(data / "hd").sample_pixels(3, 500))
    assert np.all(f.mask[xy[:, 1], xy[:, 0]] == 1)
    raster = xy[:, 1] * 160 + xy[:, 0]
    assert np.all(np.diff(raster) > 0)  # distinct, raster order
    assert not np.array_equal(xy[:50], d.sample_pixels(4, 500)[:50])
    everything = d.sample_pixels(3, 10**6)
    assert everything.shape[0] == int(f.mask.sum())


def test_bop_images_match_the_scene_files(data):
    root = data / "objects"
    d = posebench.Dataset(root)
    assert d.kind == "object_rgbd" and len(d) == 4  # 2 scenes x 2 views
    assert len(d.models) == 10 and all(m["diameter_m"] > 0 for m in d.models.values())
    seen = []
    for f in d:
        seen.append((f.split, f.scene_id, f.im_id))
        scene = root / f.split / f"{f.scene_id:06d}"
        gt = json.loads((scene / "scene_gt.json").read_text())[str(f.im_id)]
        cam = json.loads((scene / "scene_camera.json").read_text())[str(f.im_id)]
        np.testing.assert_array_equal(f.K, np.array(cam["cam_K"]).reshape(3, 3))
        assert f.rgb.shape == (120, 160, 3) and f.rgb.dtype == np.uint8
        np.testing.assert_array_equal(f.rgb, read_png(scene / "rgb" / f"{f.im_id:06d}.png"))
        raw = read_png(scene / "depth" / f"{f.im_id:06d}.png").astype(np.float64)
        np.testing.assert_allclose(f.depth, raw * cam["depth_scale"] / 1000.0, rtol=1e-6)
        assert f.depth.dtype == np.float32
        n = len(gt)
        assert n >= 3 and f.obj_ids.tolist() == [g["obj_id"] for g in gt]
        np.testing.assert_array_equal(f.R_m2c, np.array([g["cam_R_m2c"] for g in gt]).reshape(n, 3, 3))
        np.testing.assert_allclose(f.t_m2c, np.array([g["cam_t_m2c"] for g in gt]) / 1000.0)
        assert f.masks.shape == (n, 120, 160) and f.masks_visib.shape == (n, 120, 160)
        for g in range(n):
            png = read_png(scene / "mask_visib" / f"{f.im_id:06d}_{g:06d}.png")
            np.testing.assert_array_equal(f.masks_visib[g], (png != 0).astype(np.uint8))
        assert np.all(f.masks_visib <= f.masks)
        assert np.shares_memory(f.rgb, f.rgb) and not f.depth.flags.owndata
    assert seen == sorted(seen)
    with pytest.raises(posebench.BadInputError, match="sample_pixels"):
        d.sample_pixels(0, 10)
    assert len(posebench.Dataset(root, split="train")) == 4
    with pytest.raises(posebench.BadInputError, match="no split 'test'"):
        posebench.Dataset(root, split="test")


def test_bad_paths_raise_the_cli_message(data, tmp_path):
    missing = tmp_path / "nothing"
    with pytest.raises(posebench.BadInputError) as e:
        posebench.Dataset(missing)
    assert isinstance(e.value, posebench.Error) and isinstance(e.value, ValueError)
    assert isinstance(e.value, RuntimeError)
    out = tmp_path / "gt.jsonl"
    assert str(e.value) == cli_error("export-gt", "--task", "human_joints", "--dataset", missing,
                                     "--out", out)
    (tmp_path / "broken").mkdir()
    (tmp_path / "broken" / "manifest.json").write_text("{not json")
    with pytest.raises(posebench.BadInputError) as e:
        posebench.Dataset(tmp_path / "broken")
    assert str(e.value) == cli_error("export-gt", "--task", "human_joints", "--dataset",
                                     tmp_path / "broken", "--out", out)
