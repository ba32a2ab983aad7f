"""`random`: a uniform base point; direction = its normal tilted by up to `max_tilt` deg, kept upward.
Of up to START_CANDIDATES such draws the first whose start pose is clear is executed (the start-pose
rule of methods/start_pose.py; `start_check=False`: the first draw)."""
from __future__ import annotations

import numpy as np

from ..tasks.support import make_action
from .base import Decision, SupportMethod
from .registry import register_method
from .start_pose import first_clear_draw


DEFAULT_MAX_TILT = 30.0  # deg: the random baseline's and the data sampler's default


def perturb_direction(n: np.ndarray, max_tilt_deg: float, rng: np.random.Generator) -> np.ndarray:
    """Rotate unit n by a uniform angle in [0, max_tilt] about a random axis perpendicular to n.
    Works for vertical normals too (no atan2 of a zero horizontal component); the result is
    reflected to point upward (z >= 0) since the gripper cannot come from below the table."""
    n = n / np.linalg.norm(n)
    a = rng.normal(size=3)
    a -= a.dot(n) * n
    a /= np.linalg.norm(a)
    t = np.deg2rad(rng.uniform(0, max_tilt_deg))
    d = np.cos(t) * n + np.sin(t) * np.cross(a, n)
    if d[2] < 0:
        d[2] = -d[2]
    return d / np.linalg.norm(d)


@register_method("random")
class RandomSupport(SupportMethod):
    name = "random"
    arg_ranges = {"max_tilt": (0.0, 90.0)}  # deg from the normal

    def __init__(self, seed: int = 0, max_tilt: float = DEFAULT_MAX_TILT, start_check: bool = True):
        self.seed, self.max_tilt = seed, max_tilt
        self.start_check = bool(start_check)
        self.rng = np.random.default_rng(seed)

    def reset(self, episode_seed: int) -> None:
        self.rng = np.random.default_rng([self.seed, episode_seed])

    def draw(self, obs):
        """One uniform draw: a base point, its tilted normal and a roll."""
        pts = obs.base_points
        i = int(self.rng.integers(len(pts)))
        d = perturb_direction(pts[i, 3:6].astype(np.float64), self.max_tilt, self.rng)
        return make_action(pts[i, :3], d, roll=float(self.rng.uniform(-np.pi, np.pi)))

    def act(self, obs, context, env=None) -> Decision:
        return Decision(first_clear_draw(obs, lambda: self.draw(obs), self.start_check))

    def config(self) -> dict:
        return {"seed": self.seed, "max_tilt": self.max_tilt, "start_check": self.start_check}
