"""The tasks' Gymnasium spaces: what reset()/step() return and what step() takes.

Observation: a Dict of the fused per-part cloud (P parts x N points x [xyz, normal]), the
operation point and the tool's own state and grasp pose (tasks/observation.py). Action: one
support u = (p_sp, R) as 12 numbers [p (3, m, world), R row-major (9)] (tasks/support.py), bounded
by the workspace box and [-1, 1] per rotation entry. Any such vector is executed as the support at
the observed base point nearest p and the rotation nearest R (SVD), so `action_space.sample()` is a
real attempt; a SupportAction object (what the benchmark's methods return) is executed as given,
and one outside SO(3) or off the base part is a recorded failed attempt, not an error.
"""
from __future__ import annotations

import numpy as np
from gymnasium import spaces

WORKSPACE = 2.0  # m: a support point farther than this from the table centre cannot be on a part


def observation_space(n_parts: int, n_points: int) -> spaces.Dict:
    pose = spaces.Box(-np.inf, np.inf, (7,), np.float64)
    return spaces.Dict({
        "points": spaces.Box(-np.inf, np.inf, (n_parts, n_points, 6), np.float32),
        "p_op": spaces.Box(-np.inf, np.inf, (3,), np.float64),  # a knocked part may be anywhere
        "tool_state": pose,
        "tool_grasp": pose,
    })


def action_space() -> spaces.Box:
    low = np.r_[np.full(3, -WORKSPACE), np.full(9, -1.0)]
    return spaces.Box(low, -low, (12,), np.float64)
