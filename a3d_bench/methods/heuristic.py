"""`heuristic`: hand-written geometric rules per task category (geometry only, never part ids).

screw  : press straight down on the top surface at the point farthest from the screw axis
         (largest lever arm against the thread torque);
push/pull: block the base on the face it is dragged toward (outward normal along the tool's
         motion), high on that face and near the line of force, approached from 45 deg above;
pickup : grasp from above in the top 10 % of the object's height, farthest from the tool's grasp,
         fingers opening along the radial direction (across the wall).
Points within `avoid_radius` of an earlier failed support are skipped (simple use of context).
Of the best-scored points the first whose start pose is clear is executed (`start_check`, the
start-pose rule of methods/start_pose.py, which every proposing method follows).
The axes come from what the robot knows about its own tool (the observation's tool grasp pose,
whose approach axis is the screw axis / the rail axis): never the hidden state (the thread's
hand, a rail's asymmetry, a load's centre of mass), which a static rule cannot know.
"""
from __future__ import annotations

import numpy as np

from ..operation_frame import tool_motion_axes
from ..provenance import BehaviourChange
from .base import Decision, SupportMethod, protocol_action
from .registry import register_method
from .start_pose import START_CANDIDATES, first_startable

UP = np.array([0.0, 0.0, 1.0])


def tilt_up(n: np.ndarray, elevation_deg: float) -> np.ndarray:
    """(N, 3) normals -> their horizontal part raised to `elevation_deg` (vertical ones -> up)."""
    h = n.copy()
    h[:, 2] = 0.0
    norm = np.linalg.norm(h, axis=1, keepdims=True)
    e = np.deg2rad(elevation_deg)
    out = np.cos(e) * h / np.maximum(norm, 1e-9) + np.sin(e) * UP
    out[norm[:, 0] < 1e-6] = UP
    return out


def top_of_cloud(z: np.ndarray) -> np.ndarray:
    """(N,) bool: the points in the top 10 % of the cloud's height (pick-up's rim band)."""
    return z >= z.min() + 0.9 * (z.max() - z.min())


def tool_motion_axis(obs) -> np.ndarray:
    """The operation's axis as the tool knows it (operation_frame.tool_motion_axes): screw: the leg
    axis (sign unknown: the thread's hand is hidden); push / pull: the direction the tool moves the
    part (pull: out of the base, the way the hand faces from; push: in); pick-up: up."""
    return tool_motion_axes(obs.task, np.asarray(obs.tool_grasp)[None])[0]


def heuristic_scores(obs) -> tuple[np.ndarray, np.ndarray]:
    """Per-point score (higher = better, -inf = not allowed) and per-point direction, for obs.task."""
    pts = obs.base_points.astype(np.float64)
    xyz, nrm = pts[:, :3], pts[:, 3:6]
    f = tool_motion_axis(obs)
    rel = xyz - obs.p_op
    dirs = nrm.copy()
    if obs.task == "screw":
        axis = f / np.linalg.norm(f)
        lever = np.linalg.norm(rel - (rel @ axis)[:, None] * axis, axis=1)
        score = np.where(nrm @ UP > 0.8, lever, -np.inf)
        dirs[:] = UP
    elif obs.task in ("push", "pull"):
        facing = nrm @ f
        lateral = np.linalg.norm(rel - (rel @ f)[:, None] * f, axis=1)
        # prefer the top of the blocking face: the gripper stays clear of the moving part below
        score = np.where(facing > 0.8, xyz[:, 2] - 0.5 * lateral, -np.inf)
        dirs = tilt_up(nrm, 45.0)
    elif obs.task == "pickup":
        top = top_of_cloud(xyz[:, 2])
        far = np.linalg.norm(rel[:, :2], axis=1)
        score = np.where(top, far, -np.inf)
        dirs[:] = UP
    else:
        raise ValueError(f"no heuristic for task {obs.task!r}; valid: screw, push, pull, pickup")
    return score, dirs


@register_method("heuristic")
class HeuristicSupport(SupportMethod):
    name = "heuristic"
    arg_ranges = {"avoid_radius": (0.0, None)}  # m
    behaviour_changes = (BehaviourChange("the pick-up fingers open along the radial (R[:, 1]), across the wall",
                                         ("pickup",)),)

    def __init__(self, seed: int = 0, avoid_radius: float = 0.05, start_check: bool = True):
        self.avoid_radius = avoid_radius
        self.start_check = bool(start_check)

    def act(self, obs, context, env=None) -> Decision:
        score, dirs = heuristic_scores(obs)
        xyz = obs.base_points[:, :3]
        for c in context:
            if c.action is not None:
                score = np.where(np.linalg.norm(xyz - c.action.point, axis=1) < self.avoid_radius, -np.inf, score)
        if not np.isfinite(score).any():
            score, dirs = heuristic_scores(obs)  # everything excluded: fall back to the plain rule
        if not np.isfinite(score).any():
            return Decision(None)
        i, action = best_startable(obs, score, dirs, self.start_check)  # pick-up: fingers across the wall
        finite = np.isfinite(score)
        vis = np.zeros(len(score))
        if finite.any():
            s = score[finite]
            vis[finite] = (s - s.min()) / max(s.max() - s.min(), 1e-9)
        return Decision(action, scores=vis, candidates=xyz[np.argsort(-score)[:10]])

    def config(self) -> dict:
        return {"avoid_radius": self.avoid_radius, "start_check": self.start_check}


def best_startable(obs, score: np.ndarray, dirs: np.ndarray, start_check: bool):
    """(index, action): of the START_CANDIDATES best-scored base points (finite scores, highest
    first), the first whose start pose is clear (the start-pose rule), or the best one when
    `start_check` is off or none is clear. The heuristics' one way to turn scores into a support."""
    xyz = obs.base_points[:, :3]
    n = START_CANDIDATES if start_check else 1
    order = np.argsort(-score, kind="stable")[:n]
    order = order[np.isfinite(score[order])]
    actions = [protocol_action(obs, xyz[i], dirs[i]) for i in order]
    k = first_startable(obs, actions)
    return int(order[k]), actions[k]
