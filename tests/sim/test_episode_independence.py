"""An episode is bit-identical given its seed, whatever ran before it in the process: every
recorded number and every observation cloud of each episode is compared between two orders of
the same seeds (with a repeat) and a fresh env. A reused PhysX scene failed this (measured: the
same push seed gave 0.024301 or 0.024343 m depending on the episodes before it), which is why the
scene is rebuilt at every reset (tasks/base_env.py, docs/design.md)."""
from __future__ import annotations

import numpy as np
import pytest

from a3d_bench.eval.runner import make_env
from episodes import record_episode


def record(env, seed: int) -> dict:
    return record_episode(env, seed, method_seed=5)


def run_in_order(task: str, seeds: list[int]) -> list[tuple[int, dict]]:
    env = make_env(task, "train")
    try:
        return [(s, record(env, s)) for s in seeds]
    finally:
        env.close()


@pytest.mark.parametrize("task,seeds", [("push", [21, 5, 8, 21]), ("pickup", [2, 9, 4])])
def test_episode_is_identical_whatever_ran_before(task, seeds):
    runs = run_in_order(task, seeds) + run_in_order(task, seeds[::-1]) + run_in_order(task, seeds[-1:])
    assert len({r["assembly"] for _, r in runs}) >= 2, "the seeds should switch assemblies"
    for seed in set(seeds):
        same = [r for s, r in runs if s == seed]
        assert len(same) >= 2
        for other in same[1:]:
            assert other["assembly"] == same[0]["assembly"]
            assert other["rows"] == same[0]["rows"], (task, seed)
            assert all(np.array_equal(a, b) for a, b in zip(same[0]["clouds"], other["clouds"])), (task, seed)
