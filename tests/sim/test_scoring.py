"""The score rule that defines the benchmark (docs/protocol.md), computed by the env on real
attempt records: r = clip(1 - (alpha g_d + beta g_c), 0, 1), g_d = max(translation / threshold,
rotation / threshold), g_c = 1 - goal completion; success = valid and within both motion
thresholds and goal completion >= 1 - tolerance; a valid attempt short of the goal is goal_missed."""
from __future__ import annotations

import pytest

from a3d_bench.eval.runner import make_env
from a3d_bench.tasks.attempt import AttemptResult


@pytest.fixture(scope="module")
def env():
    e = make_env("push", "train", {"reward_alpha": 0.5, "reward_beta": 2.0})
    e.reset(seed=0)
    yield e.unwrapped
    e.close()


def score(u, progress_fraction, max_t, max_r, valid=True, reason="ok"):
    u.progress = progress_fraction * u.goal_amount()
    res = AttemptResult(valid, reason, max_translation=max_t, max_rotation=max_r)
    return u._score(res, u.base_pose())


@pytest.mark.parametrize("frac, max_t, max_r, success, reason", [
    (1.0, 0.010, 1.0, True, "ok"),          # goal reached, within both thresholds
    (0.96, 0.010, 1.0, True, "ok"),         # within the 5 % goal tolerance
    (0.90, 0.010, 1.0, False, "goal_missed"),
    (1.0, 0.021, 1.0, False, "goal_missed"),  # reached, but moved past 2 cm: not a success
    (1.0, 0.010, 5.5, False, "goal_missed"),
])
def test_success_needs_goal_and_both_thresholds(env, frac, max_t, max_r, success, reason):
    res = score(env, frac, max_t, max_r)
    assert res.success is success and res.reason == reason
    assert res.goal_completion == pytest.approx(min(frac, 1.0))


def test_reward_formula_with_the_configured_weights(env):
    cfg = env.cfg
    res = score(env, 0.8, 0.010, 4.0)
    g_d = max(0.010 / cfg.max_translation, 4.0 / cfg.max_rotation)  # 0.5 vs 0.8
    g_c = 1 - 0.8
    assert res.reward == pytest.approx(1 - (0.5 * g_d + 2.0 * g_c))
    assert score(env, 0.1, 0.05, 20.0).reward == 0.0  # clipped at 0
    assert score(env, 1.0, 0.0, 0.0).reward == pytest.approx(1.0)


def test_an_invalid_attempt_scores_zero_and_keeps_its_reason(env):
    res = score(env, 1.0, 0.0, 0.0, valid=False, reason="collision")
    assert not res.success and res.reward == 0.0 and res.reason == "collision"
