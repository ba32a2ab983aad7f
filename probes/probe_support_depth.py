"""Where along the operation's axis do supports lie, and how often does each place hold? A probe of
the A3D pull diagnosis (docs/results.md, "A3D pull in the operation frame, second training"), on
push / pull: `depth` = how far the support point lies along the horizontal operation axis from the
base cloud's centroid, as a fraction of the cloud's extent that way (1 = the edge the tool drags
toward; < 1 = behind it, on the top or inside the outline).

    cells mode (--cells DIR --methods a,b): the methods' attempts (`--attempts first` or `retries`)
        of stored cells, each episode's axis / centroid / extent rebuilt from its seed (as
        probe_slide_axis.py does), binned by depth: episodes and success per bin;
    data mode (--dataset DIR): a dataset's valid rows binned by depth, all rows and the top ones
        (height >= 0.97 of the base's top), with how many come as a block does (floor direction
        within 45 deg of the axis, 30-60 deg up: the heuristic's approach) and how many from the
        face sampler, each with its success.

Usage: python probes/probe_support_depth.py --cells runs/select/pull/probe --task pull --split train
           --methods a3d,a3d-world-frame [--attempts first] [--types drawer] [--bins=-10,0.8,0.9,0.95,0.98,1.01,10]
       python probes/probe_support_depth.py --dataset runs/regen/a3d-pull-train/4.1.0 [--bins=-10,0.8,0.98,1.01]
"""
from __future__ import annotations

import argparse
import json

import numpy as np
import pandas as pd

COS45 = float(np.cos(np.deg2rad(45.0)))


def _bins(edges: np.ndarray, depth: np.ndarray, success: np.ndarray, *masks: tuple[str, np.ndarray]) -> list[dict]:
    out = []
    for lo, hi in zip(edges[:-1], edges[1:]):
        k = (depth >= lo) & (depth < hi)
        row = {"depth": f"{lo:g}-{hi:g}", "n": int(k.sum()),
               "success": round(float(success[k].mean()), 3) if k.any() else None}
        for name, m in masks:
            km = k & m
            row[name] = {"n": int(km.sum()), "success": round(float(success[km].mean()), 3) if km.any() else None}
        out.append(row)
    return out


def block_like(direction: np.ndarray, axis_h: np.ndarray) -> np.ndarray:
    """(N,) bool: directions whose floor projection is within 45 deg of the axis, 30-60 deg up."""
    d = direction / np.linalg.norm(direction, axis=1, keepdims=True)
    h = d.copy()
    h[:, 2] = 0.0
    norm = np.linalg.norm(h, axis=1)
    elevation = np.degrees(np.arcsin(np.clip(d[:, 2], -1.0, 1.0)))
    return (norm > 1e-6) & ((h * axis_h).sum(1) >= COS45 * norm) & (elevation >= 30) & (elevation <= 60)


def cells_mode(args, edges: np.ndarray) -> dict:
    from a3d_bench.results import stored_files
    from probe_slide_axis import slide_axes, support_depths  # the probes' folder is on the path as a script

    types = set(args.types.split(",")) if args.types else None
    frames = {}
    for m in args.methods.split(","):
        files = stored_files(f"{args.cells}/{args.task}-{args.split}-{m}", "attempts.parquet")
        if not files:
            raise SystemExit(f"no attempts.parquet under {args.cells}/{args.task}-{args.split}-{m}")
        df = pd.concat([pd.read_parquet(p) for p in files])
        df = df[df.attempt == 0] if args.attempts == "first" else df[df.attempt > 0]
        df = df[df.direction.notna()]
        frames[m] = df[df.furniture_type.isin(types)] if types else df
    seeds: dict[int, str] = {}
    for df in frames.values():
        seeds.update(dict(zip(df.episode_seed.astype(int), df.assembly)))
    episodes = slide_axes(args.task, args.split, seeds)
    out = {}
    for m, df in frames.items():
        ep = [episodes[int(s)] for s in df.episode_seed]
        depth = support_depths(np.stack(df.p_sp.values).astype(np.float64), ep)
        out[m] = {"attempts": int(len(df)), "bins": _bins(edges, depth, df.success.to_numpy(bool))}
    return {"task": args.task, "split": args.split, "attempts": args.attempts, "types": args.types, "methods": out}


def data_mode(args, edges: np.ndarray, chunk: int = 500) -> dict:
    import h5py
    from dataset_rows import base_clouds

    with h5py.File(f"{args.dataset}/data.h5", "r") as f:
        n = len(f["success"])
        sp, op = f["support_point"][:].astype(np.float64), f["op_direction"][:].astype(np.float64)
        success, valid = f["success"][:].astype(bool), f["valid"][:].astype(bool)
        sampler = f["sampler"][:].astype(str)
        direction = f["support_direction"][:].astype(np.float64)
        a = op.copy()
        a[:, 2] = 0.0
        a /= np.linalg.norm(a, axis=1, keepdims=True)
        depth, height = np.empty(n), np.empty(n)
        for rows, b in base_clouds(f, chunk, slice(0, 3)):
            b = b.astype(np.float64)
            c = b.mean(1)
            extent = np.einsum("npk,nk->np", b - c[:, None], a[rows]).max(1)
            depth[rows] = ((sp[rows] - c) * a[rows]).sum(1) / extent
            height[rows] = sp[rows, 2] / b[:, :, 2].max(1)
    block, face, top = block_like(direction, a), sampler == "face", height >= 0.97
    v = valid
    return {"dataset": args.dataset, "valid_rows": int(v.sum()),
            "all": _bins(edges, depth[v], success[v], ("block_like", block[v]), ("face", face[v])),
            "top": _bins(edges, depth[v & top], success[v & top], ("block_like", block[v & top]),
                         ("face", face[v & top]))}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--cells", help="a folder of cells TASK-SPLIT-METHOD (cells mode)")
    ap.add_argument("--dataset", help="a dataset folder with data.h5 (data mode)")
    ap.add_argument("--task", default="pull", choices=["push", "pull"])
    ap.add_argument("--split", default="train")
    ap.add_argument("--methods", default="heuristic,a3d")
    ap.add_argument("--attempts", default="first", choices=["first", "retries"])
    ap.add_argument("--types", default="", help="furniture types to keep (comma list; default all)")
    ap.add_argument("--bins", default="-10,0.8,0.9,0.95,0.98,1.01,10", help="edges of the depth bins")
    args = ap.parse_args()
    edges = np.array([float(x) for x in args.bins.split(",")])
    if len(edges) < 2 or (np.diff(edges) <= 0).any():
        raise SystemExit(f"--bins must be >= 2 increasing edges, got {args.bins!r}")
    if bool(args.cells) == bool(args.dataset):
        raise SystemExit("give exactly one of --cells (stored cells) or --dataset (a dataset folder)")
    print(json.dumps(cells_mode(args, edges) if args.cells else data_mode(args, edges), indent=1))


if __name__ == "__main__":
    main()
