"""Is an oracle miss a missing support or a missing candidate? For the episodes an oracle cell lost,
re-run the oracle with a larger candidate set (its candidate counts times `--scale`) on the same
episode seeds (the same furniture, start pose and hidden parameters) and count how many it now
wins. If the larger search wins most of them, the oracle's candidate set is what limits the
ceiling; if it wins few, no support of the protocol's kind holds in those draws (the world sets the
ceiling). Train and validation only (the test tier is locked).

Usage: python probes/probe_oracle_headroom.py --cell leaderboard/v1.0/cells/pull-train-oracle
       [--scale 4] [--limit 20]
"""
from __future__ import annotations

import argparse
import json
from pathlib import Path

import pandas as pd

from a3d_bench.eval.locked_tier import exit_if_test_tier
from a3d_bench.eval.protocol import run_episode
from a3d_bench.methods.registry import make_method
from a3d_bench.tasks.make import make_env


def lost_episodes(cell: Path) -> tuple[dict, pd.DataFrame]:
    config = json.loads((cell / "config.json").read_text())
    episodes = pd.read_parquet(cell / "episodes.parquet")
    return config, episodes[~episodes.success.astype(bool)]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--cell", required=True, help="a sealed oracle cell (train or validation)")
    ap.add_argument("--scale", type=int, default=4, help="multiply every candidate count by this")
    ap.add_argument("--limit", type=int, default=20, help="at most this many lost episodes")
    args = ap.parse_args()
    config, lost = lost_episodes(Path(args.cell))
    task, split, method_name = config["eval"]["task"], config["eval"]["split"], config["eval"]["method"]
    exit_if_test_tier(split, "a probe")
    if method_name != "oracle":
        raise SystemExit(f"--cell {args.cell} holds {method_name!r}, not the oracle")
    kwargs = {k: v * args.scale if k.startswith("n_") else v for k, v in config["method_config"].items()
              if k != "revision"}
    method = make_method("oracle", **kwargs)
    env = make_env(task, split)
    rows = []
    for _, ep in lost.head(args.limit).iterrows():
        rec = run_episode(env, method, int(ep.seed))
        rows.append({"seed": int(ep.seed), "assembly": ep.assembly, "won": bool(rec.row()["success"]),
                     "attempts": len(rec.attempts),
                     **{k: round(float(v), 2) for k, v in ep.items() if str(k).startswith("hidden_")}})
        print(json.dumps(rows[-1]), flush=True)
    env.close()
    won = sum(r["won"] for r in rows)
    print(json.dumps({"cell": args.cell, "candidates": kwargs, "lost_episodes_rerun": len(rows),
                      "won_with_larger_search": won}, indent=1))


if __name__ == "__main__":
    main()
