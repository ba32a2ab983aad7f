"""`side`: the data sampler's designated region for blocks from the side: a uniform base point on a
side-facing surface (normal within `max_normal_z` of horizontal), approached along its normal raised
to `elevation` deg and tilted by up to `max_tilt` deg about a random axis.

Why it exists (docs/design.md, "A side sampler in the data, not a smarter model"; docs/dataset.md,
"Why a side sampler"): the hidden state of v0.3 (a thread's hand, a rail's asymmetry, a load's
offset) decides *which side* must be blocked, and the base's motion after a failure says which. The
random sampler (normal tilted by <= 30 deg) lands on side faces only in proportion to their area and
the heuristic presses straight down, so a dataset of those two holds few side blocks and almost no
evidence of how the side that works depends on the motion seen.
Like the heuristic it is geometry only: both sides are drawn alike, never the hidden state.
Points within `avoid_radius` of an earlier failed support are skipped (the next try goes elsewhere).
Of up to START_CANDIDATES draws the first whose start pose is clear is executed (the start-pose rule).
"""
from __future__ import annotations

import numpy as np

from ..tasks.support import make_action
from .base import Decision, SupportMethod, clear_of_failed
from .heuristic import tilt_up
from .random import perturb_direction
from .registry import register_method
from .start_pose import first_clear_draw


@register_method("side")
class SideSampler(SupportMethod):
    role = "data sampler"
    name = "side"
    arg_ranges = {"elevation": (0.0, 90.0), "max_tilt": (0.0, 90.0), "max_normal_z": (0.0, 1.0),
                  "avoid_radius": (0.0, None)}

    def __init__(self, seed: int = 0, elevation: float = 45.0, max_tilt: float = 20.0, max_normal_z: float = 0.5,
                 avoid_radius: float = 0.05, start_check: bool = True):
        self.start_check = bool(start_check)
        self.seed, self.elevation, self.max_tilt = seed, elevation, max_tilt
        self.max_normal_z, self.avoid_radius = max_normal_z, avoid_radius
        self.rng = np.random.default_rng([seed, 5])

    def reset(self, episode_seed: int) -> None:
        self.rng = np.random.default_rng([self.seed, episode_seed, 5])

    def act(self, obs, context, env=None) -> Decision:
        pts = obs.base_points.astype(np.float64)
        xyz, nrm = pts[:, :3], pts[:, 3:6]
        allowed = np.abs(nrm[:, 2]) <= self.max_normal_z
        allowed &= clear_of_failed(xyz, context, self.avoid_radius)
        if not allowed.any():  # no side face left (or none at all): any side-facing point, then any point
            allowed = np.abs(nrm[:, 2]) <= self.max_normal_z
            if not allowed.any():
                allowed = np.ones(len(pts), bool)
        def draw():
            i = int(self.rng.choice(np.flatnonzero(allowed)))
            d = perturb_direction(tilt_up(nrm[i:i + 1], self.elevation)[0], self.max_tilt, self.rng)
            return make_action(xyz[i], d, roll=float(self.rng.uniform(-np.pi, np.pi)))

        return Decision(first_clear_draw(obs, draw, self.start_check), candidates=xyz[allowed][:10])

    def config(self) -> dict:
        return {"seed": self.seed, "elevation": self.elevation, "max_tilt": self.max_tilt,
                "max_normal_z": self.max_normal_z, "avoid_radius": self.avoid_radius, "start_check": self.start_check}
