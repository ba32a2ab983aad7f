"""The three A3D networks: action scoring (critic), action proposal (cVAE actor) and the
point-level affordance, each with its own PointNet++ backbone, encoders and interaction-context
extractor (as the authors: no sharing between the three).

Conditioning shared by all three (paper, "Method"):
  F = PointNet++(cloud) per point; f_op = F[op]; e_op = E_point(cloud[op]);
  context entry i: f_i = MLP([F[sp_i], E_point(cloud[sp_i]), E_dir(d_i), E_disp(m_i)]),
  w_i = sigmoid(MLP(f_i)), f_I = sum_i w_i f_i / sum_i w_i over the real entries (mask);
  an episode without context uses a learned `empty` vector instead.
With `motion_field_dim` > 0 (our addition, docs/design.md "The motion field"), every query point's
condition also holds what each earlier attempt's motion did at that point (MotionField), so that
"block where the base moved toward the gripper" is a function of the point and the direction alone.
"""
from __future__ import annotations

from dataclasses import dataclass

import math

import torch
import torch.nn.functional as Fn
from torch import nn

from .. import torch_device as draws
from .config import DISPLACEMENTS, A3DConfig
from .inputs import IN_FEATURES
from .pointnet2 import PointNet2Seg, gather


def mlp(dims: list[int], out_act: bool = False) -> nn.Sequential:
    layers = []
    for i, (a, b) in enumerate(zip(dims[:-1], dims[1:])):
        layers.append(nn.Linear(a, b))
        if i < len(dims) - 2 or out_act:
            layers.append(nn.ReLU(inplace=True))
    return nn.Sequential(*layers)


class ContextExtractor(nn.Module):
    """Interaction context (B, H, ...) + mask (B, H) -> f_I (B, context_dim), attention weights (B, H)."""

    def __init__(self, cfg: A3DConfig):
        super().__init__()
        d_in = cfg.feature_dim + cfg.point_dim + cfg.direction_dim + cfg.displacement_dim
        self.entry = mlp([d_in, cfg.hidden_dim, cfg.context_dim], out_act=True)
        self.attention = mlp([cfg.context_dim, cfg.hidden_dim // 2, 1])
        self.empty = nn.Parameter(torch.zeros(cfg.context_dim))

    def aggregate(self, f: torch.Tensor, mask: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
        """f (B, H, C) entry features -> the masked attention-weighted mean, or `empty` where H has no real entry."""
        w = torch.sigmoid(self.attention(f)).squeeze(-1) * mask.float()
        pooled = weighted_mean(f.unsqueeze(1), w)[:, 0]
        has = mask.any(-1, keepdim=True)
        return torch.where(has, pooled, self.empty.expand_as(pooled)), w

    def forward(self, entry_inputs: torch.Tensor, mask: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
        if entry_inputs.shape[1] == 0:
            b = entry_inputs.shape[0]
            return self.empty.expand(b, -1), entry_inputs.new_zeros(b, 0)
        return self.aggregate(self.entry(entry_inputs), mask)


def point_motion(xyz: torch.Tensor, ctx_m: torch.Tensor, cfg: A3DConfig) -> torch.Tensor:
    """xyz (B, Q, 3) centred on the base centroid, ctx_m (B, H, 6) normalised motion features ->
    (B, Q, H, 3): each point's displacement t + w x p under each entry's rigid motion, in units of
    the translation threshold, clipped to +-displacement_clip."""
    q, h = xyz.shape[1], ctx_m.shape[1]
    t = (ctx_m[..., :3] * cfg.translation_scale).unsqueeze(1)  # (B, 1, H, 3) m
    w = (ctx_m[..., 3:] * math.radians(cfg.rotation_scale)).unsqueeze(1).expand(-1, q, -1, -1)  # rad
    v = t + torch.cross(w, xyz.unsqueeze(2).expand(-1, -1, h, -1), dim=-1)
    return (v / cfg.translation_scale).clamp(-cfg.displacement_clip, cfg.displacement_clip)


class MotionField(nn.Module):
    """Query points (B, Q, 6: xyz centred on the base centroid + normal) + context motions (B, H, 6
    normalised features) + entry weights (B, H, 0 where masked) -> (B, Q, motion_field_dim): the
    weighted mean over entries of E_field([v_i(p), n . v_i(p)]), v_i(p) = point_motion (the
    displacement of p under entry i's rigid motion taken about the centroid, not the base's origin
    that the stored motion refers to: the sign of d . v agrees with the exact one on nearly every
    row, measured by probes/probe_motion_frame.py). n . v, whether
    the point moved out of its surface (toward where a gripper can come from), is given, not left
    to be learned as a product. Zeros where no entry is real. Also returns the weighted mean displacement itself (B, Q, 3), which the critic uses."""

    def __init__(self, cfg: A3DConfig):
        super().__init__()
        self.cfg = cfg
        self.encode = mlp([4, cfg.motion_field_dim, cfg.motion_field_dim], out_act=True)

    def forward(self, p6: torch.Tensor, ctx_m: torch.Tensor, weights: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
        v = point_motion(p6[..., :3], ctx_m, self.cfg)  # (B, Q, H, 3)
        nv = (v * p6[..., 3:6].unsqueeze(2)).sum(-1, keepdim=True)
        return weighted_mean(self.encode(torch.cat([v, nv], -1)), weights), weighted_mean(v, weights)


def weighted_mean(per_entry: torch.Tensor, weights: torch.Tensor) -> torch.Tensor:
    """(B, Q, H, C) with entry weights (B, H) -> (B, Q, C); zeros where every weight is 0."""
    wt = weights.unsqueeze(1).unsqueeze(-1)
    return (wt * per_entry).sum(2) / weights.sum(-1).clamp_min(1e-6)[:, None, None]


@dataclass
class Scene:
    """Per-sample conditioning computed once and reused for any number of query points/actions."""

    F: torch.Tensor      # (B, N, C) per-point features
    cloud6: torch.Tensor  # (B, N, 6) centred xyz + normal (point-encoder input)
    f_op: torch.Tensor   # (B, C)
    e_op: torch.Tensor   # (B, point_dim)
    f_I: torch.Tensor    # (B, context_dim)
    attention: torch.Tensor  # (B, H) context weights (0 for masked entries)
    ctx_m: torch.Tensor | None = None  # (B, H, 6) context motion features (for the motion field)
    p_op: torch.Tensor | None = None   # (B, 3) p_op in the input frame (for E_rel)


class A3DNetwork(nn.Module):
    """Backbone + encoders + context extractor; subclasses add their head."""

    def __init__(self, cfg: A3DConfig):
        super().__init__()
        self.cfg = cfg
        self.backbone = PointNet2Seg(IN_FEATURES, cfg.sa, cfg.fp, cfg.feature_dim)
        self.enc_point = mlp([6, cfg.point_dim, cfg.point_dim], out_act=True)
        self.enc_dir = mlp([3, cfg.direction_dim, cfg.direction_dim], out_act=True)
        self.enc_disp = mlp([DISPLACEMENTS[cfg.displacement], cfg.displacement_dim, cfg.displacement_dim], out_act=True)
        self.context = ContextExtractor(cfg)
        self.field = MotionField(cfg) if cfg.motion_field_dim else None
        # where the point is relative to the tool's grasp, in the operation frame (docs/design.md)
        self.enc_rel = mlp([3, cfg.point_dim, cfg.point_dim], out_act=True) if cfg.op_relative else None

    def scene(self, x: dict[str, torch.Tensor], use_context: bool = True) -> Scene:
        F = self.backbone(x["points"], x)
        cloud6 = x["points"][..., :6]
        op = x["op_idx"].unsqueeze(1)
        f_op = gather(F, op)[:, 0]
        e_op = self.enc_point(gather(cloud6, op)[:, 0])
        mask = x["ctx_mask"] if use_context else torch.zeros_like(x["ctx_mask"])
        ci = x["ctx_idx"]
        entry = torch.cat([gather(F, ci), self.enc_point(gather(cloud6, ci)), self.enc_dir(x["ctx_direction"]),
                           self.enc_disp(x["ctx_m"])], -1)
        f_I, w = self.context(entry, mask)
        return Scene(F, cloud6, f_op, e_op, f_I, w, x["ctx_m"], x.get("p_op"))

    def point_condition(self, s: Scene, idx: torch.Tensor) -> torch.Tensor:
        """idx (B, Q) point indices -> [f_op, f_p, e_op, e_p, f_I (, E_rel(p - p_op)) (, field(p))] (B, Q, D)."""
        return self.condition_and_motion(s, idx)[0]

    def condition_and_motion(self, s: Scene, idx: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor | None]:
        """point_condition and, with the motion field, the mean displacement at each point (B, Q, 3)."""
        q = idx.shape[1]
        rep = lambda t: t.unsqueeze(1).expand(-1, q, -1)  # noqa: E731
        p6 = gather(s.cloud6, idx)
        parts = [rep(s.f_op), gather(s.F, idx), rep(s.e_op), self.enc_point(p6), rep(s.f_I)]
        if self.enc_rel is not None:
            parts.append(self.enc_rel(p6[..., :3] - s.p_op.unsqueeze(1)))
        v = None
        if self.field is not None:
            f, v = self.field(p6, s.ctx_m, s.attention)
            parts.append(f)
        return torch.cat(parts, -1), v

    def condition_dim(self) -> int:
        c = self.cfg
        return 2 * c.feature_dim + (3 if c.op_relative else 2) * c.point_dim + c.context_dim + c.motion_field_dim


class ScoringNet(A3DNetwork):
    """Success likelihood of a support (point index, direction): [f_op, f_sp, e_op, e_sp, f_I, e_dir] -> [0, 1];
    with the motion field also field(sp) and d . v(sp), how far the approach direction goes along the
    earlier attempts' mean displacement at the point (a support resists the motion it faces; given,
    since neither factor alone says anything about success: the hand is drawn 50/50)."""

    def __init__(self, cfg: A3DConfig):
        super().__init__(cfg)
        self.head = mlp([self.condition_dim() + cfg.direction_dim + (1 if self.field else 0), cfg.hidden_dim, 1])

    def _per_direction(self, dirs: torch.Tensor, v: torch.Tensor | None) -> torch.Tensor:
        """dirs (B, Q, 3) or (B, Q, M, 3), v (B, Q, 3) the mean displacement at the points or None ->
        the head's per-direction inputs [e_dir (, d . v(p))]."""
        e = self.enc_dir(dirs)
        if v is None:
            return e
        v = v.unsqueeze(2) if dirs.dim() == 4 else v
        return torch.cat([e, (dirs * v).sum(-1, keepdim=True)], -1)

    def score(self, s: Scene, idx: torch.Tensor, dirs: torch.Tensor) -> torch.Tensor:
        """idx (B, Q), dirs (B, Q, 3) -> (B, Q)."""
        cond, v = self.condition_and_motion(s, idx)
        return torch.sigmoid(self.head(torch.cat([cond, self._per_direction(dirs, v)], -1))).squeeze(-1)

    def score_grouped(self, s: Scene, idx: torch.Tensor, dirs: torch.Tensor) -> torch.Tensor:
        """idx (B, Q), dirs (B, Q, M, 3) -> (B, Q, M): M directions at each point. The same function as
        `score`, with the head's first layer split so that the point's part is computed once per point."""
        cond, v = self.condition_and_motion(s, idx)
        return torch.sigmoid(_split_first_layer(self.head, cond, self._per_direction(dirs, v))).squeeze(-1)


class AffordanceNet(A3DNetwork):
    """Per-point actionability: [f_op, f_p, e_op, e_p, f_I] -> [0, 1]."""

    def __init__(self, cfg: A3DConfig):
        super().__init__(cfg)
        self.head = mlp([self.condition_dim(), cfg.hidden_dim, 1])

    def affordance(self, s: Scene, idx: torch.Tensor | None = None) -> torch.Tensor:
        if idx is None:
            idx = torch.arange(s.F.shape[1], device=s.F.device).expand(s.F.shape[0], -1)
        return torch.sigmoid(self.head(self.point_condition(s, idx))).squeeze(-1)


class ProposalNet(A3DNetwork):
    """cVAE over support directions at a point: encoder q(z | cond, d), decoder d = g(cond, z) / |g|."""

    def __init__(self, cfg: A3DConfig):
        super().__init__(cfg)
        c = self.condition_dim()
        self.encoder = mlp([c + cfg.direction_dim, cfg.hidden_dim, 2 * cfg.latent_dim])
        self.decoder = mlp([c + cfg.latent_dim, cfg.hidden_dim, cfg.hidden_dim, 3])

    def decode(self, cond: torch.Tensor, z: torch.Tensor) -> torch.Tensor:
        return Fn.normalize(self.decoder(torch.cat([cond, z], -1)), dim=-1, eps=1e-6)

    def forward_vae(self, s: Scene, idx: torch.Tensor, dirs: torch.Tensor, generator=None):
        """Reconstruction for training: (directions (B, Q, 3), mu, logvar)."""
        cond = self.point_condition(s, idx)
        mu, logvar = self.encoder(torch.cat([cond, self.enc_dir(dirs)], -1)).chunk(2, -1)
        logvar = logvar.clamp(-10, 10)
        eps = draws.randn(mu.shape, generator, mu.device)
        return self.decode(cond, mu + eps * (0.5 * logvar).exp()), mu, logvar

    def sample(self, s: Scene, idx: torch.Tensor, m: int, generator=None) -> torch.Tensor:
        """idx (B, Q) -> m directions per point from the prior: (B, Q, m, 3)."""
        cond = self.point_condition(s, idx)
        b, q, _ = cond.shape
        z = draws.randn((b, q, m, self.cfg.latent_dim), generator, cond.device)
        return Fn.normalize(_split_first_layer(self.decoder, cond, z), dim=-1, eps=1e-6)


def reflect_up(dirs: torch.Tensor) -> torch.Tensor:
    """Directions with z < 0 mirrored to z > 0: the gripper cannot come from under the table."""
    return torch.cat([dirs[..., :2], dirs[..., 2:].abs()], -1)


def _split_first_layer(net: nn.Sequential, cond: torch.Tensor, per: torch.Tensor) -> torch.Tensor:
    """net(cat([cond broadcast over M, per], -1)) for cond (B, Q, D) and per (B, Q, M, E), computing the
    first Linear's cond part once per (B, Q) instead of M times (exact: the layer is linear)."""
    first = net[0]
    d = cond.shape[-1]
    h = Fn.linear(cond, first.weight[:, :d], first.bias).unsqueeze(2) + Fn.linear(per, first.weight[:, d:])
    return net[1:](h)


def kl_per_dim(mu: torch.Tensor, logvar: torch.Tensor) -> torch.Tensor:
    """KL(N(mu, sigma) || N(0, 1)) of each latent dimension, per sample: (..., latent_dim)."""
    return -0.5 * (1 + logvar - mu.square() - logvar.exp())


class A3DModel(nn.Module):
    """The three networks together, with the decision rule used at inference."""

    def __init__(self, cfg: A3DConfig):
        super().__init__()
        self.cfg = cfg
        self.scoring = ScoringNet(cfg)
        self.proposal = ProposalNet(cfg)
        self.affordance = AffordanceNet(cfg)

    @torch.no_grad()
    def decide(self, x: dict[str, torch.Tensor], top_k: int | None = None, proposals: int | None = None,
               use_topk: bool = True, use_context: bool = True, generator=None,
               argmax_proposals: int | None = None) -> dict[str, torch.Tensor]:
        """One support decision for a batch of one: affordance over all base points -> top-K points
        -> M proposals each -> the scoring module's best. `use_topk=False` is the w/o Top-K ablation
        as the paper runs it: the affordance argmax point only, with argmax_proposals (100) there."""
        k = top_k or self.cfg.top_k
        m = proposals or self.cfg.proposals
        base = x["is_base"]
        s_aff = self.affordance.scene(x, use_context)
        aff = self.affordance.affordance(s_aff).masked_fill(~base, -1.0)
        n_base = int(base.sum(-1).min())
        if use_topk:
            pts = aff.topk(min(k, n_base), dim=-1).indices  # (1, K)
            per = m
        else:
            pts = aff.argmax(-1, keepdim=True)
            per = argmax_proposals or self.cfg.argmax_proposals
        s_prop = self.proposal.scene(x, use_context)
        dirs = reflect_up(self.proposal.sample(s_prop, pts, per, generator))  # (1, K, M, 3)
        b, kk, mm, _ = dirs.shape
        cand_idx = pts.unsqueeze(-1).expand(b, kk, mm).reshape(b, kk * mm)
        cand_dir = dirs.reshape(b, kk * mm, 3)
        s_sc = self.scoring.scene(x, use_context)
        scores = self.scoring.score_grouped(s_sc, pts, dirs).reshape(b, kk * mm)
        best = scores.argmax(-1)
        rows = torch.arange(b)
        return {"affordance": aff, "top_points": pts, "candidate_idx": cand_idx, "candidate_dir": cand_dir,
                "candidate_score": scores, "point_idx": cand_idx[rows, best], "direction": cand_dir[rows, best],
                "score": scores[rows, best], "attention": s_sc.attention}
