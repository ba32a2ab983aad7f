"""A support method from outside a3d-bench: block the base on its face across from the tool.

It reads what every method may read (the observation: the base's cloud with normals, p_op and the
tool's grasp pose) and nothing hidden. Rule: among the base points whose normal faces away from
p_op (the far side of the base, seen from where the tool works), take the one highest up and
approach it along its normal raised 45 deg. Points within 5 cm of an earlier failed support are
skipped, so each retry goes elsewhere.
"""
from __future__ import annotations

import numpy as np

from a3d_bench.methods import Decision, SupportMethod
from a3d_bench.methods.base import protocol_action


class FarFaceSupport(SupportMethod):
    name = "far-face"
    arg_ranges = {"elevation": (0.0, 90.0), "avoid_radius": (0.0, None)}  # checked before a run

    def __init__(self, seed: int = 0, elevation: float = 45.0, avoid_radius: float = 0.05):
        self.seed, self.elevation, self.avoid_radius = seed, elevation, avoid_radius

    def act(self, obs, context, env=None) -> Decision:
        pts = obs.base_points.astype(np.float64)
        xyz, nrm = pts[:, :3], pts[:, 3:6]
        away = xyz - obs.p_op
        away[:, 2] = 0.0
        away /= np.maximum(np.linalg.norm(away, axis=1, keepdims=True), 1e-9)
        score = np.where((nrm * away).sum(1) > 0.5, xyz[:, 2], -np.inf)  # far faces; higher is better
        for c in context:
            if c.action is not None:
                score[np.linalg.norm(xyz - c.action.point, axis=1) < self.avoid_radius] = -np.inf
        if not np.isfinite(score).any():
            score = xyz[:, 2].copy()  # no far face seen: the highest point
        i = int(np.argmax(score))
        h = nrm[i].copy()
        h[2] = 0.0
        e = np.radians(self.elevation)
        d = np.cos(e) * h / max(np.linalg.norm(h), 1e-9) + np.sin(e) * np.array([0.0, 0.0, 1.0])
        return Decision(protocol_action(obs, xyz[i], d))

    def config(self) -> dict:
        return {"elevation": self.elevation, "avoid_radius": self.avoid_radius}
