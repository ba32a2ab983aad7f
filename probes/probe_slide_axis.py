"""Does a method's first support block the slide? A probe of the operation-frame issue's sliding-door
measure (docs/results.md, "the slide-axis measure"), read from stored benchmark cells.

On a rail task the tool drags the operated part along its slide axis a (the operation's direction,
`env.operation_direction()`, rebuilt here from each episode's seed: the cells store the support,
not the axis), and the rail's friction drags the base the same way. A blocking hand stops that by
pushing the base back: it must sit on the base's +a side and push along -a. An action's direction d
points out of the base toward the gripper (the gripper starts off p_sp along d and approaches along
-d), so the support blocks when d points along +a. The heuristic approaches 45 deg below the horizontal, so "d within 45 deg of
the axis" in 3-D (the first definition) sits on its boundary and says little (41 of 116 heuristic
first supports, 59-65 % of which succeed). This probe prints, per method, for the first attempts of
the chosen furniture types:

    axis_3d     share with d within 45 deg of +-a in 3-D (the first definition, unsigned)
    blocking    share whose d, projected on the floor, is within 45 deg of +a (the hand pushes along -a)
    success     first-attempt success overall, when blocking and when not
    where       medians over the blocking supports, succeeded / failed: `depth` = how far p_sp lies
                along a_h from the base cloud's centroid, as a fraction of the cloud's extent that
                way (1 = on the +a face); `height` = p_sp's height over the base's top; `lateral` =
                p_sp's horizontal distance across a from p_op, m
    by_lateral  the blocking first supports binned by `lateral` (edges `--lateral-bins`, m): episodes
                and first-attempt success per bin (does the distance across the face from the
                tool's grasp decide the outcome?)
    by_face     per furniture type, which face the first support is on: `plus_a` (depth >= 0.95: the
                face the base is dragged toward, where a hand can push back on it), `top` (height
                >= 0.97 of the top, not on that face: the hand can only hold the base by friction)
                or `other`; episodes, success, median height and lateral per face

Usage: python probes/probe_slide_axis.py [--cells leaderboard/v0.3/cells] [--task pull] [--split test]
       [--methods heuristic,a3d,dp3] [--types cabinet,wardrobe] [--lateral-bins 0,0.03,0.06,0.1,0.2,1]
"""
from __future__ import annotations

import argparse
import json

import numpy as np
import pandas as pd

from a3d_bench.eval.locked_tier import exit_if_test_tier

from probe_paired_supports import first_attempts  # the probes' folder is on the path when run as a script

COS45 = float(np.cos(np.deg2rad(45.0)))
PLUS_A_DEPTH = 0.95  # depth from which a support counts as on the face the base is dragged toward
TOP_HEIGHT = 0.97  # height (fraction of the top) from which a support off that face counts as on top


def slide_axes(task: str, split: str, seeds: dict[int, str]) -> dict[int, dict]:
    """Per episode seed, from a reset of that seed: the operation's world direction `axis`, the base
    cloud's centroid, its extent along the horizontal axis, its top, and p_op."""
    from tqdm import tqdm

    from a3d_bench.eval.runner import make_env

    env = make_env(task, split)
    u = env.unwrapped
    out = {}
    try:
        for seed, assembly in tqdm(sorted(seeds.items()), desc="episodes", leave=False):
            obs, _ = env.reset(seed=int(seed))
            if u.active.spec.id != assembly:
                raise SystemExit(f"seed {seed} rebuilt {u.active.spec.id}, the cell recorded {assembly}: "
                                 "the cells are of another catalog or code revision")
            a = np.asarray(u.operation_direction(), dtype=np.float64)
            a_h = np.array([a[0], a[1], 0.0]) / np.linalg.norm(a[:2])
            xyz = obs.base_points[:, :3].astype(np.float64)
            c = xyz.mean(0)
            out[seed] = {"axis": a, "centroid": c, "extent": float(((xyz - c) @ a_h).max()),
                         "top": float(xyz[:, 2].max()), "p_op": np.asarray(obs.p_op, dtype=np.float64)}
    finally:
        env.close()
    return out


def horizontal_axes(ep: list[dict]) -> np.ndarray:
    """(N, 3) the episodes' operation axes on the floor, unit."""
    a_h = np.stack([e["axis"] for e in ep]).astype(np.float64)
    a_h[:, 2] = 0.0
    return a_h / np.linalg.norm(a_h, axis=1, keepdims=True)


def support_depths(p: np.ndarray, ep: list[dict]) -> np.ndarray:
    """(N,) how far each support point lies along its episode's floor axis from the base cloud's
    centroid, as a fraction of the cloud's extent that way (1 = the edge the tool drags toward)."""
    return (((p - np.stack([e["centroid"] for e in ep])) * horizontal_axes(ep)).sum(1)
            / np.array([e["extent"] for e in ep]))


def measures(df: pd.DataFrame, episodes: dict[int, dict], lateral_bins: np.ndarray) -> dict:
    ok = df.direction.notna()
    df = df[ok]
    d = np.stack(df.direction.values).astype(np.float64)
    d /= np.linalg.norm(d, axis=1, keepdims=True)
    ep = [episodes[s] for s in df.episode_seed]
    a = np.stack([e["axis"] for e in ep])
    axis_3d = np.abs((d * a).sum(1)) >= COS45
    h = d.copy()
    h[:, 2] = 0.0
    a_h = horizontal_axes(ep)
    norm = np.linalg.norm(h, axis=1)
    blocking = (norm > 1e-6) & ((h * a_h).sum(1) >= COS45 * np.maximum(norm, 1e-12))
    success = df.success.to_numpy(bool)

    def rate(k):
        return round(float(success[k].mean()), 3) if k.any() else None

    p = np.stack(df.p_sp.values).astype(np.float64)
    depth = support_depths(p, ep)
    height = p[:, 2] / np.array([e["top"] for e in ep])
    to_op = p - np.stack([e["p_op"] for e in ep])
    to_op[:, 2] = 0.0
    lateral = np.linalg.norm(to_op - (to_op * a_h).sum(1, keepdims=True) * a_h, axis=1)

    def where(k):
        if not k.any():
            return None
        return {"n": int(k.sum()), "depth": round(float(np.median(depth[k])), 2),
                "height": round(float(np.median(height[k])), 2), "lateral_m": round(float(np.median(lateral[k])), 3)}

    face = np.where(depth >= PLUS_A_DEPTH, "plus_a", np.where(height >= TOP_HEIGHT, "top", "other"))
    faces = pd.DataFrame({"type": df.furniture_type.to_numpy(), "face": face, "success": success,
                          "height": height, "lateral_m": lateral})
    by_face = [{"type": t, "face": f, "n": int(len(g)), "success": round(float(g.success.mean()), 3),
                "height": round(float(g.height.median()), 2), "lateral_m": round(float(g.lateral_m.median()), 3)}
               for (t, f), g in faces.groupby(["type", "face"])]
    by_lateral = []
    for lo, hi in zip(lateral_bins[:-1], lateral_bins[1:]):
        k = blocking & (lateral >= lo) & (lateral < hi)
        by_lateral.append({"lateral_m": f"{lo:g}-{hi:g}", "n": int(k.sum()), "success": rate(k)})
    return {"episodes": int(len(df)), "invalid": int((~ok).sum()),
            "axis_3d": round(float(axis_3d.mean()), 3), "blocking": round(float(blocking.mean()), 3),
            "success": rate(np.ones_like(success)), "success_blocking": rate(blocking),
            "success_not_blocking": rate(~blocking), "blocking_episodes": int(blocking.sum()),
            "where_blocking_succeeded": where(blocking & success), "where_blocking_failed": where(blocking & ~success),
            "by_lateral": by_lateral, "by_face": by_face}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--cells", default="leaderboard/v0.3/cells")
    ap.add_argument("--task", default="pull", choices=["push", "pull"])
    ap.add_argument("--split", default="train")
    ap.add_argument("--methods", default="heuristic,a3d,dp3")
    ap.add_argument("--types", default="cabinet,wardrobe", help="furniture types to keep (comma list)")
    ap.add_argument("--lateral-bins", default="0,0.03,0.06,0.1,0.2,1",
                    help="edges of the bins of the distance across the axis from p_op, metres")
    args = ap.parse_args()
    exit_if_test_tier(args.split, "a probe")
    bins = np.array([float(x) for x in args.lateral_bins.split(",")])
    if len(bins) < 2 or (np.diff(bins) <= 0).any():
        raise SystemExit(f"--lateral-bins must be >= 2 increasing edges, got {args.lateral_bins!r}")
    types = set(args.types.split(","))
    cells = {m: first_attempts(args.cells, args.task, args.split, m).reset_index() for m in args.methods.split(",")}
    cells = {m: df[df.furniture_type.isin(types)] for m, df in cells.items()}
    seeds: dict[int, str] = {}
    for df in cells.values():
        seeds.update(dict(zip(df.episode_seed.astype(int), df.assembly)))
    if not seeds:
        raise SystemExit(f"no first attempts on {sorted(types)} in these cells")
    episodes = slide_axes(args.task, args.split, seeds)
    print(json.dumps({"task": args.task, "split": args.split, "types": sorted(types),
                      "methods": {m: measures(df, episodes, bins) for m, df in cells.items()}}, indent=1))


if __name__ == "__main__":
    main()
