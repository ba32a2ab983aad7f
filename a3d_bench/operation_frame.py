"""The operation frame: where every learned method's inputs live (docs/design.md, "The operation frame").

Built from what the observation holds and nothing else (the tool's grasp pose, p_op, gravity):
    z  = up (gravity), so the frame is a turn about z of the world;
    x  = the tool's motion axis projected on the horizontal plane where the motion is horizontal
         (push, pull: the rail axis as the tool's approach axis gives it), else the horizontal
         direction from the base's centroid to p_op (screw: the leg sits at p_op; pick-up: the
         tool holds the rim at p_op);
    origin = the base's centroid.
In it "block the face the tool drags toward" and "grasp across from the tool" are one function
of the geometry on every furniture type and every yaw: a sliding door, whose rail is parallel to
its handle face, reads as "+x face" exactly like a drawer, whose rail is across it.

Also here: the tool's motion axis itself (`tool_motion_axes`), which the heuristic reads too, so
the rule and the learned methods agree on what "the axis the tool moves along" is.
Everything is batched numpy (leading axis = sample); `yaw` angles are in radians.
"""
from __future__ import annotations

import numpy as np

from .geometry import quat_to_mat

UP = np.array([0.0, 0.0, 1.0])
HORIZONTAL_MOTION_TASKS = ("push", "pull")  # the tool moves the part along a horizontal rail
# below this horizontal length (m, or unit-vector length for the axis) a direction is taken as
# vertical and the frame falls back to the next rule (then to the world's x)
_DEGENERATE = 1e-6


def tool_motion_axes(task: str, tool_grasp: np.ndarray) -> np.ndarray:
    """(B, 7) tool grasp poses [xyz, wxyz] -> (B, 3) unit axes the operation moves along, as the
    tool knows them: screw: the leg axis the hand came down along (its sign is the hidden thread's
    business); push: the approach (into the base); pull: back along the approach (out of it);
    pick-up: up."""
    g = np.asarray(tool_grasp, dtype=np.float64).reshape(-1, 7)
    if task == "pickup":
        return np.broadcast_to(UP, (len(g), 3)).copy()
    # one pose: quat_to_mat's scalar path, the arithmetic the heuristic's published cells ran on
    rot = quat_to_mat(g[0, 3:])[None] if len(g) == 1 else quat_to_mat(g[:, 3:])
    approach = rot[:, :, 2]  # the TCP's z axis
    return approach if task == "push" else -approach


def operation_yaw(task: str, p_op: np.ndarray, tool_grasp: np.ndarray, centroid: np.ndarray) -> np.ndarray:
    """(B,) the yaw of the frame's x axis in the world: p_op (B, 3), tool_grasp (B, 7), centroid (B, 3)
    of the base part (the frame's origin)."""
    p_op = np.asarray(p_op, dtype=np.float64).reshape(-1, 3)
    centroid = np.asarray(centroid, dtype=np.float64).reshape(-1, 3)
    radial = (p_op - centroid)[:, :2]
    if task in HORIZONTAL_MOTION_TASKS:
        x = tool_motion_axes(task, tool_grasp)[:, :2]
        flat = np.linalg.norm(x, axis=1) < _DEGENERATE
        x[flat] = radial[flat]  # a vertical approach (no such pose today): fall back to the radial rule
    else:
        x = radial
    x = np.where((np.linalg.norm(x, axis=1) < _DEGENERATE)[:, None], [1.0, 0.0], x)  # p_op above the centroid
    return np.arctan2(x[:, 1], x[:, 0])


def yaw_rotations(yaw: np.ndarray) -> np.ndarray:
    """(B,) yaw (rad) -> (B, 3, 3) turns about z; column 0 is the frame's x in the world."""
    c, s = np.cos(yaw), np.sin(yaw)
    z, o = np.zeros_like(c), np.ones_like(c)
    return np.stack([c, -s, z, s, c, z, z, z, o], -1).reshape(-1, 3, 3)


def to_frame(v: np.ndarray, yaw: np.ndarray) -> np.ndarray:
    """World vectors v (B, ..., 3) -> the frame of yaw (B,): R(yaw)^T v (subtract the origin from
    points first)."""
    r = yaw_rotations(np.asarray(yaw, dtype=np.float64))
    shape = np.shape(v)
    flat = np.asarray(v, dtype=np.float64).reshape(shape[0], -1, 3)
    return np.einsum("bji,bnj->bni", r, flat).reshape(shape)


def from_frame(v: np.ndarray, yaw: np.ndarray) -> np.ndarray:
    """Frame vectors v (B, ..., 3) -> world: R(yaw) v (add the origin to points after)."""
    return to_frame(v, -np.asarray(yaw, dtype=np.float64))


def grasp_in_frame(tool_grasp: np.ndarray, centroid: np.ndarray, yaw: np.ndarray) -> np.ndarray:
    """(B, 9) the tool grasp pose in the frame: position (3) and the first two columns of its
    rotation (6, the continuous 6-D rotation representation)."""
    g = np.asarray(tool_grasp, dtype=np.float64).reshape(-1, 7)
    pos = to_frame(g[:, :3] - np.asarray(centroid, dtype=np.float64).reshape(-1, 3), yaw)
    rot = to_frame(np.swapaxes(quat_to_mat(g[:, 3:]).reshape(-1, 3, 3), 1, 2)[:, :2], yaw)  # its x and y axes
    return np.concatenate([pos, rot.reshape(-1, 6)], axis=1)
