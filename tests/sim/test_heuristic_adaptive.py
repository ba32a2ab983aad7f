"""`heuristic-adaptive` (methods/heuristic_adaptive.py): its first attempt is the heuristic's, its
next ones are placed against the motion the failed attempt showed, and it decides from what every
method sees: it is handed no env, and its decisions re-made from the recorded observations and
context alone are the ones it made in the episode."""
from __future__ import annotations

import numpy as np
import pytest

from a3d_bench.eval.protocol import run_episode
from a3d_bench.methods import ContextEntry, make_method, registry
from a3d_bench.methods.env_access import env_for
from a3d_bench.tasks.make import make_env


@pytest.fixture(scope="module")
def screw_env():
    env = make_env("screw", "train")
    yield env
    env.close()


def _context(rec):
    ctx = []
    for a in rec.attempts[:-1]:
        r = a.result
        ctx.append(ContextEntry(a.observation, a.decision.action, r.m, r.translation, r.rotation, r.reason, r.motion))
    return ctx


def test_not_privileged_and_its_first_attempt_is_the_heuristics(screw_env):
    method, heuristic = make_method("heuristic-adaptive"), make_method("heuristic")
    assert not registry.is_privileged("heuristic-adaptive") and env_for(method, screw_env.unwrapped) is None
    obs, _ = screw_env.reset(seed=11)
    a, b = method.act(obs, []).action, heuristic.act(obs, []).action
    assert np.array_equal(a.point, b.point) and np.array_equal(a.direction, b.direction)


def test_its_retries_oppose_the_observed_turn_and_follow_only_what_it_saw(screw_env):
    method = make_method("heuristic-adaptive")
    method.bind("screw")
    retried = 0
    for seed in range(20, 40):
        rec = run_episode(screw_env, method, seed)
        for k, att in enumerate(rec.attempts):
            again = method.act(att.observation, _context(rec)[:k]).action  # from what it saw, nothing else
            assert np.array_equal(again.point, att.decision.action.point), (seed, k)
            if k == 0:
                continue
            prev = rec.attempts[k - 1].result
            if np.abs(prev.motion).max() < 1e-4 or "against the motion" not in att.source:
                continue
            retried += 1
            # the support pushes along -direction: against the base's observed motion at that point
            ctx = _context(rec)[k - 1]
            from a3d_bench.methods.heuristic_adaptive import observed_motion

            v = observed_motion(ctx, att.decision.action.point[None])[0]
            v[2] = 0.0
            push = -att.decision.action.direction
            assert push[:2] @ v[:2] < 0, (seed, k, push, v)
    assert retried >= 3, "the rule adapted on some retries"


def test_a_context_without_motion_falls_back_to_the_heuristic(screw_env):
    method = make_method("heuristic-adaptive")
    obs, _ = screw_env.reset(seed=12)
    first = method.act(obs, []).action
    still = ContextEntry(obs, first, np.eye(4)[:3], 0.0, 0.0, "displaced", np.zeros(6))
    nxt = method.act(obs, [still])
    assert "heuristic" in method.last_source and "against" not in method.last_source
    assert np.linalg.norm(nxt.action.point - first.point) >= 0.05  # away from the earlier support
