"""One support attempt's record (`AttemptResult`) and the score rule that defines the benchmark
(`score_attempt`; docs/protocol.md): r = clip(1 - (alpha g_d + beta g_c), 0, 1) with g_d the
largest motion over its threshold and g_c the goal still missing; success = a valid attempt within
both motion thresholds whose goal completion is within the tolerance. Pure: no simulator here, the
env passes the base's start and end poses and the operation's progress."""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..geometry import relative_transform, rotation_angle_deg, world_motion
from .config import TaskConfig


@dataclass(eq=False)
class AttemptResult:
    """The outcome of one support attempt (what the protocol records)."""

    valid: bool
    reason: str                     # "ok", "displaced", "goal_missed", or the invalid-action code
    success: bool = False
    goal_completion: float = 0.0    # fraction of the operation achieved, cumulative over the episode
    translation: float = 0.0        # m, base origin moved over the attempt
    rotation: float = 0.0           # deg, base rotation angle over the attempt
    yaw: float = 0.0                # deg, unwrapped yaw over the attempt (can exceed 180)
    max_translation: float = 0.0    # largest values seen during the operation
    max_rotation: float = 0.0
    m: np.ndarray = field(default_factory=lambda: np.eye(4)[:3].copy())  # (3, 4) relative SE(3)
    motion: np.ndarray = field(default_factory=lambda: np.zeros(6))     # world frame: translation, rotvec
    # per control step of the operation: time (s), base translation (m), rotation (deg), goal completion;
    # for recordings only (not in summary(), results or datasets)
    trace: np.ndarray = field(default_factory=lambda: np.zeros((0, 4)))
    reward: float = 0.0
    contact_force: float = 0.0      # N at the end of the approach
    contact_with: str = ""          # what the gripper touched first
    sim_time: float = 0.0

    def summary(self) -> dict:
        d = {k: v for k, v in self.__dict__.items() if k not in ("m", "motion", "trace")}
        d["m"] = self.m.reshape(-1).tolist()
        d["motion"] = np.asarray(self.motion).reshape(-1).tolist()
        return d

    def __eq__(self, other) -> bool:  # field by field, the (3, 4) array `m` included
        return isinstance(other, AttemptResult) and self.summary() == other.summary()


def score_attempt(res: AttemptResult, start: np.ndarray, end: np.ndarray, progress_fraction: float,
                  cfg: TaskConfig) -> AttemptResult:
    """Fill `res`'s motion, goal completion, success, reason and reward from the base's start and
    end poses (7-vectors p, q) and the operation's progress / goal amount; returns `res`."""
    res.m = relative_transform(start, end)
    res.motion = world_motion(start, end)
    res.translation = float(np.linalg.norm(end[:3] - start[:3]))
    res.rotation = rotation_angle_deg(res.m[:, :3])
    res.goal_completion = float(np.clip(progress_fraction, 0.0, 1.0))
    within = res.max_translation <= cfg.max_translation and res.max_rotation <= cfg.max_rotation
    goal = res.goal_completion >= 1.0 - cfg.goal_tolerance
    res.success = bool(res.valid and within and goal)
    if res.valid and res.reason == "ok" and not res.success:
        res.reason = "goal_missed"
    g_d = max(res.max_translation / cfg.max_translation, res.max_rotation / cfg.max_rotation)
    g_c = 1.0 - res.goal_completion
    res.reward = float(np.clip(1.0 - (cfg.reward_alpha * g_d + cfg.reward_beta * g_c), 0.0, 1.0))
    if not res.valid:
        res.reward = 0.0
    return res
