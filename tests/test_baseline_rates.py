"""Larger-sample rate checks (slow: `make test-slow`); the 100-episode numbers are in docs/results.md."""
from __future__ import annotations

import numpy as np
import pytest

from a3d_bench.eval.protocol import run_episode
from a3d_bench.eval.runner import make_env
from a3d_bench.methods import make_method
from a3d_bench.tasks import TASKS

pytestmark = pytest.mark.slow


@pytest.mark.parametrize("task", sorted(TASKS))
@pytest.mark.parametrize("split", ["train", "test"])
def test_none_fails_and_heuristic_beats_random(task, split):
    env = make_env(task, split)
    try:
        seeds = range(500, 520)
        rates = {m: np.mean([run_episode(env, make_method(m), s).success for s in seeds])
                 for m in ("none", "random", "heuristic")}
    finally:
        env.close()
    assert rates["none"] <= 0.1
    assert rates["heuristic"] >= rates["random"] + 0.2, rates
