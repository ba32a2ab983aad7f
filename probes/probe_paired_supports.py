"""Where do two methods' first supports differ, and does it matter? A probe of the first-support gap
(docs/results.md, "the first support"), read from stored benchmark cells: every method's cell runs
the same episode seeds (the same furniture, start pose and hidden parameters), so the first attempts
of two methods on one seed are a paired comparison. For each pair of the cells' first attempts this
bins the distance between the two support points and prints, per bin, the episodes and each
method's first-attempt success: if a method fails where its point is far from the other's but
matches it where the points agree, it is choosing the wrong place, not executing worse.

Usage: python probes/probe_paired_supports.py [--cells leaderboard/v0.3/cells] [--task pickup]
       [--split train] [--a a3d] [--b heuristic] [--bins 0,0.02,0.05,0.1,0.2,1]
"""
from __future__ import annotations

import argparse
import json

import numpy as np
import pandas as pd

from a3d_bench.results import stored_files
from a3d_bench.eval.locked_tier import exit_if_test_tier


def first_attempts(cells: str, task: str, split: str, method: str) -> pd.DataFrame:
    cell = f"{cells}/{task}-{split}-{method}"
    files = stored_files(cell, "attempts.parquet")
    if not files:
        raise SystemExit(f"no attempts.parquet under {cell}: run `a3d-bench benchmark --methods {method} "
                         f"--tasks {task}` first, or pass --cells")
    df = pd.concat([pd.read_parquet(p) for p in files])
    return df[df.attempt == 0].set_index(["round", "episode_seed"])


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--cells", default="leaderboard/v0.3/cells")
    ap.add_argument("--task", default="pickup")
    ap.add_argument("--split", default="train")
    ap.add_argument("--a", default="a3d")
    ap.add_argument("--b", default="heuristic")
    ap.add_argument("--bins", default="0,0.02,0.05,0.1,0.2,1", help="edges of the distance bins, metres")
    args = ap.parse_args()
    exit_if_test_tier(args.split, "a probe")
    a = first_attempts(args.cells, args.task, args.split, args.a)
    b = first_attempts(args.cells, args.task, args.split, args.b)
    j = a.join(b, rsuffix="_b", how="inner")
    ok = j.p_sp.notna() & j.p_sp_b.notna()  # an invalid action has no support point
    j = j[ok]
    dist = np.linalg.norm(np.stack(j.p_sp.values) - np.stack(j.p_sp_b.values), axis=1)
    edges = [float(e) for e in args.bins.split(",")]
    rows = []
    for lo, hi in zip(edges[:-1], edges[1:]):
        k = (dist >= lo) & (dist < hi)
        rows.append({"from_m": lo, "to_m": hi, "episodes": int(k.sum()),
                     args.a: round(float(j.success[k].mean()), 3) if k.any() else None,
                     args.b: round(float(j.success_b[k].mean()), 3) if k.any() else None})
    print(json.dumps({"task": args.task, "split": args.split, "paired_episodes": len(j),
                      "median_distance_m": round(float(np.median(dist)), 3),
                      f"{args.a}_success": round(float(j.success.mean()), 3),
                      f"{args.b}_success": round(float(j.success_b.mean()), 3), "bins": rows}, indent=1))


if __name__ == "__main__":
    main()
