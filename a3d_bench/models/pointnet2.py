"""PointNet++ segmentation backbone (single-scale grouping) in pure PyTorch, channels-last.

Two halves with one job each:
- geometry (`compute_geometry`): farthest-point sampling (point_sampling.py, the observation's
  sampler too), ball query and 3-NN
  interpolation weights. They depend only on the input xyz, so they are computed once per
  sample (in data preparation, or once per decision at inference) and never in a training step.
- network (`PointNet2Seg`): set-abstraction and feature-propagation layers as `nn.Linear`
  over the last axis (channels-last); grouping is a single flat `index_select` per level.

Shapes: B batch, N input points, S_l centroids at level l, k neighbours, C channels.
"""
from __future__ import annotations

from dataclasses import dataclass

import torch
from torch import nn

from ..point_sampling import farthest_point_sample


@dataclass(frozen=True)
class SALevel:
    npoint: int
    radius: float
    nsample: int
    mlp: tuple[int, ...]


# The authors' layer table (reference-facts.md); npoint is scaled to the input size (level_npoints).
PAPER_SA = (SALevel(1024, 0.1, 32, (32, 32, 64)), SALevel(256, 0.2, 32, (64, 64, 128)),
            SALevel(64, 0.4, 32, (128, 128, 256)), SALevel(16, 0.8, 32, (256, 256, 512)))
PAPER_FP = ((256, 256), (256, 256), (256, 128), (128, 128, 128))


def ball_query(xyz: torch.Tensor, centers: torch.Tensor, radius: float, k: int) -> torch.Tensor:
    """(B, N, 3), (B, S, 3) -> (B, S, k): the k lowest-index points within `radius` of each
    centre, padded with the first one found (each centre is itself a point, so one exists)."""
    n = xyz.shape[1]
    d2 = torch.cdist(centers, xyz).square_()
    cand = torch.arange(n, device=xyz.device).expand_as(d2).masked_fill(d2 > radius * radius, n)
    kk = min(k, n)
    idx = cand.topk(kk, dim=-1, largest=False, sorted=True).values
    if kk < k:
        idx = torch.cat([idx, idx[..., :1].expand(*idx.shape[:-1], k - kk)], -1)
    return torch.where(idx == n, idx[..., :1], idx)


def three_nn(xyz: torch.Tensor, known: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
    """Interpolation from `known` (B, S, 3) onto `xyz` (B, N, 3): indices (B, N, 3) and
    inverse-distance weights summing to 1."""
    d = torch.cdist(xyz, known)
    k = min(3, known.shape[1])
    dist, idx = d.topk(k, dim=-1, largest=False)
    w = 1.0 / (dist + 1e-8)
    return idx, w / w.sum(-1, keepdim=True)


def gather(x: torch.Tensor, idx: torch.Tensor) -> torch.Tensor:
    """x (B, N, C), idx (B, ...) -> (B, ..., C) with one flat index_select."""
    b, n, c = x.shape
    flat = (idx.long() + torch.arange(b, device=x.device).view(b, *([1] * (idx.dim() - 1))) * n).reshape(-1)
    return x.reshape(b * n, c).index_select(0, flat).view(*idx.shape, c)


PAPER_INPUT_POINTS = 4096  # the authors' input: 2 parts x 2048 points


def level_npoints(sa: tuple[SALevel, ...], n_input: int) -> list[int]:
    """Centroid counts per level: the table's, scaled by n_input / 4096 so that each level keeps the
    authors' centroids per input point (identical at their 4096 points), at most the previous level."""
    out, prev = [], n_input
    for lvl in sa:
        s = max(1, min(prev, int(round(lvl.npoint * n_input / PAPER_INPUT_POINTS))))
        out.append(s)
        prev = s
    return out


def split_sizes(total: int, parts: tuple[int, ...]) -> list[int]:
    """Share `total` among parts in proportion to their sizes (largest remainder; each >= 1 if possible)."""
    n = sum(parts)
    raw = [total * p / n for p in parts]
    out = [max(1 if total >= len(parts) else 0, int(r)) for r in raw]
    while sum(out) > total:
        out[out.index(max(out))] -= 1
    order = sorted(range(len(parts)), key=lambda i: raw[i] - int(raw[i]), reverse=True)
    k = 0
    while sum(out) < total:
        out[order[k % len(parts)]] += 1
        k += 1
    return out


@torch.no_grad()
def compute_geometry(xyz: torch.Tensor, sa: tuple[SALevel, ...],
                     part_sizes: tuple[int, ...] | None = None) -> dict[str, torch.Tensor]:
    """Everything the backbone needs that depends only on xyz (B, N, 3).

    Returns, for level l = 1..L: `fps{l}` (B, S_l) centroid indices into level l-1,
    `group{l}` (B, S_l, k) neighbour indices into level l-1, and for feature propagation
    `interp{l}` / `weight{l}` (B, S_{l-1}, 3) from level l onto level l-1. Index tensors are
    int32 to halve the memory of a cached dataset.

    `part_sizes`: the input is the concatenation of parts whose points are each in
    farthest-point order (a prefix of a part is its farthest-point sample, as observations
    are). Then the centroids of every level are per-part prefixes, shared in proportion to the
    part sizes, and no farthest-point loop runs at all. Without it, batched FPS over all points.
    """
    geo = {}
    cur = xyz
    sizes = list(part_sizes) if part_sizes is not None else None
    if sizes is not None and sum(sizes) != xyz.shape[1]:
        raise ValueError(f"part_sizes {part_sizes} do not add up to the {xyz.shape[1]} input points")
    for l, (lvl, s) in enumerate(zip(sa, level_npoints(sa, xyz.shape[1])), start=1):
        if sizes is None:
            fps = farthest_point_sample(cur, s)
        else:
            new = split_sizes(s, tuple(sizes))
            starts = [sum(sizes[:i]) for i in range(len(sizes))]
            fps = torch.cat([st + torch.arange(k, device=xyz.device) for st, k in zip(starts, new)]).expand(xyz.shape[0], -1)
            sizes = new
        centers = gather(cur, fps)
        geo[f"fps{l}"] = fps.int()
        geo[f"group{l}"] = ball_query(cur, centers, lvl.radius, lvl.nsample).int()
        idx, w = three_nn(cur, centers)
        geo[f"interp{l}"], geo[f"weight{l}"] = idx.int(), w.float()
        cur = centers
    return geo


class SharedMLP(nn.Sequential):
    """Linear -> BatchNorm -> ReLU over the last axis of any-rank input (channels-last)."""

    def __init__(self, channels: list[int]):
        layers = []
        for a, b in zip(channels[:-1], channels[1:]):
            layers += [nn.Linear(a, b, bias=False), _LastAxisBatchNorm(b), nn.ReLU()]
        super().__init__(*layers)


class _LastAxisBatchNorm(nn.BatchNorm1d):
    def forward(self, x: torch.Tensor) -> torch.Tensor:
        shape = x.shape
        return super().forward(x.reshape(-1, shape[-1])).view(shape)


class PointNet2Seg(nn.Module):
    """Per-point features (B, N, out_dim) from points (B, N, 3 + in_features) and their geometry."""

    def __init__(self, in_features: int, sa: tuple[SALevel, ...] = PAPER_SA,
                 fp: tuple[tuple[int, ...], ...] = PAPER_FP, out_dim: int = 128):
        super().__init__()
        if len(fp) != len(sa):
            raise ValueError(f"need one feature-propagation layer per set-abstraction level: {len(sa)} SA, {len(fp)} FP")
        if fp[-1][-1] != out_dim:
            raise ValueError(f"the last FP layer must end at out_dim={out_dim}, got {fp[-1]}")
        self.sa_levels = sa
        self.sa = nn.ModuleList()
        c = in_features
        skip = [c]
        for lvl in sa:
            self.sa.append(SharedMLP([c + 3, *lvl.mlp]))
            c = lvl.mlp[-1]
            skip.append(c)
        self.fp = nn.ModuleList()
        for j, mlp in enumerate(fp):  # j = 0 propagates the coarsest level onto the one above it
            fine = skip[len(sa) - 1 - j]
            self.fp.append(SharedMLP([c + fine, *mlp]))
            c = mlp[-1]
        self.out_dim = out_dim

    def forward(self, points: torch.Tensor, geo: dict[str, torch.Tensor]) -> torch.Tensor:
        xyz, feats = points[..., :3], points[..., 3:]
        xyzs, featss = [xyz], [feats]
        for l, mlp in enumerate(self.sa, start=1):
            centers = gather(xyz, geo[f"fps{l}"])
            grouped = gather(torch.cat([xyz, feats], -1), geo[f"group{l}"])  # (B, S, k, 3 + C)
            rel = grouped[..., :3] - centers.unsqueeze(2)
            feats = mlp(torch.cat([rel, grouped[..., 3:]], -1)).amax(dim=2)
            xyz = centers
            xyzs.append(xyz)
            featss.append(feats)
        for j, mlp in enumerate(self.fp):
            l = len(self.sa) - j  # propagate level l onto level l-1
            w = geo[f"weight{l}"].unsqueeze(-1)
            up = (gather(feats, geo[f"interp{l}"]) * w).sum(2)
            feats = mlp(torch.cat([up, featss[l - 1]], -1))
        return feats


@torch.no_grad()
def fuse_batchnorm(module: nn.Module) -> nn.Module:
    """In place: every SharedMLP's Linear -> BatchNorm (eval statistics) pair becomes one Linear
    with a bias, for inference (about a third of the backbone's time is the normalisation)."""
    for mlp in [m for m in module.modules() if isinstance(m, SharedMLP)]:
        layers = list(mlp)
        fused = []
        i = 0
        while i < len(layers):
            lin = layers[i]
            if isinstance(lin, nn.Linear) and i + 1 < len(layers) and isinstance(layers[i + 1], _LastAxisBatchNorm):
                bn = layers[i + 1]
                scale = bn.weight / torch.sqrt(bn.running_var + bn.eps)
                new = nn.Linear(lin.in_features, lin.out_features, bias=True)
                new.weight.copy_(lin.weight * scale[:, None])
                bias = lin.bias if lin.bias is not None else torch.zeros_like(bn.running_mean)
                new.bias.copy_((bias - bn.running_mean) * scale + bn.bias)
                fused.append(new)
                i += 2
            else:
                fused.append(lin)
                i += 1
        for name in list(mlp._modules):
            del mlp._modules[name]
        for j, m in enumerate(fused):
            mlp.add_module(str(j), m)
    return module
