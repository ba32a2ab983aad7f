"""Measured baseline rates on real physics: a small version in the default run (6 seeds per task,
train split), the larger one (20 seeds per task x split) under `make test-slow`. The 100-episode
numbers are in docs/results.md (the slow one on train and validation: no method runs on the locked test tier
here); these pin the claims the benchmark is built on:
- nothing holds the base by itself: `none` fails (displaced) in every task;
- benchmark v0.3 hides the dynamics: the static heuristic is right on some draws and wrong on
  others (neither always succeeding nor always failing), so there is room to adapt.
"""
from __future__ import annotations

import numpy as np
import pytest

from a3d_bench.eval.protocol import run_episode
from a3d_bench.eval.runner import make_env
from a3d_bench.methods import make_method
from a3d_bench.tasks import TASKS


def _rates(task: str, split: str, seeds) -> dict:
    env = make_env(task, split)
    try:
        recs = {m: [run_episode(env, make_method(m), s) for s in seeds] for m in ("none", "heuristic")}
    finally:
        env.close()
    return {m: (np.mean([r.success for r in rs]), [r.attempts[-1].result.reason for r in rs]) for m, rs in recs.items()}


@pytest.mark.parametrize("task", sorted(TASKS))
def test_none_fails_and_the_heuristic_is_sometimes_right(task):
    rates = _rates(task, "train", range(600, 606))
    assert rates["none"][0] == 0.0 and set(rates["none"][1]) == {"displaced"}, rates["none"]
    assert 0.0 < rates["heuristic"][0] < 1.0, rates["heuristic"]


@pytest.mark.slow
@pytest.mark.parametrize("task", sorted(TASKS))
@pytest.mark.parametrize("split", ["train", "validation"])  # never the locked test tier
def test_rates_on_20_seeds(task, split):
    rates = _rates(task, split, range(500, 520))
    assert rates["none"][0] <= 0.1, rates["none"]
    if split == "train":  # the band for the static rule is 30-70 % at 100 episodes
        assert 0.15 <= rates["heuristic"][0] <= 0.85, rates["heuristic"]
    else:
        assert rates["heuristic"][0] <= 0.85, rates["heuristic"]
