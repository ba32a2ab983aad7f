"""`heuristic-adaptive`: a hand-written rule that reads the interaction context. Its first attempt
is the heuristic's (methods/heuristic.py); after a failed attempt that moved the base, it places the
next support against the motion that attempt showed (the context's world-frame motion, translation
and rotation vector, and the clouds before it), never against hidden state:

screw     the base turned about the screw axis in the sense the thread drove it: block a side face
          that leads that turn (its outward normal along the observed motion there), where the
          observed motion was largest (the longest lever), approached from `elevation` above;
push/pull the tool drags the base along its axis and the rail's friction turns it: the heuristic's
          block (the face the base is dragged toward, high, near a line of force along the tool's
          axis) with that line moved `shift` across the face from the failed support toward the
          side that swung forward (the tool's own force then turns the base back);
pickup    the lift tilted toward the load's side of the grasp line: the rim point nearest the failed
          grasp turned `turn` degrees about the tool's grasp toward that side (the grasp line swung
          toward the load), fingers across the wall.

It is the baseline for whether learning is needed to adapt: A3D's retries are compared with a rule
that uses the same context. A failed attempt that did not move the base (invalid, unreachable)
shows nothing: the next one is the heuristic's, away from the earlier supports. Of the best-scored
points the first with a clear start pose is executed (the start-pose rule). Not privileged:
it sees what every method sees (tests/sim/test_heuristic_adaptive.py).
"""
from __future__ import annotations

import numpy as np

from ..geometry import tilt_direction
from .base import ContextEntry, Decision, SupportMethod, clear_of_failed
from .heuristic import UP, best_startable, heuristic_scores, tilt_up, tool_motion_axis, top_of_cloud
from .registry import register_method

MIN_MOTION = 1e-4  # m: below this an attempt showed no motion to place the next support against


def observed_motion(entry: ContextEntry, xyz: np.ndarray) -> np.ndarray:
    """(N, 3) the base's displacement at the points `xyz` over the attempt of `entry` (small-angle),
    from its world-frame rotation vector w and translation t. The base's origin, about which t is
    measured, is not observed, so the pivot is taken where the task fixes it: on screw the base
    turns about the screw's axis through p_op (v = w x (x - p_op)); elsewhere about the observed
    cloud's centroid, v = w x (x - c) + t (push / pull and pick-up use only what a pivot cannot
    change: which side moved further along the tool's axis, and the tilt's direction)."""
    t, w = np.asarray(entry.motion[:3], dtype=np.float64), np.asarray(entry.motion[3:6], dtype=np.float64)
    obs = entry.observation
    if obs.task == "screw":
        return np.cross(w, xyz - np.asarray(obs.p_op, dtype=np.float64))
    c = obs.base_points[:, :3].astype(np.float64).mean(axis=0)
    return np.cross(w, xyz - c) + t


def leading_face_scores(xyz: np.ndarray, nrm: np.ndarray, motion: np.ndarray, elevation: float,
                        sides_only: bool) -> tuple[np.ndarray, np.ndarray]:
    """screw: score and approach per point for blocking a face that leads `motion`: allowed where the
    point's horizontal outward normal points along the horizontal motion there (cos > 0.7), scored
    by how far it moved there (+ a little height), approached from `elevation` above the normal."""
    v = motion.copy()
    v[:, 2] = 0.0
    speed = np.linalg.norm(v, axis=1)
    n = nrm.copy()
    n[:, 2] = 0.0
    nn = np.linalg.norm(n, axis=1)
    along = np.einsum("ij,ij->i", n, v) / np.maximum(nn * speed, 1e-12)
    ok = (along > 0.7) & (nn > 0.3)
    if sides_only:
        ok &= np.abs(nrm[:, 2]) < 0.5
    height = (xyz[:, 2] - xyz[:, 2].min()) / max(float(np.ptp(xyz[:, 2])), 1e-9)
    score = np.where(ok, speed / max(float(speed.max()), 1e-12) + 0.2 * height, -np.inf)
    return score, tilt_up(nrm, elevation)


def dragged_face_scores(obs, xyz: np.ndarray, nrm: np.ndarray, motion: np.ndarray, previous: np.ndarray,
                        shift: float, elevation: float) -> tuple[np.ndarray, np.ndarray]:
    """push / pull: the heuristic's rule on the face the tool drags the base toward (high on it, near
    a line of force along the tool's axis) with that line moved `shift` m across the face from the
    failed support, toward the side the failed attempt moved furthest along the axis (the side that
    swung forward: the turn to counter)."""
    f = tool_motion_axis(obs)
    across = np.cross(f, UP)
    across /= max(float(np.linalg.norm(across)), 1e-12)
    allowed = nrm @ f > 0.8
    lateral_pos = (xyz - previous) @ across
    along = motion @ f
    if allowed.sum() >= 2 and np.ptp(lateral_pos[allowed]) > 1e-6:
        slope = np.polyfit(lateral_pos[allowed], along[allowed], 1)[0]  # which side moved further along f
        side = 1.0 if slope > 0 else -1.0
    else:
        side = 0.0
    line = previous + side * shift * across
    rel = xyz - line
    lateral = np.linalg.norm(rel - (rel @ f)[:, None] * f, axis=1)
    score = np.where(allowed, xyz[:, 2] - 0.5 * lateral, -np.inf)
    return score, tilt_up(nrm, elevation)


def pickup_scores(obs, tilt: np.ndarray, previous: np.ndarray, turn_deg: float) -> tuple[np.ndarray, np.ndarray]:
    """The rim point nearest the failed grasp turned `turn_deg` about the tool's grasp toward the
    side the lift tilted to (the grasp line swung toward the load), among rim points far from the
    tool's grasp."""
    xyz = obs.base_points[:, :3].astype(np.float64)
    far = np.linalg.norm((xyz - obs.p_op)[:, :2], axis=1)
    allowed = top_of_cloud(xyz[:, 2]) & (far >= 0.5 * far.max())
    r = (previous - obs.p_op)[:2]
    side = np.sign(r[0] * tilt[1] - r[1] * tilt[0]) or 1.0  # turning r toward the tilt: counter-clockwise if +
    a = np.deg2rad(turn_deg) * side
    target = obs.p_op[:2] + np.array([[np.cos(a), -np.sin(a)], [np.sin(a), np.cos(a)]]) @ r
    score = np.where(allowed, -np.linalg.norm(xyz[:, :2] - target, axis=1), -np.inf)
    return score, np.tile(UP, (len(xyz), 1))


@register_method("heuristic-adaptive")
class AdaptiveHeuristicSupport(SupportMethod):
    name = "heuristic-adaptive"
    arg_ranges = {"avoid_radius": (0.0, None), "elevation": (0.0, 90.0), "shift": (0.0, None),
                  "turn": (0.0, 90.0)}  # m, deg, m, deg

    def __init__(self, seed: int = 0, avoid_radius: float = 0.05, elevation: float = 45.0, shift: float = 0.05,
                 turn: float = 10.0, start_check: bool = True):
        self.avoid_radius = avoid_radius
        self.start_check = bool(start_check)
        self.elevation = elevation
        self.shift = shift
        self.turn = turn

    def _scores(self, obs, context) -> tuple[np.ndarray, np.ndarray, str]:
        moved = [c for c in context if c.motion is not None and c.action is not None
                 and np.linalg.norm(observed_motion(c, obs.base_points[:, :3].astype(np.float64)), axis=1).max()
                 > MIN_MOTION]
        if not moved:
            score, dirs = heuristic_scores(obs)
            return score, dirs, "heuristic"
        last = moved[-1]
        xyz, nrm = obs.base_points[:, :3].astype(np.float64), obs.base_points[:, 3:6].astype(np.float64)
        if obs.task == "pickup":
            tilt = tilt_direction(last.motion[3:6])
            if np.linalg.norm(tilt) < 1e-6:
                score, dirs = heuristic_scores(obs)
                return score, dirs, "heuristic"
            score, dirs = pickup_scores(obs, tilt, np.asarray(last.action.point, dtype=np.float64), self.turn)
            return score, dirs, "against the tilt"
        motion = observed_motion(last, xyz)
        if obs.task in ("push", "pull"):
            score, dirs = dragged_face_scores(obs, xyz, nrm, motion, np.asarray(last.action.point, dtype=np.float64),
                                              self.shift, self.elevation)
        else:
            score, dirs = leading_face_scores(xyz, nrm, motion, self.elevation, sides_only=True)
        if not np.isfinite(score).any():  # no face leads it (a thin part seen from above): the heuristic
            score, dirs = heuristic_scores(obs)
            return score, dirs, "heuristic"
        return score, dirs, "against the motion"

    def act(self, obs, context, env=None) -> Decision:
        self.last_source = self.name
        score, dirs, source = self._scores(obs, context)
        xyz = obs.base_points[:, :3]
        score = np.where(clear_of_failed(xyz, context, self.avoid_radius), score, -np.inf)
        if not np.isfinite(score).any():
            score, dirs, source = self._scores(obs, context)  # everything excluded: the rule without the avoidance
        if not np.isfinite(score).any():
            return Decision(None)
        self.last_source = f"{self.name} ({source})"
        _, action = best_startable(obs, score, dirs, self.start_check)
        finite = np.isfinite(score)
        vis = np.zeros(len(score))
        s = score[finite]
        vis[finite] = (s - s.min()) / max(float(s.max() - s.min()), 1e-9)
        return Decision(action, scores=vis, candidates=xyz[np.argsort(-score)[:10]])

    def config(self) -> dict:
        return {"avoid_radius": self.avoid_radius, "elevation": self.elevation, "shift": self.shift,
                "turn": self.turn, "start_check": self.start_check}
