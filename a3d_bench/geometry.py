"""Small rigid-body helpers on numpy arrays: quaternions (wxyz), rotation errors, relative poses,
displacement, and the support hand's orientation from an approach direction (and finger axis)."""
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


def tilt_direction(rotvec) -> np.ndarray:
    """(2,) the horizontal direction the up-axis leans toward after rotating by `rotvec` (world
    axis-angle, e.g. an attempt's motion[3:6]): the side of an object that went down; zero if none."""
    rv = np.asarray(rotvec, dtype=np.float64)
    th = float(np.linalg.norm(rv))
    if th < 1e-9:
        return np.zeros(2)
    k = rv / th
    z = np.array([0.0, 0.0, 1.0])
    up = z * math.cos(th) + np.cross(k, z) * math.sin(th) + k * (k @ z) * (1.0 - math.cos(th))  # Rodrigues
    return up[:2]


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


def rotation_from_direction(d, roll: float = 0.0) -> np.ndarray:
    """The support hand's orientation for approach direction d (d points from the surface toward
    the hand; tasks/support.py): R with R[:, 2] = -d; roll (rad) turns the finger axis about d. Handles vertical d."""
    d = np.asarray(d, dtype=np.float64)
    n = np.linalg.norm(d)
    if not np.isfinite(n) or n < 1e-9:
        raise ValueError(f"direction must be a finite non-zero vector, got {d}")
    z = -d / n
    ref = np.array([0.0, 0.0, 1.0]) if abs(z[2]) < 0.9 else np.array([1.0, 0.0, 0.0])
    x = np.cross(ref, z)
    x /= np.linalg.norm(x)
    y = np.cross(z, x)
    c, s = np.cos(roll), np.sin(roll)
    x, y = c * x + s * y, -s * x + c * y
    return np.stack([x, y, z], axis=1)


def rotation_from_axes(d, finger_axis) -> np.ndarray:
    """R with R[:, 2] = -d and the finger-opening axis R[:, 1] as close as possible to finger_axis."""
    z = -np.asarray(d, dtype=np.float64)
    z /= np.linalg.norm(z)
    y = np.asarray(finger_axis, dtype=np.float64)
    y = y - y.dot(z) * z
    if np.linalg.norm(y) < 1e-6:
        return rotation_from_direction(d)
    y /= np.linalg.norm(y)
    return np.stack([np.cross(y, z), y, z], axis=1)


def rotations_from_directions(d: np.ndarray) -> np.ndarray:
    """(C, 3) directions -> (C, 3, 3): `rotation_from_direction` with roll 0, for many at once."""
    d = np.asarray(d, dtype=np.float64)
    z = -d / np.linalg.norm(d, axis=1, keepdims=True)
    ref = np.where((np.abs(z[:, 2]) < 0.9)[:, None], [0.0, 0.0, 1.0], [1.0, 0.0, 0.0])
    x = np.cross(ref, z)
    x /= np.linalg.norm(x, axis=1, keepdims=True)
    return np.stack([x, np.cross(z, x), z], axis=2)


def rotations_from_axes(d: np.ndarray, finger_axis: np.ndarray) -> np.ndarray:
    """(C, 3) directions and finger axes -> (C, 3, 3): `rotation_from_axes` for many at once."""
    z = -np.asarray(d, dtype=np.float64)
    z = z / np.linalg.norm(z, axis=1, keepdims=True)
    y = np.asarray(finger_axis, dtype=np.float64)
    y = y - np.einsum("ci,ci->c", y, z)[:, None] * z
    n = np.linalg.norm(y, axis=1)
    out = rotations_from_directions(d)
    ok = n >= 1e-6
    y = y[ok] / n[ok, None]
    out[ok] = np.stack([np.cross(y, z[ok]), y, z[ok]], axis=2)
    return out
