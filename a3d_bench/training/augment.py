"""Yaw augmentation of prepared A3D inputs: the whole scene turned about gravity (z) through the
base's centroid, a fresh angle per row and training step.

Why (docs/design.md, "Yaw augmentation"): a turn about gravity changes no physics, but the
model's state is the cloud and p_op only (the paper's S_t), not the tool's axis. The push and pull
training furniture (drawers, yaw within +-30 deg) always slide along the world's x, the unseen
cabinets and wardrobes along y; a model trained without turns ties the support side to x and fails
on those types where the rule-based heuristic, which reads the tool's axis, holds (the figures are
in docs/design.md). With turns the side must be read from the geometry (where the moving part sits).

What turns: the cloud's xyz and normals, the support direction, the context directions and the
context's world-frame motion features (translation and rotation vector, re-clipped). What does not
need to: every index (op_idx, sp_idx, ctx_idx) and the backbone geometry (centroid, neighbour and
interpolation indices, interpolation weights), which depend on distances only, and the raw start-
frame m (`displacement="raw_m"`), which turns with the base.
"""
from __future__ import annotations

import math

import torch

from ..models.config import A3DConfig


def yaw_matrices(angles: torch.Tensor) -> torch.Tensor:
    """(B,) angles in rad -> (B, 3, 3) rotations about z."""
    c, s = torch.cos(angles), torch.sin(angles)
    z, o = torch.zeros_like(c), torch.ones_like(c)
    return torch.stack([c, -s, z, s, c, z, z, z, o], -1).reshape(-1, 3, 3)


def random_yaw(batch: int, max_deg: float, generator: torch.Generator | None = None) -> torch.Tensor:
    """(batch,) angles uniform in [-max_deg, max_deg] deg, in rad."""
    u = torch.rand(batch, generator=generator)
    return (2 * u - 1) * math.radians(max_deg)


def _turn(v: torch.Tensor, r: torch.Tensor) -> torch.Tensor:
    """v (B, ..., 3), r (B, 3, 3) -> r @ v per row."""
    shape = v.shape
    flat = v.reshape(shape[0], -1, 3)
    return torch.einsum("bij,bnj->bni", r, flat).reshape(shape)


def turn_inputs(x: dict[str, torch.Tensor], angles: torch.Tensor, cfg: A3DConfig) -> dict[str, torch.Tensor]:
    """A copy of the prepared batch `x` with row b turned by angles[b] about z (the cloud is centred
    on the base centroid, so the turn is about it)."""
    r = yaw_matrices(angles.to(torch.float32))
    out = dict(x)
    pts = x["points"].clone()
    pts[..., :3] = _turn(pts[..., :3], r)
    pts[..., 3:6] = _turn(pts[..., 3:6], r)
    out["points"] = pts
    for k in ("direction", "ctx_direction", "p_op"):
        if k in x:
            out[k] = _turn(x[k], r)
    if cfg.displacement == "motion" and x["ctx_m"].shape[-1] == 6:
        m = x["ctx_m"]
        turned = torch.cat([_turn(m[..., :3].contiguous(), r), _turn(m[..., 3:].contiguous(), r)], -1)
        out["ctx_m"] = turned.clamp(-cfg.displacement_clip, cfg.displacement_clip)
    return out


def augment_batch(x: dict[str, torch.Tensor], max_deg: float, generator: torch.Generator,
                  cfg: A3DConfig) -> dict[str, torch.Tensor]:
    """A training batch turned by fresh angles in [-max_deg, max_deg] (drawn from `generator`, so a
    resumed run draws the same), or `x` itself when max_deg is 0."""
    if not max_deg:
        return x
    return turn_inputs(x, random_yaw(x["points"].shape[0], max_deg, generator), cfg)
