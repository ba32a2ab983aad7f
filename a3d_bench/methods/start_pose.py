"""Which support candidates would start with the gripper inside the observed scene, and the one
start-pose rule every built-in method that proposes supports follows.

The executor refuses a start pose in contact ("collision", tasks/support_execution.py) and the
attempt is spent. The rule (docs/protocol.md, "The start-pose rule"): a method offers its
candidates in its own order of preference (A3D and DP3 their proposals or samples, the heuristics
their ranked points, random and the samplers up to START_CANDIDATES independent draws) and executes
the first whose start pose holds no observed point (`first_startable`); when none is clear, its
first. The check, from what the method sees:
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
START_CANDIDATES = 32  # how many candidates a ranking or drawing method offers the check per attempt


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


def clear_start(obs, points: np.ndarray, rotations: np.ndarray) -> np.ndarray:
    """(C,) bool: the candidates (p_sp (C, 3), hand orientation R (C, 3, 3)) whose start pose, at
    the task's start distance and finger opening, holds no observed point and stays above the table."""
    from ..tasks.defaults import task_defaults

    facts = task_defaults(obs.task)
    return start_pose_clear(obs.points[:, :, :3].reshape(-1, 3), np.asarray(points, dtype=np.float64),
                            np.asarray(rotations, dtype=np.float64), facts.config.support_clearance,
                            facts.finger_start)


def first_startable(obs, actions) -> int:
    """The index of the first of `actions` (SupportActions, in the method's order of preference) whose
    start pose is clear (`clear_start`); 0 when none is (the first is then tried and refused, as
    without the check). The one rule of the methods that propose supports (module docstring)."""
    if len(actions) <= 1:
        return 0
    clear = clear_start(obs, np.stack([a.point for a in actions]), np.stack([a.rotation for a in actions]))
    return int(np.argmax(clear)) if clear.any() else 0


def first_clear_draw(obs, draw, start_check: bool = True):
    """The rule for a method that draws its candidates (random, side, face): START_CANDIDATES calls
    of `draw()` (one when `start_check` is off), every draw made before any is checked (so the draws
    a seed gives do not depend on the scene), then the first whose start pose is clear."""
    actions = [draw() for _ in range(START_CANDIDATES if start_check else 1)]
    return actions[first_startable(obs, actions)]


def startable(obs, points: np.ndarray, directions: np.ndarray) -> np.ndarray:
    """(C,) bool: the candidates (p_sp, approach direction d) whose start pose, with the orientation
    the protocol completes (methods/base.protocol_rotations), is clear (`clear_start`); all of them if
    none is clear (the best one is then tried and refused, as without the check)."""
    from .base import protocol_rotations

    p = np.asarray(points, dtype=np.float64)
    clear = clear_start(obs, p, protocol_rotations(obs, p, directions))
    return clear if clear.any() else np.ones_like(clear)
