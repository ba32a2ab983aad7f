"""Screw's thread-torque prior against the calibration targets (issue 54 item 6): the protocol's
episodes (3 attempts, seeds from 0) of a few methods on train or validation with torque_scale drawn
from LO:HI (this process's screw prior only), the unsupported-spin floor of tasks/screw.py on.
Exploratory: it chooses the range to make cells with, it is not the calibration; the test tier is
refused.

    .venv/bin/python probes/probe_screw_torque.py --split validation --episodes 100 --torque 0.65:1.8
"""
from __future__ import annotations

import argparse
import json
from dataclasses import replace

import numpy as np

from a3d_bench.eval.locked_tier import exit_if_test_tier


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--split", default="train")
    ap.add_argument("--episodes", type=int, default=100)
    ap.add_argument("--torque", default="0.8:1.8", help="the torque_scale range (LO:HI)")
    ap.add_argument("--methods", default="random,heuristic")
    ap.add_argument("--hand", default="spring", choices=("spring", "franka"),
                    help="the support's hand (sim/hands.py): its pads are what a press holds with")
    args = ap.parse_args()
    exit_if_test_tier(args.split, "the screw torque probe")
    from a3d_bench.eval.protocol import run_episode
    from a3d_bench.methods import make_method
    from a3d_bench.tasks.make import make_env
    from a3d_bench.sim.hands import HANDS
    from a3d_bench.tasks.screw import ScrewEnv

    lo, hi = (float(x) for x in args.torque.split(":"))
    ScrewEnv.hidden_prior = tuple(replace(p, lo=lo, hi=hi) if p.name == "torque_scale" else p
                                  for p in ScrewEnv.hidden_prior)
    env = make_env("screw", args.split, {}, support_hand=HANDS[args.hand])
    try:
        for name in args.methods.split(","):
            method = make_method(name)
            method.bind("screw")
            first, ok = [], []
            for seed in range(args.episodes):
                rec = run_episode(env, method, seed)
                first.append(rec.attempts[0].result.success)
                ok.append(rec.success)
            print(json.dumps({"method": name, "split": args.split, "torque": [lo, hi], "hand": args.hand,
                              "episodes": args.episodes,
                              "first_attempt": round(100 * float(np.mean(first)), 1),
                              "success": round(100 * float(np.mean(ok)), 1)}), flush=True)
    finally:
        env.close()


if __name__ == "__main__":
    main()
