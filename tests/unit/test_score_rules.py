"""The score rule's numbers and boundaries, per task (tasks/attempt.py score_attempt, docs/protocol.md
"An episode"): pure, no simulator. Each test says which rule it pins; each fails on the mutation
named in it (a changed threshold of any task, `<=` -> `<`, `>=` -> `>`)."""
from __future__ import annotations

import numpy as np
import pytest

from a3d_bench.tasks import ENV_CLASSES
from a3d_bench.tasks.attempt import AttemptResult, score_attempt

STILL = np.array([0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0])  # the base's pose, unchanged over the attempt
# docs/protocol.md: past 2 cm or 5 deg (pick-up: 3 cm or 8 deg) the base is displaced; >= 95 % of the
# operation is success
DOCUMENTED = {"screw": (0.02, 5.0), "push": (0.02, 5.0), "pull": (0.02, 5.0), "pickup": (0.03, 8.0)}
GOAL_TOLERANCE = 0.05


def _score(task: str, progress: float, max_t: float, max_r: float) -> AttemptResult:
    cfg = ENV_CLASSES[task].default_config
    return score_attempt(AttemptResult(True, "ok", max_translation=max_t, max_rotation=max_r), STILL, STILL,
                         progress, cfg)


@pytest.mark.parametrize("task", sorted(DOCUMENTED))
def test_every_tasks_thresholds_are_the_documented_ones(task):
    """Rule: each task's motion thresholds and goal tolerance are docs/protocol.md's (mutation: any
    task's max_translation / max_rotation / goal_tolerance changed)."""
    cfg = ENV_CLASSES[task].default_config
    assert (cfg.max_translation, cfg.max_rotation) == DOCUMENTED[task]
    assert cfg.goal_tolerance == GOAL_TOLERANCE


@pytest.mark.parametrize("task", sorted(DOCUMENTED))
def test_just_inside_each_threshold_succeeds_and_just_past_fails(task):
    """Rule: a motion at the threshold is still within it, any motion past it is not, for every
    task (mutations: a threshold changed; `<=` -> `<` in the motion test)."""
    t, r = DOCUMENTED[task]
    eps = 1e-9
    assert _score(task, 1.0, t, 0.0).success            # exactly at the translation limit: within
    assert _score(task, 1.0, 0.0, r).success            # exactly at the rotation limit: within
    assert _score(task, 1.0, t - eps, r - eps).success  # just inside both
    past_t, past_r = _score(task, 1.0, t + eps, 0.0), _score(task, 1.0, 0.0, r + eps)
    assert not past_t.success and not past_r.success
    assert past_t.reason == past_r.reason == "goal_missed"  # valid, reached, but moved too much
    # the reward's motion term is 1 at the threshold (g_d = motion / threshold)
    cfg = ENV_CLASSES[task].default_config
    assert _score(task, 1.0, t, 0.0).reward == pytest.approx(max(0.0, 1 - cfg.reward_alpha))


@pytest.mark.parametrize("task", sorted(DOCUMENTED))
def test_goal_completion_at_its_tolerance_succeeds(task):
    """Rule: completing exactly 1 - tolerance of the operation is success, anything less is not
    (mutation: `>=` -> `>` in the goal test, or another tolerance)."""
    at = 1.0 - GOAL_TOLERANCE
    assert _score(task, at, 0.0, 0.0).success
    short = _score(task, at - 1e-9, 0.0, 0.0)
    assert not short.success and short.reason == "goal_missed"
    assert _score(task, 1.7, 0.0, 0.0).goal_completion == 1.0  # progress past the goal counts as the goal


def test_an_invalid_attempt_is_never_a_success_even_within_everything():
    """Rule: success needs a valid attempt (mutation: `res.valid and` dropped)."""
    cfg = ENV_CLASSES["push"].default_config
    res = score_attempt(AttemptResult(False, "collision"), STILL, STILL, 1.0, cfg)
    assert not res.success and res.reward == 0.0 and res.reason == "collision"


def test_the_attempts_motion_and_reward_follow_the_formula():
    """Rule: m, motion, translation and rotation are the base's start -> end transform; r = clip(1 -
    (alpha g_d + beta g_c), 0, 1) with g_d = max(t / t_max, r / r_max) and g_c = 1 - completion
    (mutations: any term, sign or clip bound of the formula, a motion field left unset)."""
    import math

    cfg = ENV_CLASSES["push"].default_config.with_(reward_alpha=0.5, reward_beta=2.0)
    a = math.radians(3.0)
    end = np.array([0.003, -0.004, 0.0, math.cos(a / 2), 0.0, 0.0, math.sin(a / 2)])  # 5 mm, 3 deg about z
    start = STILL.copy()
    start[:3] = [0.1, 0.2, 0.3]
    end[:3] += start[:3]
    res = score_attempt(AttemptResult(True, "ok", max_translation=0.01, max_rotation=4.0), start, end, 0.8, cfg)
    assert res.translation == pytest.approx(0.005) and res.rotation == pytest.approx(3.0)
    assert np.allclose(res.motion[:3], [0.003, -0.004, 0.0]) and np.allclose(res.motion[3:], [0, 0, a])
    assert np.allclose(res.m[:, 3], [0.003, -0.004, 0.0], atol=1e-12)
    g_d = max(0.01 / cfg.max_translation, 4.0 / cfg.max_rotation)  # 0.5 vs 0.8
    assert res.reward == pytest.approx(1 - (0.5 * g_d + 2.0 * 0.2))
    assert res.reason == "goal_missed" and not res.success
    hi = score_attempt(AttemptResult(True, "ok"), STILL, STILL, 1.0, ENV_CLASSES["push"].default_config)
    assert hi.reward == 1.0 and hi.reason == "ok"
    lo = score_attempt(AttemptResult(True, "ok", max_translation=0.5), STILL, STILL, 0.0, cfg)
    assert lo.reward == 0.0  # clipped at 0
    neg = score_attempt(AttemptResult(True, "ok"), STILL, STILL, -0.3, cfg)
    assert neg.goal_completion == 0.0 and neg.reward == 0.0  # completion clipped at 0, so g_c = 1
    bad = score_attempt(AttemptResult(False, "off_part"), STILL, STILL, 1.0, cfg)
    assert bad.reason == "off_part" and bad.reward == 0.0  # an invalid attempt keeps its reason
    # a valid attempt that stopped for another reason keeps it (only "ok" becomes goal_missed)
    kept = score_attempt(AttemptResult(True, "displaced", max_translation=0.05), STILL, STILL, 0.4, cfg)
    assert kept.reason == "displaced"


def test_an_attempts_stored_row_holds_every_field_but_the_trace():
    """The row an attempt adds to attempts.csv (AttemptResult.summary): every scored field, `m` and
    the motion flattened, the recording-only trace left out; equality compares field by field."""
    res = AttemptResult(True, "ok", max_translation=0.004, max_rotation=1.0, contact_force=2.5, contact_with="seat")
    start = STILL.copy()
    end = STILL.copy()
    end[:3] = [0.003, 0.0, 0.0]
    score_attempt(res, start, end, 0.97, ENV_CLASSES["push"].default_config)
    res.trace = np.ones((5, 4))
    row = res.summary()
    assert set(row) == {"valid", "reason", "success", "goal_completion", "translation", "rotation", "yaw",
                        "max_translation", "max_rotation", "m", "motion", "reward", "contact_force",
                        "contact_with", "sim_time"}
    assert row["m"] == [1.0, 0.0, 0.0, 0.003, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0]
    assert row["motion"] == pytest.approx([0.003, 0.0, 0.0, 0.0, 0.0, 0.0])
    assert row["success"] is True and row["translation"] == pytest.approx(0.003)
    assert row["contact_with"] == "seat" and row["contact_force"] == 2.5
    twin = AttemptResult(**{k: v for k, v in res.__dict__.items()})
    twin.trace = np.zeros((0, 4))  # the trace is not compared
    assert twin == res
    twin.m = res.m.copy()
    twin.m[0, 3] = 0.004
    assert twin != res and res != row
