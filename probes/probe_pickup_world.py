"""Pick-up in benchmark 1.0's world before the version bump: the Franka Hand (sim/hands.py), catalog
2.0's containers and a candidate load range, with the protocol's episodes (3 attempts) for a few
methods on train or validation: first-attempt and episode success, the heaviest lifted total.
Groundwork for the calibration (issue 54 items 4 and 6); the test tier is refused.

    .venv/bin/python probes/probe_pickup_world.py --split validation --episodes 30 --load 1.5:3.5
"""
from __future__ import annotations

import argparse
import json
from dataclasses import replace

import numpy as np

from a3d_bench.eval.locked_tier import exit_if_test_tier


def world_env(split: str, load: str = "1.5:3.5", hand: str = "franka", overrides: dict | None = None):
    """Pick-up as benchmark 1.0 will run it, before the bump: catalog 2.0.0, the hand (sim/hands.py)
    and the load mass drawn from `load` kg (MIN:MAX; this process's pick-up prior only)."""
    from a3d_bench.parts.catalog import PUBLISHED_ROOTS, Catalog
    from a3d_bench.sim.hands import HANDS
    from a3d_bench.tasks.make import make_env
    from a3d_bench.tasks.pickup import PickUpEnv

    lo, hi = (float(x) for x in load.split(":"))
    PickUpEnv.hidden_prior = tuple(replace(p, lo=lo, hi=hi) if p.name == "load_mass" else p
                                   for p in PickUpEnv.hidden_prior)
    return make_env("pickup", split, overrides or {}, catalog=Catalog.load(PUBLISHED_ROOTS["2.0.0"]),
                    support_hand=HANDS[hand])


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--split", default="train")
    ap.add_argument("--episodes", type=int, default=30)
    ap.add_argument("--seed0", type=int, default=6000)
    ap.add_argument("--load", default="1.5:3.5", help="the load mass range, kg (MIN:MAX)")
    ap.add_argument("--methods", default="none,random,heuristic,oracle,oracle-blind")
    ap.add_argument("--hand", default="franka", choices=("spring", "franka"))
    args = ap.parse_args()
    exit_if_test_tier(args.split, "the pick-up world probe")
    from a3d_bench.eval.protocol import run_episode
    from a3d_bench.methods import make_method

    lo, hi = (float(x) for x in args.load.split(":"))
    env = world_env(args.split, args.load, args.hand)
    try:
        for name in args.methods.split(","):
            method = make_method(name)
            method.bind("pickup")
            first, ok, heaviest = [], [], 0.0
            for seed in range(args.seed0, args.seed0 + args.episodes):
                rec = run_episode(env, method, seed)
                u = env.unwrapped
                heaviest = max(heaviest, u.catalog.part(u.active.spec.base_part).mass + u.hidden["load_mass"])
                first.append(rec.attempts[0].result.success)
                ok.append(rec.success)
            print(json.dumps({"method": name, "split": args.split, "hand": args.hand, "load": [lo, hi],
                              "episodes": args.episodes, "first_attempt": round(100 * float(np.mean(first)), 1),
                              "success": round(100 * float(np.mean(ok)), 1), "heaviest_kg": round(heaviest, 2)}),
                  flush=True)
    finally:
        env.close()


if __name__ == "__main__":
    main()
