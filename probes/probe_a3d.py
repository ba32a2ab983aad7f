"""Probe an A3D checkpoint on rows of a dataset (issue 14's defect measurements):

- proposal spread: at each decision's best top-K point, the largest angle between two of its M
  cVAE samples, and over all K x M candidates of the decision (degrees);
- context sensitivity: on rows with a real context (attempt >= 1 with an earlier support), the
  change of each network's f_I when every context displacement is replaced by "no motion"
  (identity m / zero motion), relative to |f_I|; and how many decisions change;
- direction sensitivity (motion encoding): how many decisions change when every context motion is
  reversed (the base went the other way, by as much); and the critic's score of supports that face
  the earlier displacement at their point, with the real and the reversed motion (critic_sign).

Usage: python probes/probe_a3d.py CHECKPOINT DATASET [--rows 64] [--seed 0] [--cache RUN_DIR]
"""
from __future__ import annotations

import argparse
import json

import torch

from a3d_bench.models.inputs import index_inputs, still_displacement
from a3d_bench.models.checkpoint import load_model
from a3d_bench.training.prepared import prepare


def max_pairwise_deg(d: torch.Tensor) -> float:
    """(M, 3) unit vectors -> the largest angle between two of them."""
    cos = (d @ d.T).clamp(-1, 1)
    return float(torch.rad2deg(torch.arccos(cos.min())))


def no_motion(x: dict, cfg) -> dict:
    return {**x, "ctx_m": still_displacement(cfg, tuple(x["ctx_m"].shape[:-1]))}


def reversed_motion(x: dict) -> dict:
    """Every context attempt's world-frame motion reversed (translation and turn): the base went the
    other way. Only meaningful for the `motion` encoding (its features are odd in the motion)."""
    return {**x, "ctx_m": -x["ctx_m"]}


def _differs(a: dict, b: dict) -> bool:
    return (int(a["point_idx"][0]) != int(b["point_idx"][0]) or
            float((a["direction"][0] @ b["direction"][0]).clamp(-1, 1)) < 0.9999)


@torch.no_grad()
def critic_sign(model, data, rows: int, seed: int) -> dict:
    """On rows whose support faces (|d . v| / |v| > 0.3) the mean displacement that the context's
    motions caused at the support point: the critic's score of the row's own support with the real
    context and with every motion reversed, for successful and failed rows. A critic that reads which
    way the base went scores successes higher with the real context (the data: 37 % success where d
    faces v, 1 % where it faces away, on a3d-screw-train 3.1.0)."""
    from a3d_bench.models.networks import point_motion
    from a3d_bench.models.pointnet2 import gather

    x = data.inputs
    cand = torch.nonzero(x["ctx_mask"].any(-1))[:, 0]
    xyz = gather(x["points"][cand, :, :3], x["sp_idx"][cand][:, None])
    m = x["ctx_mask"][cand].float()
    v = (point_motion(xyz, x["ctx_m"][cand], model.cfg)[:, 0] * m[..., None]).sum(1) / m.sum(1, keepdim=True)
    facing = ((x["direction"][cand] * v).sum(-1).abs() / v.norm(dim=-1).clamp_min(1e-9)) > 0.3
    cand = cand[facing]
    pick = cand[torch.randperm(len(cand), generator=torch.Generator().manual_seed(seed))[:rows]]
    success = data.targets["success"][pick].bool()
    scores = []
    for ctx in ("real", "reversed"):
        y = index_inputs(x, pick)
        if ctx == "reversed":
            y = reversed_motion(y)
        s = model.scoring.scene(y)
        scores.append(model.scoring.score(s, y["sp_idx"][:, None], y["direction"][:, None])[:, 0])
    real, rev = scores
    out = {"rows": len(pick), "successes": int(success.sum())}
    for name, sel in (("success", success), ("failure", ~success)):
        out[name] = {"score_real_context": float(real[sel].mean()), "score_reversed": float(rev[sel].mean()),
                     "fraction_real_above_reversed": float((real[sel] > rev[sel]).float().mean())}
    return out


@torch.no_grad()
def probe(checkpoint: str, dataset: str, rows: int, seed: int, cache_dir: str | None = None) -> dict:
    model, ck = load_model(checkpoint, allow_other_benchmark=True)
    cfg = model.cfg
    data = prepare(dataset, cfg, cache_dir=cache_dir, progress=False)
    ctx_rows = torch.nonzero(data.inputs["ctx_mask"].any(-1))[:, 0]
    g = torch.Generator().manual_seed(seed)
    pick = ctx_rows[torch.randperm(len(ctx_rows), generator=g)[:rows]]
    spread_point, spread_all, rel = [], [], {"scoring": [], "proposal": [], "affordance": []}
    changed, reversed_changed = 0, 0
    for r in pick.tolist():
        x = index_inputs(data.inputs, [r])
        out = model.decide(x, generator=torch.Generator().manual_seed(seed))
        best = int(out["point_idx"][0])
        at_best = out["candidate_dir"][0][out["candidate_idx"][0] == best]
        spread_point.append(max_pairwise_deg(at_best))
        spread_all.append(max_pairwise_deg(out["candidate_dir"][0]))
        y = no_motion(x, cfg)
        for name in rel:
            net = getattr(model, name)
            a, b = net.scene(x).f_I[0], net.scene(y).f_I[0]
            rel[name].append(float((a - b).norm() / a.norm().clamp_min(1e-9)))
        changed += _differs(out, model.decide(y, generator=torch.Generator().manual_seed(seed)))
        if cfg.displacement == "motion":
            reversed_changed += _differs(out, model.decide(reversed_motion(x),
                                                           generator=torch.Generator().manual_seed(seed)))
    med = lambda v: float(torch.tensor(v).median()) if v else float("nan")  # noqa: E731
    mx = lambda v: float(torch.tensor(v).max()) if v else float("nan")  # noqa: E731
    return {"checkpoint": checkpoint, "dataset": data.dataset["name"] + " " + data.dataset["version"],
            "displacement": cfg.displacement, "rows_with_context": len(pick),
            "spread_at_point_deg_median": med(spread_point), "spread_at_point_deg_max": mx(spread_point),
            "spread_all_candidates_deg_median": med(spread_all), "spread_all_candidates_deg_max": mx(spread_all),
            "f_I_relative_change_median": {k: med(v) for k, v in rel.items()},
            "f_I_relative_change_max": {k: mx(v) for k, v in rel.items()},
            "critic_sign": critic_sign(model, data, 400, seed) if cfg.displacement == "motion" else "n/a (raw m)",
            "decisions_changed_by_the_context": f"{changed} of {len(pick)}",
            "decisions_changed_by_reversing_the_motion": (f"{reversed_changed} of {len(pick)}"
                                                          if cfg.displacement == "motion" else "n/a (raw m)")}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("checkpoint")
    ap.add_argument("dataset")
    ap.add_argument("--rows", type=int, default=64)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--cache", help="folder of prepared inputs (a training run's folder reuses its cache)")
    args = ap.parse_args()
    torch.set_num_threads(1)
    print(json.dumps(probe(args.checkpoint, args.dataset, args.rows, args.seed, args.cache), indent=1))


if __name__ == "__main__":
    main()
