"""Farthest-point sampling: the one sampler behind observation clouds and the model's geometry.

Built on `fpsample` (compiled, bucket-based "QuickFPS" with a k-d tree; exact farthest-point
order, measured against a plain loop in tests/sim/test_point_sampling.py). Two properties the rest of
the code relies on:

- the output is a true farthest-point ORDER, so any prefix of it is the farthest-point sample of
  that size (the A3D backbone's sub-sampling and centroids are prefixes, models/inputs.py);
- a cloud with fewer points than asked for is returned whole in farthest-point order first, then
  that order repeated cyclically: repeats only after every point appeared once.

Determinism: the order is a function of the points and `start` only. With fpsample 0.3.3 the
bucket sampler maps `start` through its k-d tree's ordering, so the first point is a deterministic
function of (points, start) but not necessarily `points[start]`; clouds smaller than one bucket
(`2**KD_HEIGHT` points) use fpsample's plain sampler, which starts exactly at `start`.
"""
from __future__ import annotations

import fpsample
import numpy as np
import torch

KD_HEIGHT = 5  # bucket size 2**5; the library's advice for medium clouds (2k of ~10k points: 3.5 ms)


def farthest_point_order(xyz: np.ndarray, n: int, start: int = 0) -> np.ndarray:
    """Indices (n,) int64 into xyz (M, 3): a farthest-point order of min(n, M) points, repeated
    cyclically up to n when M < n."""
    xyz = np.ascontiguousarray(xyz, dtype=np.float32)
    m = xyz.shape[0]
    if m == 0:
        raise ValueError("cannot sample from an empty point set")
    if n < 1:
        raise ValueError(f"number of samples must be >= 1, got {n}")
    k = min(n, m)
    start = int(start) % m
    if k == 1:
        order = np.array([start], dtype=np.int64)
    elif m < 2 ** KD_HEIGHT:
        order = fpsample.fps_sampling(xyz, k, start_idx=start).astype(np.int64)
    else:
        order = fpsample.bucket_fps_kdline_sampling(xyz, k, h=KD_HEIGHT, start_idx=start).astype(np.int64)
    if k < n:
        order = order[np.arange(n) % k]
    return order


def farthest_point_sample(xyz: torch.Tensor, n: int) -> torch.Tensor:
    """Batched: (B, M, 3) -> (B, n) long indices, each row `farthest_point_order(row, n, start=0)`."""
    rows = xyz.detach().cpu().numpy()
    out = np.stack([farthest_point_order(r, n, 0) for r in rows]) if len(rows) else np.zeros((0, n), np.int64)
    return torch.as_tensor(out, device=xyz.device)
