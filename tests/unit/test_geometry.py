"""Rigid-body helpers: the fast single-quaternion path and the IK's orientation error against the
matrix forms they replace."""
from __future__ import annotations

import numpy as np

from a3d_bench.geometry import quat_difference_rotvec, quat_to_mat, rotation_angle_deg


def test_single_quaternion_path_equals_the_batched_form():
    q = np.random.default_rng(0).normal(size=(20, 4))
    batched = quat_to_mat(q)
    for i in range(20):
        assert np.allclose(quat_to_mat(q[i]), batched[i], atol=1e-12)
        R = quat_to_mat(q[i])
        assert np.allclose(R @ R.T, np.eye(3), atol=1e-12) and np.isclose(np.linalg.det(R), 1.0)


def test_rotation_error_is_the_rotation_vector_of_the_relative_rotation():
    rng = np.random.default_rng(1)
    for _ in range(20):
        a, b = (x / np.linalg.norm(x) for x in rng.normal(size=(2, 4)))
        v = quat_difference_rotvec(tuple(a), tuple(b))
        R_rel = quat_to_mat(a) @ quat_to_mat(b).T
        angle = np.linalg.norm(v)
        assert np.isclose(np.degrees(angle), rotation_angle_deg(R_rel), atol=1e-9)
        if angle > 1e-6:  # the axis is the relative rotation's fixed direction
            axis = v / angle
            assert np.allclose(R_rel @ axis, axis, atol=1e-9)
    same = (1.0, 0.0, 0.0, 0.0)
    assert np.allclose(quat_difference_rotvec(same, same), 0.0)
    assert np.allclose(quat_difference_rotvec(same, (-1.0, 0.0, 0.0, 0.0)), 0.0), "q and -q are one rotation"


def test_tilt_direction_is_the_side_that_went_down():
    from a3d_bench.geometry import tilt_direction

    # turning about +x by a small positive angle lifts +y and lowers -y: the up-axis leans to -y
    d = tilt_direction([0.1, 0.0, 0.0])
    assert d[1] < 0 and abs(d[0]) < 1e-12 and np.isclose(np.linalg.norm(d), np.sin(0.1))
    assert np.allclose(tilt_direction([0.0, 0.0, 0.5]), 0.0)  # a pure yaw tilts nothing
    assert np.allclose(tilt_direction([0.0, 0.0, 0.0]), 0.0)
