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
With `top_band` > 0 (push / pull only), the top surface's band behind the loaded face's edge joins
it: the top points (n_z >= min_facing) whose depth along the motion axis from the base's centroid
is at least 1 - top_band of the cloud's extent that way, approached as a block is (along the axis,
raised by the elevation). Why: A3D pull's operation-frame candidate chose the top just behind a
drawer's front edge, where supports rarely hold, and the 4.0.0 data barely tried that place and
direction, so a critic could not learn that it fails (docs/results.md, "A3D pull in the operation
frame, second training").
Why it exists (docs/design.md, "The face sampler in the data"): the heuristic puts every support
at one spot of the loaded face (high, on the line of force; far-side rim) and the random sampler
lands there in proportion to area, so the data said little about *where on the face* a support
holds (A3D's first supports gathered on the top face on push, low on the face on pull) or which
side of the rim works. Geometry only, like the heuristic: never the hidden state.
Points within `avoid_radius` of an earlier failed support are skipped (the next try goes elsewhere).
Of up to START_CANDIDATES draws the first whose start pose is clear is executed (the start-pose rule).
"""
from __future__ import annotations

import numpy as np

from ..operation_frame import tool_motion_axes
from .base import Decision, SupportMethod, clear_of_failed, protocol_action
from .heuristic import tilt_up
from .random import perturb_direction
from .registry import register_method
from .start_pose import first_clear_draw


def horizontal_motion_axis(obs) -> np.ndarray:
    """The tool's motion axis on the floor, unit (push / pull)."""
    f = tool_motion_axes(obs.task, np.asarray(obs.tool_grasp)[None])[0]
    f[2] = 0.0
    return f / max(np.linalg.norm(f), 1e-9)


def top_band_behind_edge(xyz: np.ndarray, nrm: np.ndarray, axis: np.ndarray | None, min_facing: float,
                         top_band: float) -> np.ndarray:
    """(N,) bool: the top points within `top_band` of the base's extent behind the loaded face's
    edge along the floor motion `axis` (push / pull; module docstring); all False when top_band is
    0 or there is no such axis."""
    if top_band <= 0.0 or axis is None:
        return np.zeros(len(xyz), bool)
    depth = (xyz - xyz.mean(0)) @ axis
    return (nrm[:, 2] >= min_facing) & (depth >= (1.0 - top_band) * max(depth.max(), 1e-9))


def loaded_face(task: str, xyz: np.ndarray, nrm: np.ndarray, axis: np.ndarray | None, min_facing: float,
                rim_band: float) -> np.ndarray:
    """(N,) bool: the base points on the face the operation loads (module docstring); `axis` is
    the tool's floor motion axis (push / pull)."""
    if task in ("push", "pull"):
        return nrm @ axis >= min_facing
    if task == "screw":
        return nrm[:, 2] >= min_facing
    if task == "pickup":
        z = xyz[:, 2]
        return z >= z.max() - rim_band * (z.max() - z.min())
    raise ValueError(f"no loaded face for task {task!r}; valid: screw, push, pull, pickup")


@register_method("face")
class FaceSampler(SupportMethod):
    role = "data sampler"
    name = "face"
    arg_ranges = {"min_facing": (0.0, 1.0), "rim_band": (0.0, 1.0), "max_elevation": (0.0, 90.0),
                  "max_tilt": (0.0, 90.0), "avoid_radius": (0.0, None), "top_band": (0.0, 1.0)}

    def __init__(self, seed: int = 0, min_facing: float = 0.7, rim_band: float = 0.1, max_elevation: float = 60.0,
                 max_tilt: float = 15.0, avoid_radius: float = 0.05, top_band: float = 0.0, start_check: bool = True):
        self.start_check = bool(start_check)
        self.seed, self.min_facing, self.rim_band = seed, min_facing, rim_band
        self.max_elevation, self.max_tilt, self.avoid_radius = max_elevation, max_tilt, avoid_radius
        self.top_band = float(top_band)
        self.rng = np.random.default_rng([seed, 7])

    def reset(self, episode_seed: int) -> None:
        self.rng = np.random.default_rng([self.seed, episode_seed, 7])

    def act(self, obs, context, env=None) -> Decision:
        pts = obs.base_points.astype(np.float64)
        xyz, nrm = pts[:, :3], pts[:, 3:6]
        axis = horizontal_motion_axis(obs) if obs.task in ("push", "pull") else None
        face = loaded_face(obs.task, xyz, nrm, axis, self.min_facing, self.rim_band)
        band = top_band_behind_edge(xyz, nrm, axis, self.min_facing, self.top_band)
        face = face | band
        allowed = face & clear_of_failed(xyz, context, self.avoid_radius)
        if not allowed.any():  # the whole face tried (or no such face seen): the face, then any point
            allowed = face if face.any() else np.ones(len(pts), bool)
        def draw():
            i = int(self.rng.choice(np.flatnonzero(allowed)))
            if axis is not None:  # push / pull, a block on a side face: from straight on to steeply above
                toward = axis[None] if band[i] else nrm[i:i + 1]  # the top band: as a block
                base_dir = tilt_up(toward, float(self.rng.uniform(0.0, self.max_elevation)))[0]
            else:  # a press on the top, a grasp of the rim: from above
                base_dir = np.array([0.0, 0.0, 1.0])
            return protocol_action(obs, xyz[i], perturb_direction(base_dir, self.max_tilt, self.rng))

        return Decision(first_clear_draw(obs, draw, self.start_check), candidates=xyz[allowed][:10])

    def config(self) -> dict:
        out = {"seed": self.seed, "min_facing": self.min_facing, "rim_band": self.rim_band,
               "max_elevation": self.max_elevation, "max_tilt": self.max_tilt, "avoid_radius": self.avoid_radius,
               "start_check": self.start_check}
        if self.top_band:  # the configs before it stay as they were
            out["top_band"] = self.top_band
        return out
