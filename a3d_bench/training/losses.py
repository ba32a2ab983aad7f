"""The three training objectives, in the paper's order: scoring, proposal, affordance.

Each takes the model and a batch of prepared inputs/targets and returns (loss, metrics). The
affordance target is the mean of the real top-K critic scores over proposals at a point
(`affordance_target`), not the mean over all proposals.
"""
from __future__ import annotations

import torch
import torch.nn.functional as Fn

from .. import torch_device as draws
from ..models.networks import A3DModel, kl_per_dim, reflect_up

STAGES = ("scoring", "proposal", "affordance")


def scoring_loss(model: A3DModel, x: dict, y: dict, generator=None):
    s = model.scoring.scene(x)
    pred = model.scoring.score(s, x["sp_idx"].unsqueeze(1), x["direction"].unsqueeze(1))[:, 0]
    loss = Fn.mse_loss(pred, y["reward"])
    return loss, {"mse": float(loss.detach()), "mae": float((pred - y["reward"]).abs().mean().detach())}


def proposal_loss(model: A3DModel, x: dict, y: dict, generator=None):
    """(1 - cos) + kl_weight * KL on successful samples only (the caller filters), the KL with free
    bits: each latent dimension's batch-mean KL is penalised only above kl_free_bits nats. With the
    plain KL summed over 128 dimensions at weight 1 the posterior collapsed to the prior (KL 1e-4)
    and the decoder ignored z: 50 samples at a point spanned 2 deg. The free bits let the encoder
    carry the direction's spread at no cost, so the prior's samples spread as the data do."""
    s = model.proposal.scene(x)
    d = Fn.normalize(x["direction"], dim=-1)
    rec, mu, logvar = model.proposal.forward_vae(s, x["sp_idx"].unsqueeze(1), d.unsqueeze(1), generator)
    cos = (rec[:, 0] * d).sum(-1)
    kl_d = kl_per_dim(mu[:, 0], logvar[:, 0])  # (B, latent)
    free = model.cfg.kl_free_bits  # the penalty is the KL above the free bits (0 once within them)
    penalty = (kl_d.mean(0).clamp_min(free) - free).sum()
    loss = (1 - cos).mean() + model.cfg.kl_weight * penalty
    return loss, {"cos": float(cos.mean().detach()), "kl": float(kl_d.sum(-1).mean().detach())}


def topk_mean(scores: torch.Tensor, k: int) -> torch.Tensor:
    """Mean of the k largest values along the last axis."""
    return scores.topk(min(k, scores.shape[-1]), dim=-1).values.mean(-1)


@torch.no_grad()
def affordance_target(model: A3DModel, x: dict, idx: torch.Tensor, generator=None) -> torch.Tensor:
    """idx (B, Q) -> (B, Q): per point, aff_directions proposals scored by the critic, top-K averaged."""
    c = model.cfg
    dirs = reflect_up(model.proposal.sample(model.proposal.scene(x), idx, c.aff_directions, generator))
    scores = model.scoring.score_grouped(model.scoring.scene(x), idx, dirs)
    return topk_mean(scores, c.aff_topk)


def sample_base_points(is_base: torch.Tensor, q: int, generator=None) -> torch.Tensor:
    """(B, N) mask -> (B, q) random base-point indices (with replacement)."""
    return draws.multinomial(is_base.float(), q, generator)


def affordance_loss(model: A3DModel, x: dict, y: dict, generator=None):
    idx = sample_base_points(x["is_base"], model.cfg.aff_points, generator)
    idx = torch.cat([x["sp_idx"].unsqueeze(1), idx], 1)  # the tried point is always one of them
    target = affordance_target(model, x, idx, generator)
    pred = model.affordance.affordance(model.affordance.scene(x), idx)
    loss = (pred - target).abs().mean()
    return loss, {"l1": float(loss.detach()), "target_mean": float(target.mean())}


LOSSES = {"scoring": scoring_loss, "proposal": proposal_loss, "affordance": affordance_loss}


def network_of(model: A3DModel, stage: str) -> torch.nn.Module:
    return {"scoring": model.scoring, "proposal": model.proposal, "affordance": model.affordance}[stage]


def stage_rows(stage: str, targets: dict, rows: torch.Tensor) -> torch.Tensor:
    """The rows a stage trains on: the proposal learns from successful supports only."""
    if stage == "proposal":
        return rows[targets["success"][rows].bool()]
    return rows
