"""Which support candidates would start with the gripper inside the observed scene.

The executor refuses a start pose in contact ("collision", tasks/support_execution.py) and the
attempt is spent. A method that ranks many candidates can drop those first, from what it sees
(`startable`, the one rule every method that uses the check calls):
the gripper's collision pieces (sim/gripper_shape.py) placed at each candidate's start pose
(`support_clearance` off p_sp along d, hand `TCP_OFFSET` further) against the observed cloud of
every part and the table top. The cloud is partial (cameras), so this finds the collisions the
cameras can show, not all of them; a pose it passes may still be refused.
"""
from __future__ import annotations

from functools import lru_cache

import numpy as np
import torch

from ..sim.gripper_shape import TCP_OFFSET, gripper_pieces

TABLE_TOP_Z = 0.0  # the table's top face (world z), where every part rests


@lru_cache(maxsize=8)
def _piece_tensors(finger: float, margin: float):
    """The gripper's vertices, its bounding box grown by `margin` and each convex piece's planes
    (normals, offsets + margin), built once per finger opening (every decision asks again)."""
    pieces = gripper_pieces(finger)
    verts = np.concatenate([p.vertices for p in pieces])
    lo, hi = torch.as_tensor(verts.min(0) - margin), torch.as_tensor(verts.max(0) + margin)
    return verts, lo, hi, tuple((torch.tensor(p.normals), torch.tensor(p.offsets + margin)) for p in pieces)


def start_pose_clear(cloud_xyz: np.ndarray, points: np.ndarray, rotations: np.ndarray, clearance: float,
                     finger: float, margin: float = 0.0, chunk: int = 512) -> np.ndarray:
    """(C,) bool: True where the gripper at candidate c's start pose holds no cloud point (within
    `margin` m of a piece) and stays above the table. cloud_xyz (N, 3); points (C, 3) p_sp;
    rotations (C, 3, 3) R (hand frame in the world); `finger` the fingers' opening (m)."""
    verts, lo_t, hi_t, planes = _piece_tensors(float(finger), float(margin))
    R = np.asarray(rotations, dtype=np.float64)
    hand = np.asarray(points, dtype=np.float64) - (clearance + TCP_OFFSET) * R[:, :, 2]
    clear = (hand[:, 2] + np.einsum("cj,vj->cv", R[:, 2], verts).min(1)) > TABLE_TOP_Z  # row 2 of R @ v
    cloud = torch.as_tensor(np.asarray(cloud_xyz, dtype=np.float64))
    for s in range(0, len(R), chunk):
        Rc, hc = torch.as_tensor(R[s:s + chunk]), torch.as_tensor(hand[s:s + chunk])
        q = torch.einsum("cni,cij->cnj", cloud[None] - hc[:, None], Rc)  # points in each hand frame
        near = ((q >= lo_t) & (q <= hi_t)).all(-1)                        # inside the gripper's box
        c_idx, n_idx = near.nonzero(as_tuple=True)
        if len(c_idx) == 0:
            continue
        qn = q[c_idx, n_idx]
        hit = torch.zeros(len(qn), dtype=torch.bool)
        for normals, offsets in planes:
            hit |= ((qn @ normals.T) <= offsets).all(-1)
        bad = torch.zeros(len(Rc), dtype=torch.bool)
        bad[c_idx[hit]] = True
        clear[s:s + chunk] &= ~bad.numpy()
    return clear


def startable(obs, points: np.ndarray, directions: np.ndarray) -> np.ndarray:
    """(C,) bool: the candidates (p_sp, approach direction d) whose start pose, with the orientation
    the protocol completes (methods/base.protocol_rotations) and the task's start distance and
    finger opening, holds no observed point; all of them if none is clear (the best one is then
    tried and refused, as without the check)."""
    from ..tasks.defaults import task_defaults
    from .base import protocol_rotations

    facts = task_defaults(obs.task)
    p = np.asarray(points, dtype=np.float64)
    clear = start_pose_clear(obs.points[:, :, :3].reshape(-1, 3), p, protocol_rotations(obs, p, directions),
                             facts.config.support_clearance, facts.finger_start)
    return clear if clear.any() else np.ones_like(clear)
