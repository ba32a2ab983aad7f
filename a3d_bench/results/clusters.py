"""Statistics over assemblies: a cell's success interval and two methods' paired difference by a
cluster bootstrap that resamples assemblies, not episodes (scipy.stats.bootstrap, percentile
intervals, seeded).

Why (docs/protocol.md, "Statistics"): the generalisation claim of a column is about furniture, and
a column's 300 episodes are drawn from 15-30 assemblies; episodes of one assembly share its geometry
and succeed or fail together far more than independent trials would, so an episode-level test
(the exact McNemar of significance.py, kept beside this one) is far too sure. Here the unit is the
assembly: each resample draws the column's assemblies with replacement and takes all of a drawn
assembly's episodes; a paired comparison draws the same assemblies for both methods and compares
them on the same episodes (paired by seed). The statistic is the pooled success over the drawn
episodes, the table's own number.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pandas as pd
from scipy.stats import bootstrap

RESAMPLES = 10_000
CONFIDENCE = 0.95
SEED = 0
CLUSTER = "assembly"


class ClusterError(ValueError):
    """Episode tables that cannot be bootstrapped over assemblies (no assembly column, no shared seed)."""


def _pooled(*arrays, axis=-1):
    """(sum of each success array - the next, if two) / sum of counts: arrays = (s, n) or (sa, sb, n)."""
    if len(arrays) == 2:
        s, n = arrays
        return s.sum(axis=axis) / n.sum(axis=axis)
    sa, sb, n = arrays
    return (sa.sum(axis=axis) - sb.sum(axis=axis)) / n.sum(axis=axis)


def _bootstrap(data: tuple[np.ndarray, ...], resamples: int, seed: int, confidence: float):
    """(low, high, distribution) of _pooled over `data` (per-assembly arrays) resampled together."""
    if len(data[0]) < 2:  # one assembly: nothing to resample, the interval is unknown, not zero-width
        return float("nan"), float("nan"), np.array([float(_pooled(*data))])
    res = bootstrap(data, _pooled, paired=True, vectorized=True, n_resamples=resamples, method="percentile",
                    confidence_level=confidence, random_state=np.random.default_rng(seed))
    return float(res.confidence_interval.low), float(res.confidence_interval.high), res.bootstrap_distribution


def _per_assembly(episodes: pd.DataFrame, cols: list[str]) -> pd.DataFrame:
    if CLUSTER not in episodes:
        raise ClusterError(f"the episode table has no {CLUSTER!r} column: it cannot be resampled over assemblies")
    g = episodes.groupby(CLUSTER, sort=True)
    out = g[cols].sum().astype(float)
    out["n"] = g.size().astype(float)
    return out


@dataclass(frozen=True)
class ClusterInterval:
    success: float   # pooled over the cell's episodes, fraction
    low: float
    high: float
    assemblies: int
    episodes: int


def cell_interval(episodes: pd.DataFrame, resamples: int = RESAMPLES, seed: int = SEED,
                  confidence: float = CONFIDENCE) -> ClusterInterval:
    """A cell's success with its percentile interval over resampled assemblies."""
    per = _per_assembly(episodes.assign(s=episodes["success"].astype(bool)), ["s"])
    lo, hi, _ = _bootstrap((per["s"].to_numpy(), per["n"].to_numpy()), resamples, seed, confidence)
    return ClusterInterval(float(episodes["success"].astype(bool).mean()), lo, hi, len(per), len(episodes))


@dataclass(frozen=True)
class ClusterComparison:
    """Method a against method b on the episodes both ran, resampling their shared assemblies."""

    pairs: int
    assemblies: int
    a_success: float
    b_success: float
    low: float        # interval of a - b (fractions)
    high: float
    p_value: float    # two-sided bootstrap p: twice the smaller share of resampled differences on one side of 0

    @property
    def difference(self) -> float:
        return self.a_success - self.b_success

    @property
    def significant(self) -> bool:
        """The interval leaves out 0 (a tie on every assembly has no interval: never significant)."""
        return bool(np.isfinite(self.low) and (self.low > 0 or self.high < 0))


def paired_cluster_comparison(a: pd.DataFrame, b: pd.DataFrame, key: str = "seed", resamples: int = RESAMPLES,
                              seed: int = SEED, confidence: float = CONFIDENCE) -> ClusterComparison:
    """a, b: per-episode tables (results.load's episodes) with `key`, `assembly` and `success`;
    paired by `key` (the same scene for both), the assemblies resampled together."""
    for name, t in (("first", a), ("second", b)):
        if CLUSTER not in t:
            raise ClusterError(f"the {name} episode table has no {CLUSTER!r} column")
    joined = a[[key, CLUSTER, "success"]].merge(b[[key, CLUSTER, "success"]], on=key, suffixes=("_a", "_b"))
    if joined.empty:
        raise ClusterError(f"the two cells share no episode {key}: they were not run on the same seeds")
    if (joined[f"{CLUSTER}_a"] != joined[f"{CLUSTER}_b"]).any():
        raise ClusterError(f"episodes of one {key} ran on other assemblies in the two cells: another catalog or split")
    joined = joined.rename(columns={f"{CLUSTER}_a": CLUSTER})
    joined["sa"] = joined["success_a"].astype(bool)
    joined["sb"] = joined["success_b"].astype(bool)
    per = _per_assembly(joined, ["sa", "sb"])
    data = (per["sa"].to_numpy(), per["sb"].to_numpy(), per["n"].to_numpy())
    lo, hi, dist = _bootstrap(data, resamples, seed, confidence)
    d = float(_pooled(*data))
    if np.isfinite(lo) and np.ptp(dist) > 0:
        p = float(min(1.0, 2 * min((dist <= 0).mean(), (dist >= 0).mean())))
    else:  # one assembly, or no spread at all (the methods tie, or differ by the same on every draw)
        p = 1.0 if d == 0 or not np.isfinite(lo) else 0.0
    return ClusterComparison(len(joined), len(per), float(joined["sa"].mean()), float(joined["sb"].mean()), lo, hi, p)


def format_p(p: float) -> str:
    """A bootstrap p as printed: "< 2/RESAMPLES" where no resample fell on the other side of 0."""
    return f"< {2 / RESAMPLES:g}" if p == 0 else f"{p:.3g}"


def per_type(episodes: pd.DataFrame) -> pd.Series:
    """Success per furniture type (fraction), with the mean over types (each type weighted alike)."""
    s = episodes.groupby("furniture_type")["success"].mean().astype(float)
    return pd.concat([s, pd.Series({"mean over types": float(s.mean())})])
