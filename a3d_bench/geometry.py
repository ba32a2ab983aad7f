"""Small rigid-body helpers on numpy arrays: quaternions (wxyz), rotation errors, relative poses,
displacement."""
from __future__ import annotations

import math

import numpy as np


def quat_to_mat(q) -> np.ndarray:
    """(..., 4) wxyz -> (..., 3, 3)."""
    q = np.asarray(q, dtype=float)
    if q.shape == (4,):  # the common case (a body's pose every control step): plain floats, ~10x faster
        n = math.sqrt(float(q @ q))
        w, x, y, z = (float(v) / n for v in q)
        return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
                         [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
                         [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]])
    q = q / np.linalg.norm(q, axis=-1, keepdims=True)
    w, x, y, z = np.moveaxis(q, -1, 0)
    return np.stack([
        np.stack([1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)], -1),
        np.stack([2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)], -1),
        np.stack([2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)], -1),
    ], -2)


def quat_difference_rotvec(q_target, q_current) -> np.ndarray:
    """Rotation vector (axis * angle, the shorter way) of q_target * conj(q_current), both wxyz unit
    quaternions given as 4 floats: the orientation error of an IK step, in plain scalar maths
    (it runs every iteration; numpy's per-call overhead would dominate)."""
    tw, tx, ty, tz = q_target
    cw, cx, cy, cz = q_current
    w = tw * cw + tx * cx + ty * cy + tz * cz
    x = -tw * cx + tx * cw - ty * cz + tz * cy
    y = -tw * cy + tx * cz + ty * cw - tz * cx
    z = -tw * cz - tx * cy + ty * cx + tz * cw
    if w < 0.0:
        w, x, y, z = -w, -x, -y, -z
    s = math.sqrt(x * x + y * y + z * z)
    if s < 1e-12:
        return np.array([2.0 * x, 2.0 * y, 2.0 * z])
    k = 2.0 * math.atan2(s, w) / s
    return np.array([k * x, k * y, k * z])


def mat_to_quat(m) -> np.ndarray:
    """(3, 3) rotation -> wxyz (w >= 0)."""
    m = np.asarray(m, dtype=float)
    t = np.trace(m)
    if t > 0:
        s = np.sqrt(t + 1.0) * 2
        q = [0.25 * s, (m[2, 1] - m[1, 2]) / s, (m[0, 2] - m[2, 0]) / s, (m[1, 0] - m[0, 1]) / s]
    else:
        i = int(np.argmax(np.diag(m)))
        j, k = (i + 1) % 3, (i + 2) % 3
        s = np.sqrt(1.0 + m[i, i] - m[j, j] - m[k, k]) * 2
        q = np.zeros(4)
        q[0] = (m[k, j] - m[j, k]) / s
        q[1 + i] = 0.25 * s
        q[1 + j] = (m[j, i] + m[i, j]) / s
        q[1 + k] = (m[k, i] + m[i, k]) / s
    q = np.asarray(q, dtype=float)
    return q if q[0] >= 0 else -q


def pose_to_mat(raw_pose) -> np.ndarray:
    """(7,) [x y z qw qx qy qz] -> (4, 4)."""
    raw = np.asarray(raw_pose, dtype=float)
    T = np.eye(4)
    T[:3, :3] = quat_to_mat(raw[3:7])
    T[:3, 3] = raw[:3]
    return T


def relative_transform(raw0, raw1) -> np.ndarray:
    """The base's motion over an attempt as the 3x4 matrix T0^-1 T1 (in the start frame)."""
    return (np.linalg.inv(pose_to_mat(raw0)) @ pose_to_mat(raw1))[:3, :4]


def world_motion(raw0, raw1) -> np.ndarray:
    """The base's motion over an attempt in the world frame (the frame of the observed clouds):
    (6,) [translation of the origin p1 - p0 (m), rotation vector of R1 R0^T (rad)]. Unlike the
    start-frame `relative_transform`, it does not turn with the base's random yaw."""
    raw0, raw1 = np.asarray(raw0, dtype=float), np.asarray(raw1, dtype=float)
    return np.concatenate([raw1[:3] - raw0[:3], quat_difference_rotvec(raw1[3:7], raw0[3:7])])


def rotation_angle_deg(R) -> float:
    c = (np.trace(np.asarray(R)) - 1) / 2
    return float(np.degrees(np.arccos(np.clip(c, -1.0, 1.0))))


def pose_delta(raw0, raw1) -> tuple[float, float]:
    """(translation in m, rotation angle in deg) between two poses."""
    rel = relative_transform(raw0, raw1)
    return float(np.linalg.norm(np.asarray(raw1[:3]) - np.asarray(raw0[:3]))), rotation_angle_deg(rel[:, :3])


def yaw(raw) -> float:
    R = quat_to_mat(np.asarray(raw, dtype=float)[3:7])
    return float(np.arctan2(R[1, 0], R[0, 0]))
