"""`face`: the data sampler's designated region on the faces the operation loads: a uniform base
point on the loaded face, approached along its normal raised by a uniform elevation and tilted by
up to `max_tilt` deg about a random axis; the orientation completed as the protocol does.

The loaded face, from what the tool knows (operation_frame.tool_motion_axes, as the heuristic):
    push / pull: the points whose normal faces along the tool's horizontal motion axis
                 (n . f >= min_facing): the face the base is dragged toward, whatever the
                 furniture (a drawer's front or back, a sliding door's side wall);
    screw:       the top surface (n_z >= min_facing), which the press holds against the thread;
    pick-up:     the rim band (the top `rim_band` of the height), all around it: near-side and
                 far-side grasps alike.
Why it exists (docs/design.md, "The face sampler"): the heuristic puts every support at one spot
of the loaded face (high, on the line of force; far-side rim) and the random sampler lands there in
proportion to area, so the data said little about *where on the face* a support holds (push: 286 of
300 of A3D's first supports on the top face; pull: low on the right face) or which side of the rim
works. Geometry only, like the heuristic: never the hidden state.
Points within `avoid_radius` of an earlier failed support are skipped (the next try goes elsewhere).
"""
from __future__ import annotations

import numpy as np

from ..operation_frame import tool_motion_axes
from .base import Decision, SupportMethod, clear_of_failed, protocol_action
from .heuristic import tilt_up
from .random import perturb_direction
from .registry import register_method


def loaded_face(obs, min_facing: float, rim_band: float) -> np.ndarray:
    """(N,) bool: the base points on the face the operation loads (module docstring)."""
    pts = obs.base_points.astype(np.float64)
    xyz, nrm = pts[:, :3], pts[:, 3:6]
    if obs.task in ("push", "pull"):
        f = tool_motion_axes(obs.task, np.asarray(obs.tool_grasp)[None])[0]
        f[2] = 0.0
        f /= max(np.linalg.norm(f), 1e-9)
        return nrm @ f >= min_facing
    if obs.task == "screw":
        return nrm[:, 2] >= min_facing
    if obs.task == "pickup":
        z = xyz[:, 2]
        return z >= z.max() - rim_band * (z.max() - z.min())
    raise ValueError(f"no loaded face for task {obs.task!r}; valid: screw, push, pull, pickup")


@register_method("face")
class FaceSampler(SupportMethod):
    name = "face"
    arg_ranges = {"min_facing": (0.0, 1.0), "rim_band": (0.0, 1.0), "max_elevation": (0.0, 90.0),
                  "max_tilt": (0.0, 90.0), "avoid_radius": (0.0, None)}

    def __init__(self, seed: int = 0, min_facing: float = 0.7, rim_band: float = 0.1, max_elevation: float = 60.0,
                 max_tilt: float = 15.0, avoid_radius: float = 0.05):
        self.seed, self.min_facing, self.rim_band = seed, min_facing, rim_band
        self.max_elevation, self.max_tilt, self.avoid_radius = max_elevation, max_tilt, avoid_radius
        self.rng = np.random.default_rng([seed, 7])

    def reset(self, episode_seed: int) -> None:
        self.rng = np.random.default_rng([self.seed, episode_seed, 7])

    def act(self, obs, context, env=None) -> Decision:
        pts = obs.base_points.astype(np.float64)
        xyz, nrm = pts[:, :3], pts[:, 3:6]
        face = loaded_face(obs, self.min_facing, self.rim_band)
        allowed = face & clear_of_failed(xyz, context, self.avoid_radius)
        if not allowed.any():  # the whole face tried (or no such face seen): the face, then any point
            allowed = face if face.any() else np.ones(len(pts), bool)
        i = int(self.rng.choice(np.flatnonzero(allowed)))
        if obs.task in ("push", "pull"):  # a block on a side face: from straight on to steeply above
            base_dir = tilt_up(nrm[i:i + 1], float(self.rng.uniform(0.0, self.max_elevation)))[0]
        else:  # a press on the top, a grasp of the rim: from above
            base_dir = np.array([0.0, 0.0, 1.0])
        d = perturb_direction(base_dir, self.max_tilt, self.rng)
        return Decision(protocol_action(obs, xyz[i], d), candidates=xyz[allowed][:10])

    def config(self) -> dict:
        return {"seed": self.seed, "min_facing": self.min_facing, "rim_band": self.rim_band,
                "max_elevation": self.max_elevation, "max_tilt": self.max_tilt, "avoid_radius": self.avoid_radius}
