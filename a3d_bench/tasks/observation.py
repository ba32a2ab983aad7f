"""Fusing the four cameras into one world-frame, per-part, farthest-point-sampled point cloud."""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import torch


@dataclass(frozen=True)
class Observation:
    """What a method sees before an attempt (all world frame, metres).

    points: (P, N, 6) xyz + unit normal per part, part 0 = base, part 1 = operated (if any);
    p_op: (3,) operation point; tool_state: (7,) tool (operated part) pose [xyz, wxyz quaternion];
    op_direction: (3,) unit vector of the tool's motion at p_op (rail: travel direction; lift: up;
    screw: the angular velocity's direction, i.e. -axis when tightening clockwise about +axis);
    part_names: the catalog part ids in the order of `points`; task: the task category;
    tool_arm: (L, 3) the tool arm's joint chain (link origins from its base to the TCP), for
    visualisation; not stored in datasets (docs/dataset.md), so learned methods do not see it.
    """

    points: np.ndarray
    p_op: np.ndarray
    tool_state: np.ndarray
    op_direction: np.ndarray
    part_names: tuple[str, ...]
    task: str
    tool_arm: np.ndarray | None = None

    @property
    def base_points(self) -> np.ndarray:
        return self.points[0]


def farthest_point_sample(xyz: torch.Tensor, n: int, generator: torch.Generator | None = None) -> torch.Tensor:
    """Indices (n,) of a farthest-point sample of xyz (M, 3); repeats points when M < n."""
    m = xyz.shape[0]
    if m == 0:
        raise ValueError("cannot sample from an empty point set")
    if m <= n:
        extra = torch.randint(0, m, (n - m,), generator=generator) if n > m else torch.empty(0, dtype=torch.long)
        return torch.cat([torch.arange(m), extra])
    idx = torch.empty(n, dtype=torch.long)
    dist = torch.full((m,), float("inf"))
    cur = int(torch.randint(0, m, (1,), generator=generator))
    for i in range(n):  # n sequential steps, each a vectorised distance update over all points
        idx[i] = cur
        dist = torch.minimum(dist, ((xyz - xyz[cur]) ** 2).sum(-1))
        cur = int(torch.argmax(dist))
    return idx


class PartNotVisible(RuntimeError):
    """A part has no pixel in any camera (e.g. it was knocked off the table): no observation exists."""


def fuse_camera_points(frames: list[dict], seg_ids: list[int], n_per_part: int, seed: int) -> np.ndarray:
    """frames: per camera {position (H,W,3) camera-GL frame, normal (H,W,3), segmentation (H,W), cam2world (4,4)}.
    Returns (len(seg_ids), n_per_part, 6)."""
    xyz_all, nrm_all, seg_all = [], [], []
    for f in frames:
        pos = f["position"].reshape(-1, 3)
        nrm = f["normal"].reshape(-1, 3)
        seg = f["segmentation"].reshape(-1)
        keep = pos[:, 2] < 0  # valid depth (GL camera looks down -z)
        T = f["cam2world"]
        xyz_all.append(pos[keep] @ T[:3, :3].T + T[:3, 3])
        nrm_all.append(nrm[keep] @ T[:3, :3].T)
        seg_all.append(seg[keep])
    xyz, nrm, seg = (torch.cat(x) for x in (xyz_all, nrm_all, seg_all))
    nrm = nrm / nrm.norm(dim=-1, keepdim=True).clamp_min(1e-8)
    gen = torch.Generator().manual_seed(seed)
    out = []
    for sid in seg_ids:
        sel = seg == sid
        if not bool(sel.any()):
            raise PartNotVisible(f"part with segmentation id {sid} is not visible to any camera")
        pts, nr = xyz[sel], nrm[sel]
        idx = farthest_point_sample(pts, n_per_part, gen)
        out.append(torch.cat([pts[idx], nr[idx]], dim=-1))
    return torch.stack(out).numpy().astype(np.float32)
