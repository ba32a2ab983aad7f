"""The support action u = (p_sp, R): construction from a point and a direction, and validation.

Convention: d is the unit direction from the surface toward where the gripper comes from
(usually the surface normal); the gripper's approach axis (hand z) is -d. R is the hand's
orientation in the world: R[:, 2] = -d, and roll turns R[:, 1], the finger-opening axis (the
Panda hand's finger joints slide along its y), about d.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..geometry import rotation_from_direction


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


class InvalidAction(ValueError):
    """An action that cannot be executed; `reason` is a short machine-readable code."""

    def __init__(self, reason: str, message: str):
        super().__init__(message)
        self.reason = reason


def make_action(point, direction, roll: float = 0.0) -> SupportAction:
    """The support at `point` approached from `direction` (d, module docstring), fingers turned by
    `roll` (rad) about d."""
    d = np.asarray(direction, dtype=np.float64)
    n = np.linalg.norm(d)
    if not np.isfinite(n) or n < 1e-9:
        raise InvalidAction("direction", f"direction must be a finite non-zero vector, got {d}")
    return SupportAction(np.asarray(point, dtype=np.float64), rotation_from_direction(d, roll))


def nearest_rotation(m: np.ndarray) -> np.ndarray:
    """The rotation nearest to a 3x3 matrix in the Frobenius norm (SVD, determinant fixed to +1)."""
    u, _, vt = np.linalg.svd(m)
    d = np.sign(np.linalg.det(u @ vt)) or 1.0
    return u @ np.diag([1.0, 1.0, d]) @ vt


def project_vector_action(v, base_points: np.ndarray) -> SupportAction:
    """A 12-number action (the Gymnasium interface: a sample of the action space, a network's raw
    output) made an executable support: R -> the nearest rotation, p_sp -> the nearest observed base
    point. NaN / inf and wrong shapes stay invalid attempts."""
    a = np.asarray(v, dtype=np.float64)
    if a.shape != (12,):
        raise InvalidAction("shape", f"a vector action has 12 numbers [p_sp (3), R row-major (9)], got shape {a.shape}")
    if not np.all(np.isfinite(a)):
        raise InvalidAction("nan", "support action contains NaN or inf")
    p = base_points[int(np.argmin(np.linalg.norm(base_points[:, :3] - a[:3], axis=1))), :3].astype(np.float64)
    return SupportAction(p, nearest_rotation(a[3:].reshape(3, 3)))


def validate_action(action, base_points: np.ndarray, tolerance: float) -> SupportAction:
    """Coerce and check an action; raises InvalidAction naming the problem. A SupportAction (what
    methods return) is checked as given; a 12-number vector is projected first (project_vector_action)."""
    if not isinstance(action, SupportAction):
        try:
            action = project_vector_action(action, base_points)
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
