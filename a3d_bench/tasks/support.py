"""The support action u = (p_sp, R): construction from a point and a direction, and validation.

Convention: d is the unit direction from the surface toward where the gripper comes from
(usually the surface normal); the gripper's approach axis (hand z) is -d. R is the hand's
orientation in the world: R[:, 2] = -d, and roll turns R[:, 1], the finger-opening axis (the
Panda hand's finger joints slide along its y), about d.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class SupportAction:
    point: np.ndarray        # (3,) p_sp, world frame
    rotation: np.ndarray     # (3, 3) R in SO(3), hand frame in world

    @property
    def direction(self) -> np.ndarray:
        """d: unit vector from the surface toward the gripper (= -approach axis)."""
        return -self.rotation[:, 2]

    def to_vector(self) -> np.ndarray:
        """(12,) [p_sp (3), R row-major (9)]: the gym action layout."""
        return np.concatenate([self.point, self.rotation.reshape(-1)]).astype(np.float64)

    @classmethod
    def from_vector(cls, v) -> "SupportAction":
        v = np.asarray(v, dtype=np.float64).reshape(-1)
        if v.shape != (12,):
            raise InvalidAction("shape", f"action must have 12 numbers [p(3), R(9)], got shape {v.shape}")
        return cls(v[:3].copy(), v[3:].reshape(3, 3).copy())


class InvalidAction(ValueError):
    """An action that cannot be executed; `reason` is a short machine-readable code."""

    def __init__(self, reason: str, message: str):
        super().__init__(message)
        self.reason = reason


def rotation_from_direction(d, roll: float = 0.0) -> np.ndarray:
    """R with R[:, 2] = -d; roll (rad) turns the finger axis about d. Handles vertical d."""
    d = np.asarray(d, dtype=np.float64)
    n = np.linalg.norm(d)
    if not np.isfinite(n) or n < 1e-9:
        raise InvalidAction("direction", f"direction must be a finite non-zero vector, got {d}")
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


def make_action(point, direction, roll: float = 0.0) -> SupportAction:
    return SupportAction(np.asarray(point, dtype=np.float64), rotation_from_direction(direction, roll))


def validate_action(action, base_points: np.ndarray, tolerance: float) -> SupportAction:
    """Coerce and check an action; raises InvalidAction naming the problem."""
    if not isinstance(action, SupportAction):
        try:
            action = SupportAction.from_vector(action)
        except InvalidAction:
            raise
        except Exception as e:  # noqa: BLE001 - any garbage is an invalid action
            raise InvalidAction("type", f"cannot read a support action from {type(action).__name__}: {e}") from None
    p, R = np.asarray(action.point, dtype=np.float64), np.asarray(action.rotation, dtype=np.float64)
    if p.shape != (3,) or R.shape != (3, 3):
        raise InvalidAction("shape", f"point must be (3,) and rotation (3, 3), got {p.shape} and {R.shape}")
    if not (np.all(np.isfinite(p)) and np.all(np.isfinite(R))):
        raise InvalidAction("nan", "support action contains NaN or inf")
    if np.abs(R.T @ R - np.eye(3)).max() > 1e-3 or np.linalg.det(R) < 0.99:
        raise InvalidAction("rotation", "rotation is not in SO(3) (R^T R != I or det != 1)")
    dist = float(np.min(np.linalg.norm(base_points[:, :3] - p, axis=1)))
    if dist > tolerance:
        raise InvalidAction("off_part", f"support point is {dist * 100:.1f} cm from the base part's cloud "
                                        f"(tolerance {tolerance * 100:.1f} cm)")
    return SupportAction(p, R)
