"""Does a smoother choice among A3D's 2,500 candidates make a better first support? A probe of the
first-attempt gap to the heuristic (docs/results.md, "the first support"): the argmax over 2,500
critic scores lands where the critic overrates (push: the top face next to the back edge), a
winner's curse. This runs real first attempts (`max_attempts=1`, so the context is empty and only
the first support is measured) with the shipped checkpoint under each decision rule:

- argmax   the shipped rule (decide's best; the start-pose check as in `a3d`);
- smooth   each candidate's score is the mean of the critic for its direction at its point's
           `--neighbours` nearest base points (itself included): an isolated overrated spot is
           outvoted by its surroundings;
- point    the point whose M proposals score best on average, then its best direction.

Prints one JSON line per (task, split, rule): first-attempt success over the same episode seeds
(round 0 of `--seed`; 1000 is the selection seeds, not the table's 0).

Usage: python probes/probe_decision_rule.py [--tasks push,pull] [--splits train,test]
       [--rules argmax,smooth,point] [--episodes 100] [--seed 1000] [--neighbours 8]
"""
from __future__ import annotations

import argparse
import json
import time

import numpy as np
import torch

from a3d_bench.eval.protocol import episode_seed, run_episode
from a3d_bench.eval.runner import make_env
from a3d_bench.methods.a3d import A3DSupport
from a3d_bench.eval.locked_tier import exit_if_test_tier


class RuleA3D(A3DSupport):
    """The shipped A3D with another rule for choosing among its candidates (probe only)."""

    def __init__(self, rule: str, neighbours: int, **kw):
        super().__init__(**kw)
        self.rule, self.neighbours = rule, neighbours

    @torch.no_grad()
    def candidate_scores(self, x, out) -> torch.Tensor:
        """(C,) the scores the rule ranks the candidates by (A3DSupport.act's ranking hook)."""
        s = super().candidate_scores(x, out)  # the critic's value: the shipped rule
        pts = out["top_points"]  # (1, K)
        k = pts.shape[1]
        m = s.numel() // k
        if self.rule == "argmax":
            return s
        if self.rule == "point":
            per_point = s.reshape(k, m).mean(-1, keepdim=True)
            return (per_point * 10 + s.reshape(k, m)).reshape(-1)  # the best point first, then its best direction
        base = x["is_base"][0]
        xyz = x["points"][0, :, :3]
        dist = torch.cdist(xyz[pts[0]], xyz).masked_fill(~base[None], torch.inf)  # (K, N)
        nb = dist.topk(self.neighbours, largest=False).indices  # (K, n): itself first
        dirs = out["candidate_dir"].reshape(1, k, 1, m, 3).expand(1, k, self.neighbours, m, 3)
        scene = self.model.scoring.scene(x, True)
        sc = self.model.scoring.score_grouped(scene, nb.reshape(1, -1), dirs.reshape(1, k * self.neighbours, m, 3))
        return sc.reshape(k, self.neighbours, m).mean(1).reshape(-1)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--tasks", default="push,pull")
    ap.add_argument("--splits", default="train")
    ap.add_argument("--rules", default="argmax,smooth,point")
    ap.add_argument("--episodes", type=int, default=100)
    ap.add_argument("--seed", type=int, default=1000)
    ap.add_argument("--neighbours", type=int, default=8)
    a = ap.parse_args()
    for split in a.splits.split(","):
        exit_if_test_tier(split, "a probe")
    for task in a.tasks.split(","):
        for split in a.splits.split(","):
            env = make_env(task, split, {"max_attempts": 1})
            for rule in a.rules.split(","):
                method = RuleA3D(rule, a.neighbours)
                t0, wins = time.perf_counter(), []
                for i in range(a.episodes):
                    wins.append(run_episode(env, method, episode_seed(a.seed, 0, i)).success)
                print(json.dumps({"task": task, "split": split, "rule": rule, "episodes": a.episodes,
                                  "seed": a.seed, "neighbours": a.neighbours if rule == "smooth" else None,
                                  "first_attempt_success": float(np.mean(wins)),
                                  "seconds": round(time.perf_counter() - t0, 1)}), flush=True)
            env.close()


if __name__ == "__main__":
    main()
