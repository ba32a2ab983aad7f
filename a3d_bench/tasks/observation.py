"""Fusing the four cameras into one world-frame, per-part, farthest-point-ordered point cloud."""
from __future__ import annotations

import numpy as np

from ..point_sampling import farthest_point_order


OBSERVATION_KEYS = ("points", "p_op", "tool_state", "tool_grasp")


class Observation(dict):
    """What a method sees before an attempt (all world frame, metres): a dict of arrays, so it
    is an element of the env's Gymnasium `observation_space`, with attribute access.

    points: (P, N, 6) float32 xyz + unit normal per part, part 0 = base, part 1 = operated (if any);
    p_op: (3,) operation point; tool_state: (7,) pose of what the tool holds [xyz, wxyz];
    tool_grasp: (7,) the tool hand's grasp pose (TCP [xyz, wxyz]; its z axis is the approach):
    what a real robot knows about its own tool. Not in it (benchmark v0.3): the direction of the
    operation and every hidden parameter (env.privileged() has them, for the oracle and labels).
    Attributes outside the space: part_names (catalog ids in the order of `points`), task (the
    category), tool_arm ((L, 3) the tool arm's joint chain, for visualisation; not in datasets).
    """

    def __init__(self, points, p_op, tool_state, tool_grasp, part_names: tuple[str, ...] = (), task: str = "",
                 tool_arm: np.ndarray | None = None):
        super().__init__(points=np.asarray(points, dtype=np.float32), p_op=np.asarray(p_op, dtype=np.float64),
                         tool_state=np.asarray(tool_state, dtype=np.float64),
                         tool_grasp=np.asarray(tool_grasp, dtype=np.float64))
        self.part_names = tuple(part_names)
        self.task = task
        self.tool_arm = tool_arm

    points = property(lambda self: self["points"])
    p_op = property(lambda self: self["p_op"])
    tool_state = property(lambda self: self["tool_state"])
    tool_grasp = property(lambda self: self["tool_grasp"])

    @property
    def base_points(self) -> np.ndarray:
        return self["points"][0]


class PartNotVisible(RuntimeError):
    """A part has no pixel in any camera (e.g. it was knocked off the table): no observation exists."""


def fuse_camera_points(frames: list[dict], seg_ids: list[int], n_per_part: int, seed: int) -> np.ndarray:
    """frames: per camera {position (H,W,3) camera-GL frame, normal (H,W,3), segmentation (H,W), cam2world (4,4)}
    as numpy arrays. Returns (len(seg_ids), n_per_part, 6) float32, each part in farthest-point order
    (point_sampling.py) from a start drawn from `seed`."""
    xyz_all, nrm_all, seg_all = [], [], []
    for f in frames:
        pos = np.asarray(f["position"], dtype=np.float32).reshape(-1, 3)
        seg = np.asarray(f["segmentation"]).reshape(-1)
        # valid depth (the GL camera looks down -z) on the wanted parts only (the table fills most pixels)
        keep = np.flatnonzero((pos[:, 2] < 0) & np.isin(seg, seg_ids))
        T = np.asarray(f["cam2world"], dtype=np.float32)
        xyz_all.append(pos[keep] @ T[:3, :3].T + T[:3, 3])
        nrm_all.append(np.asarray(f["normal"], dtype=np.float32).reshape(-1, 3)[keep] @ T[:3, :3].T)
        seg_all.append(seg[keep])
    xyz, nrm, seg = (np.concatenate(x) for x in (xyz_all, nrm_all, seg_all))
    rng = np.random.default_rng(seed)
    out = np.empty((len(seg_ids), n_per_part, 6), dtype=np.float32)
    for k, sid in enumerate(seg_ids):
        sel = np.flatnonzero(seg == sid)
        if sel.size == 0:
            raise PartNotVisible(f"part with segmentation id {sid} is not visible to any camera")
        idx = sel[farthest_point_order(xyz[sel], n_per_part, int(rng.integers(sel.size)))]
        out[k, :, :3] = xyz[idx]
        nr = nrm[idx]
        out[k, :, 3:] = nr / np.maximum(np.linalg.norm(nr, axis=-1, keepdims=True), 1e-8)
    return out
