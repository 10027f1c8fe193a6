"""posebench.fit on a rendered frame's own correspondences (depth back-projected through K, the true
vertex per pixel) recovers the frame's joints to under 3 cm, with or without ICP and with a learned
prior; it is deterministic; bad arguments raise BadInputError naming the argument. Frames 0 and 7
are ones the fitter gets right from its initial pose (others of hd/ land in a local minimum with a
limb several cm off, a property of the fitter, not of the binding)."""
import numpy as np
import pytest

import posebench

NO_VERTEX = 0xFFFFFFFF


def frame_correspondences(frame):
    """Camera-frame points of the frame's body pixels with depth, and their true vertices."""
    vertex, z = frame.vertex_index, frame.depth.astype(np.float64)
    ys, xs = np.nonzero((vertex != NO_VERTEX) & (z > 0))
    K, d = frame.K, z[ys, xs]
    points = np.stack([(xs - K[0, 2]) * d / K[0, 0], (ys - K[1, 2]) * d / K[1, 1], d], axis=1)
    return points, vertex[ys, xs]


@pytest.fixture(scope="module")
def hd(data):
    return posebench.Dataset(data / "hd", correspondences=True)


def mean_joint_error(fit, frame):
    return float(np.linalg.norm(fit["joints"] - frame.joints, axis=1).mean())


def test_fit_recovers_the_frames_joints_and_is_deterministic(hd):
    frame = hd[0]
    points, vertices = frame_correspondences(frame)
    fit = posebench.fit(points, vertices)
    assert fit["status"] in ("converged", "max_iterations"), fit["message"]
    assert fit["theta"].shape == (96,) and fit["theta"].dtype == np.float64
    assert fit["joints"].shape == (20, 3)
    assert fit["correspondences_given"] == len(points)
    assert fit["correspondences_used"] == 500  # max_correspondences' subsample
    assert fit["icp_rounds"] == 0 and fit["iterations"] > 0
    assert fit["final_energy"] < fit["initial_energy"]
    assert mean_joint_error(fit, frame) < 0.03
    again = posebench.fit(points, vertices)
    np.testing.assert_array_equal(again["theta"], fit["theta"])
    np.testing.assert_array_equal(again["joints"], fit["joints"])


def test_fit_with_icp_and_learned_priors(hd, tmp_path):
    frame = hd[7]
    points, vertices = frame_correspondences(frame)
    icp = posebench.fit(points, vertices, depth_points=points, icp_iterations=2)
    assert icp["status"] in ("converged", "max_iterations"), icp["message"]
    assert 1 <= icp["icp_rounds"] <= 2
    assert mean_joint_error(icp, frame) < 0.03
    # A prior learned from the other frames' poses, from an array and from its file, fits alike.
    thetas = np.stack([hd[k].theta for k in range(len(hd)) if k != 7])
    path = tmp_path / "prior.json"
    posebench.learn_pose_prior(thetas, path)
    by_array = posebench.fit(points, vertices, prior=thetas)
    by_file = posebench.fit(points, vertices, prior=path)
    by_str = posebench.fit(points, vertices, prior=str(path))
    assert mean_joint_error(by_array, frame) < 0.03
    # The file holds the covariance in decimal, so the fit may differ in the last bits.
    np.testing.assert_allclose(by_file["joints"], by_array["joints"], atol=1e-4)
    np.testing.assert_array_equal(by_str["theta"], by_file["theta"])


def test_too_few_correspondences_is_a_status():
    fit = posebench.fit(np.array([[0.0, 0.0, 2.0]]), np.array([0], np.uint32), body="capsule")
    assert fit["status"] == "too_few_correspondences"
    assert fit["correspondences_used"] <= 1


def bad_input(match, *args, **kwargs):
    with pytest.raises(posebench.BadInputError, match=match):
        posebench.fit(*args, **kwargs)


def test_bad_arguments_raise_naming_the_argument(tmp_path):
    points = np.tile([0.0, 0.0, 2.0], (4, 1))
    vertices = np.zeros(4, np.uint32)
    bad_input("^points", points[:, :2], vertices, body="capsule")
    bad_input("^vertices", points, vertices[:3], body="capsule")
    bad_input(r"^vertices\[2\]", points, np.array([0, 1, 10**7, 3]), body="capsule")
    bad_input(r"^vertices\[0\]", points, np.array([-1, 1, 2, 3]), body="capsule")
    bad_input("^weights", points, vertices, weights=np.ones(5), body="capsule")
    bad_input("^depth_points", points, vertices, depth_points=np.ones(3), body="capsule")
    bad_input("^body", points, vertices, body="robot")
    bad_input("^prior", points, vertices, body="capsule", prior=np.zeros((2, 95)))
    bad_input("^icp_iterations", points, vertices, body="capsule", icp_iterations=-1)
    bad_input("^max_iterations", points, vertices, body="capsule", max_iterations=0)
    bad_input("prior.json", points, vertices, body="capsule", prior=tmp_path / "prior.json")
    with pytest.raises(posebench.BadInputError, match="^thetas"):
        posebench.learn_pose_prior(np.zeros(96), tmp_path / "p.json")
