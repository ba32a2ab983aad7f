"""Success at other motion thresholds (results/thresholds.py): exact where the stored attempts
decide it, bounded where they cannot, equal to the stored success at the protocol's thresholds."""
from __future__ import annotations

from pathlib import Path

import pandas as pd
import pytest

from a3d_bench.results.cell import read_cell
from a3d_bench.results.thresholds import FAIL, PASS, UNKNOWN, attempt_status, episode_bounds, ranking_changes

CELLS = Path(__file__).resolve().parents[2] / "leaderboard" / "v0.3" / "cells"
CFG = {"max_translation": 0.02, "max_rotation": 5.0, "goal_tolerance": 0.05, "max_attempts": 3}


def _attempt(ep, k, mt, mr, reason="ok", valid=True, goal=1.0):
    success = valid and reason == "ok" and mt <= CFG["max_translation"] and mr <= CFG["max_rotation"] and goal >= 0.95
    return {"round": 0, "episode": ep, "attempt": k, "max_translation": mt, "max_rotation": mr, "valid": valid,
            "reason": reason, "goal_completion": goal, "success": success}


def test_attempt_status_at_stricter_and_looser_thresholds():
    a = pd.DataFrame([_attempt(0, 0, 0.012, 2.0),                      # passed with room
                      _attempt(0, 1, 0.0201, 1.0, reason="displaced"),  # stopped just over 2 cm
                      _attempt(0, 2, 0.0, 0.0, reason="collision", valid=False)])
    assert list(attempt_status(a, CFG, 1.0)) == [PASS, FAIL, FAIL]
    assert list(attempt_status(a, CFG, 0.5)) == [FAIL, FAIL, FAIL]  # 12 mm > 10 mm
    assert list(attempt_status(a, CFG, 2.0)) == [PASS, UNKNOWN, FAIL]  # it would have gone on past 2 cm
    assert list(attempt_status(a, CFG, 1.0, translation_scale=2.0)) == [PASS, UNKNOWN, FAIL]


def test_episode_bounds_exact_and_bounded():
    episodes = pd.DataFrame({"round": [0, 0, 0], "episode": [0, 1, 2]})
    a = pd.DataFrame([
        _attempt(0, 0, 0.012, 2.0),                                                   # ep 0: success at once
        _attempt(1, 0, 0.03, 1.0, reason="displaced"), _attempt(1, 1, 0.005, 1.0),      # ep 1: 2nd attempt
        _attempt(2, 0, 0.03, 1.0, reason="displaced"), _attempt(2, 1, 0.03, 1.0, reason="displaced"),
        _attempt(2, 2, 0.03, 1.0, reason="displaced")])                                 # ep 2: all three fail
    assert episode_bounds(episodes, a, CFG, 1.0) == (2 / 3, 2 / 3)
    # half: ep 0's 12 mm fails and it had attempts left (unknown); ep 1's and ep 2's first attempts cross
    # 1 cm, so they would have stopped sooner and their later attempts never ran as stored (unknown)
    assert episode_bounds(episodes, a, CFG, 0.5) == (0.0, 1.0)
    # 0.8x: ep 0's 12 mm still passes (exact); the 3 cm first attempts still cross 1.6 cm: unknown after
    assert episode_bounds(episodes, a, CFG, 0.8) == (1 / 3, 1.0)
    # 1.25x: 3 cm displacements are still over 2.5 cm: all exact
    assert episode_bounds(episodes, a, CFG, 1.25) == (2 / 3, 2 / 3)
    # 2x: ep 1's first attempt and all of ep 2 would have gone on: unknown
    assert episode_bounds(episodes, a, CFG, 2.0) == (1 / 3, 1.0)


def test_the_committed_cells_at_the_protocols_thresholds_are_their_stored_success():
    for s in sorted(CELLS.glob("*/summary.json"))[::5]:
        c = read_cell(s.parent)
        lo, hi = episode_bounds(c.episodes, c.attempts, c.config["task_config"], 1.0)
        assert lo == hi == pytest.approx(c.episodes["success"].mean()), s.parent.name


def test_push_star_at_half_the_thresholds_is_mostly_unknown():
    """At 0.5x only attempts before any crossing of the stricter thresholds are exact: the lower
    bounds fall to about the first attempts that stay within them."""
    got = {}
    for m in ("a3d", "heuristic", "dp3"):
        c = read_cell(CELLS / f"push-test-{m}")
        got[m] = tuple(round(100 * x, 1) for x in episode_bounds(c.episodes, c.attempts, c.config["task_config"], 0.5))
    assert {m: lo for m, (lo, _) in got.items()} == {"a3d": 5.0, "heuristic": 15.0, "dp3": 11.7}
    assert all(hi > 50 for _, hi in got.values())


def test_ranking_changes_name_certain_and_lower_bound_reversals():
    scales = [0.5, 1.0]
    curves = {"a": pd.DataFrame({"scale": scales, "lower": [10.0, 60.0], "upper": [20.0, 60.0]}),
              "b": pd.DataFrame({"scale": scales, "lower": [30.0, 50.0], "upper": [40.0, 50.0]}),
              "c": pd.DataFrame({"scale": scales, "lower": [15.0, 40.0], "upper": [50.0, 40.0]})}
    out = ranking_changes(curves)
    assert "b above a for certain at 0.5x" in out
    assert any(s.startswith("c above a by the lower bounds at 0.5x") for s in out)
    assert not any(s.startswith("a above") for s in out)
