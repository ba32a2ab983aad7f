"""A3D speed on this CPU, against a naive PointNet++ reference measured in the same run.

1. Backbone forward + backward per batch of 64 (the training step's dominant cost):
   ours  = channels-last nn.Linear layers, grouping indices precomputed once per sample;
   naive = the common reference layout: 1x1 nn.Conv2d over (B, C, S, k) and farthest-point
           sampling + ball query recomputed inside every forward pass.
   Both have the same layer table and parameter count.
2. One support decision (the paper's K = 50 points x M = 50 proposals = 2,500 candidates):
   input preparation (sub-sampling, nearest indices, geometry) + the three networks, with
   batch-norm folded into the linear layers as the `a3d` method does at inference.
Target: one decision <= 50 ms on 2 cores. Compare ratios, not absolute times (noisy machines).

    .venv/bin/python benchmarks/a3d.py [--batch 64] [--points 1024] [--repeats 5]
"""
from __future__ import annotations

import argparse
import time

import numpy as np
import torch
from torch import nn

from a3d_bench.models.config import A3DConfig
from a3d_bench.models.inputs import IN_FEATURES, build_inputs
from a3d_bench.models.networks import A3DModel
from a3d_bench.models.pointnet2 import PointNet2Seg, ball_query, farthest_point_sample, fuse_batchnorm, gather, \
    level_npoints, three_nn


class NaiveSA(nn.Module):
    def __init__(self, c_in, mlp, npoint, radius, k):
        super().__init__()
        layers, c = [], c_in + 3
        for m in mlp:
            layers += [nn.Conv2d(c, m, 1, bias=False), nn.BatchNorm2d(m), nn.ReLU(inplace=True)]
            c = m
        self.mlp = nn.Sequential(*layers)
        self.npoint, self.radius, self.k = npoint, radius, k

    def forward(self, xyz, feats):  # xyz (B, N, 3), feats (B, N, C)
        fps = farthest_point_sample(xyz, self.npoint)
        centers = gather(xyz, fps)
        idx = ball_query(xyz, centers, self.radius, self.k)
        g = gather(torch.cat([xyz, feats], -1), idx)
        g = torch.cat([g[..., :3] - centers.unsqueeze(2), g[..., 3:]], -1).permute(0, 3, 1, 2)  # (B, C, S, k)
        return centers, self.mlp(g).amax(-1).transpose(1, 2)


class NaiveFP(nn.Module):
    def __init__(self, c_in, mlp):
        super().__init__()
        layers, c = [], c_in
        for m in mlp:
            layers += [nn.Conv1d(c, m, 1, bias=False), nn.BatchNorm1d(m), nn.ReLU(inplace=True)]
            c = m
        self.mlp = nn.Sequential(*layers)

    def forward(self, xyz, known, known_feats, skip):
        idx, w = three_nn(xyz, known)
        up = (gather(known_feats, idx) * w.unsqueeze(-1)).sum(2)
        return self.mlp(torch.cat([up, skip], -1).transpose(1, 2)).transpose(1, 2)


class NaivePointNet2(nn.Module):
    def __init__(self, cfg: A3DConfig):
        super().__init__()
        npoints = level_npoints(cfg.sa, cfg.n_points)
        c, skip = IN_FEATURES, [IN_FEATURES]
        self.sa = nn.ModuleList()
        for lvl, s in zip(cfg.sa, npoints):
            self.sa.append(NaiveSA(c, lvl.mlp, s, lvl.radius, lvl.nsample))
            c = lvl.mlp[-1]
            skip.append(c)
        self.fp = nn.ModuleList()
        for j, mlp in enumerate(cfg.fp):
            self.fp.append(NaiveFP(c + skip[len(cfg.sa) - 1 - j], mlp))
            c = mlp[-1]

    def forward(self, points):
        xyz, feats = points[..., :3].contiguous(), points[..., 3:]
        xyzs, featss = [xyz], [feats]
        for sa in self.sa:
            xyz, feats = sa(xyz, feats)
            xyzs.append(xyz)
            featss.append(feats)
        for j, fp in enumerate(self.fp):
            lvl = len(self.sa) - j
            feats = fp(xyzs[lvl - 1], xyzs[lvl], feats, featss[lvl - 1])
        return feats


def best_of(fn, repeats: int) -> float:
    fn()  # warm-up
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return float(np.min(times))


def fake_observation_batch(b: int, n_per_part: int, seed: int = 0) -> np.ndarray:
    rng = np.random.default_rng(seed)
    pts = np.zeros((b, 2, n_per_part, 6), np.float32)
    pts[..., :3] = rng.uniform(-0.3, 0.3, (b, 2, n_per_part, 3))
    pts[..., 5] = 1.0
    return pts


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--batch", type=int, default=64)
    ap.add_argument("--points", type=int, default=512, help="model input points")
    ap.add_argument("--repeats", type=int, default=5)
    args = ap.parse_args()
    torch.manual_seed(0)
    cfg = A3DConfig(n_points=args.points)
    print(f"torch {torch.__version__}, {torch.get_num_threads()} threads; batch {args.batch}, {args.points} points")

    raw = fake_observation_batch(args.batch, 2048)
    x = build_inputs(raw, np.full(args.batch, 2), raw[:, 1, 0, :3], cfg, fps_ordered=False)
    ours, naive = PointNet2Seg(IN_FEATURES, cfg.sa, cfg.fp, cfg.feature_dim), NaivePointNet2(cfg)
    n_ours, n_naive = (sum(p.numel() for p in m.parameters()) for m in (ours, naive))

    def step_ours():
        ours(x["points"], x).square().mean().backward()

    def step_naive():
        naive(x["points"]).square().mean().backward()

    t_ours, t_naive = best_of(step_ours, args.repeats), best_of(step_naive, args.repeats)
    t_geo = best_of(lambda: build_inputs(raw, np.full(args.batch, 2), raw[:, 1, 0, :3], cfg, fps_ordered=False), 1)
    print("\nbackbone forward+backward per batch")
    print(f"  ours  (channels-last, precomputed grouping): {t_ours * 1e3:8.1f} ms   params {n_ours}")
    print(f"  naive (1x1 conv, grouping every step)      : {t_naive * 1e3:8.1f} ms   params {n_naive}")
    print(f"  speed-up naive / ours                      : {t_naive / t_ours:8.2f} x")
    print(f"  (one-off per batch, done once per sample at data preparation: {t_geo * 1e3:.1f} ms with FPS)")

    model = fuse_batchnorm(A3DModel(cfg).eval())
    one = fake_observation_batch(1, 2048, seed=1)
    g = torch.Generator().manual_seed(0)
    t_prep = best_of(lambda: build_inputs(one, np.array([2]), one[:, 1, 0, :3], cfg), args.repeats)
    x1 = build_inputs(one, np.array([2]), one[:, 1, 0, :3], cfg)
    t_dec = best_of(lambda: model.decide(x1, generator=g), args.repeats)
    n_cand = model.decide(x1, generator=g)["candidate_score"].shape[1]
    print(f"\none decision ({n_cand} candidates)")
    print(f"  input preparation: {t_prep * 1e3:6.1f} ms")
    print(f"  three networks   : {t_dec * 1e3:6.1f} ms")
    total = t_prep + t_dec
    print(f"  total            : {total * 1e3:6.1f} ms   target <= 50 ms: {'met' if total <= 0.05 else 'NOT met'}")


if __name__ == "__main__":
    main()
