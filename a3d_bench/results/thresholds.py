"""Success recomputed at other motion thresholds from a cell's stored attempts: how much of a
ranking is the threshold's (`a3d-bench report --thresholds`, the published threshold figure).

An attempt succeeds when it is valid, reaches the goal and the base moves at most `max_translation`
and `max_rotation` (tasks/attempt.py). Every attempt stores its largest motions, so success at the
thresholds scaled by s is partly exact and partly bounded; the bounds are given, never guessed:

- s <= 1 (stricter): an attempt that ran to its end passes iff its stored motions are within the new
  thresholds (exact); one that was displaced failed and still fails. But an attempt whose motion
  crossed the new thresholds would have stopped sooner, with the base elsewhere and another context
  for the next attempt: every attempt after it is unknown. So an episode is exact up to its first
  passing attempt only while no earlier attempt crossed the new thresholds; an episode whose stored
  success no longer passes, with attempts left, would have gone on with attempts never run. Unknown
  episodes count as failures in the lower bound and as successes in the upper one.
- s > 1 (looser): a displaced attempt was stopped when it crossed the protocol's threshold; where
  its stored motion is within the new one, it would have gone on: unknown, and so is the rest of
  its episode (the next attempts would have seen another context). Attempts before it are exact.

At s = 1 both bounds are the stored success. The goal tolerance is not scaled: an attempt that is
not displaced runs until the goal is complete or its time is up, and no stored attempt of the v0.3
cells missed its goal (docs/results.md).
"""
from __future__ import annotations

import numpy as np
import pandas as pd

SCALES = (0.5, 0.625, 0.75, 0.875, 1.0, 1.25, 1.5, 1.75, 2.0)
RUN_TO_END = ("ok", "goal_missed", "arm_collision")  # valid attempts not stopped by the thresholds
PASS, FAIL, UNKNOWN = 1, 0, -1


class ThresholdError(ValueError):
    """A cell whose attempts or config lack what the recomputation needs."""


def attempt_status(attempts: pd.DataFrame, task_config: dict, scale: float,
                   translation_scale: float | None = None, rotation_scale: float | None = None) -> np.ndarray:
    """PASS / FAIL / UNKNOWN per attempt at the thresholds scaled by `scale` (or each by its own)."""
    ft = scale if translation_scale is None else translation_scale
    fr = scale if rotation_scale is None else rotation_scale
    try:
        t_lim, r_lim = ft * float(task_config["max_translation"]), fr * float(task_config["max_rotation"])
        tol = float(task_config["goal_tolerance"])
    except (KeyError, TypeError) as e:
        raise ThresholdError(f"the cell's task config lacks {e}") from None
    mt, mr = attempts["max_translation"].to_numpy(float), attempts["max_rotation"].to_numpy(float)
    valid = attempts["valid"].to_numpy(bool)
    reason = attempts["reason"].astype(str).to_numpy()
    goal = attempts["goal_completion"].to_numpy(float) >= 1.0 - tol
    within = (mt <= t_lim) & (mr <= r_lim)
    ran = valid & np.isin(reason, RUN_TO_END)
    status = np.where(ran & within & goal, PASS, FAIL)
    stopped_early = valid & (reason == "displaced") & within  # crossed a threshold that is now looser
    status = np.where(stopped_early, UNKNOWN, status)
    return status


def crossed(attempts: pd.DataFrame, task_config: dict, translation_scale: float, rotation_scale: float) -> np.ndarray:
    """(N,) bool: valid attempts whose stored motion exceeds the scaled thresholds (under stricter
    ones they would have stopped sooner, leaving the base elsewhere for the next attempt)."""
    t_lim = translation_scale * float(task_config["max_translation"])
    r_lim = rotation_scale * float(task_config["max_rotation"])
    mt, mr = attempts["max_translation"].to_numpy(float), attempts["max_rotation"].to_numpy(float)
    return attempts["valid"].to_numpy(bool) & ((mt > t_lim) | (mr > r_lim))


def episode_bounds(episodes: pd.DataFrame, attempts: pd.DataFrame, task_config: dict, scale: float,
                   **scales) -> tuple[float, float]:
    """(lower, upper) success fraction of the cell's episodes at the scaled thresholds."""
    if not len(episodes):
        raise ThresholdError("the cell has no episodes")
    max_attempts = int(task_config.get("max_attempts", 3))
    ft = scales.get("translation_scale", scale)
    fr = scales.get("rotation_scale", scale)
    a = attempts.assign(status=attempt_status(attempts, task_config, scale, **scales),
                        crossed=crossed(attempts, task_config, ft, fr) if min(ft, fr) < 1.0 else False)
    a = a.sort_values(["round", "episode", "attempt"])
    # after an attempt that crossed stricter thresholds, the stored attempts never ran as stored
    after = a.groupby(["round", "episode"], sort=False)["crossed"].transform(
        lambda x: x.shift(1, fill_value=False).cummax()).to_numpy(bool)
    a.loc[after, "status"] = UNKNOWN
    lower = upper = 0
    groups = dict(tuple(a.groupby(["round", "episode"], sort=False)))
    for key in zip(episodes["round"], episodes["episode"]):
        g = groups.get(key)
        if g is None:
            continue  # an episode without attempts cannot succeed at any threshold
        status = g["status"].to_numpy()
        known = np.flatnonzero(status != FAIL)
        if len(known) and status[known[0]] == PASS:
            lower, upper = lower + 1, upper + 1
        elif len(known):  # an attempt whose outcome is unknown comes first
            upper += 1
        elif len(g) < max_attempts and bool(g["success"].to_numpy(bool)[-1]):
            upper += 1  # cut short by a success that no longer passes: its next attempts were never run
    n = len(episodes)
    return lower / n, upper / n


def threshold_curve(episodes: pd.DataFrame, attempts: pd.DataFrame, task_config: dict,
                    scales: tuple[float, ...] = SCALES) -> pd.DataFrame:
    """One row per scale: lower and upper success (%) of the cell."""
    rows = []
    for s in scales:
        lo, hi = episode_bounds(episodes, attempts, task_config, s)
        rows.append({"scale": float(s), "lower": 100 * lo, "upper": 100 * hi})
    return pd.DataFrame(rows)


def ranking_changes(curves: dict[str, pd.DataFrame]) -> list[str]:
    """Sentences naming each pair of rows whose order at the protocol's thresholds is reversed at
    some scale: "for certain" where the bounds do not overlap, "by the lower bounds" (stricter
    scales only, where the lower bound is the exact part) where only those cross. `curves` =
    {row: threshold_curve}."""
    out = []
    names = sorted(curves)
    for i, a in enumerate(names):
        for b in names[i + 1:]:
            ca, cb = curves[a].set_index("scale"), curves[b].set_index("scale")
            if 1.0 not in ca.index or 1.0 not in cb.index:
                continue
            at1 = ca.loc[1.0, "lower"] - cb.loc[1.0, "lower"]
            if at1 == 0:
                continue
            hi, lo = (a, b) if at1 > 0 else (b, a)
            ch, cl = curves[hi].set_index("scale"), curves[lo].set_index("scale")
            shared = [s for s in ch.index if s in cl.index]
            certain = [s for s in shared if ch.loc[s, "upper"] < cl.loc[s, "lower"]]
            by_lower = [s for s in shared if s < 1.0 and s not in certain and ch.loc[s, "lower"] < cl.loc[s, "lower"]]
            if certain:
                out.append(f"{lo} above {hi} for certain at {', '.join(f'{s:g}x' for s in certain)}")
            if by_lower:
                out.append(f"{lo} above {hi} by the lower bounds at {', '.join(f'{s:g}x' for s in by_lower)} "
                           f"({hi} {ch.loc[1.0, 'lower']:.1f} vs {cl.loc[1.0, 'lower']:.1f} at 1x)")
    return out
