"""How sure a results-table comparison is: each cell's 95 % Wilson interval over its pooled
episodes, and two methods on one column compared paired by episode seed with the exact McNemar
test (a two-sided binomial test on the discordant pairs: episodes only one of the two solved).

Why paired and exact (docs/design.md, "How sure a comparison is"): every method of a column runs
the same episode seeds, so the scene, the furniture and the hidden parameters of episode i are the
same for both; the discordant pairs carry all the evidence about which is better, and with 300
episodes of which often only a few dozen are discordant, the exact binomial test is the right
size where a normal approximation is not. The rounds' spread (the table's "± std") says how much a
100-episode round moves; it is not a test.
"""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import pandas as pd
from scipy.stats import binomtest

CONFIDENCE = 0.95
ALPHA = 0.05


class PairingError(ValueError):
    """Two cells that cannot be paired (no shared episode seed)."""


def wilson_interval(successes: int, n: int, confidence: float = CONFIDENCE) -> tuple[float, float]:
    """The Wilson score interval of a success rate (fractions in [0, 1]); (nan, nan) for n = 0."""
    if n == 0:
        return float("nan"), float("nan")
    ci = binomtest(int(successes), int(n)).proportion_ci(confidence_level=confidence, method="wilson")
    return float(ci.low), float(ci.high)


@dataclass(frozen=True)
class PairedComparison:
    """Method a against method b on the episodes both ran (paired by seed)."""

    pairs: int
    a_success: float    # fraction of the paired episodes a solved
    b_success: float
    a_only: int         # discordant pairs: a solved, b did not
    b_only: int
    p_value: float      # exact McNemar (two-sided)

    @property
    def difference(self) -> float:
        return self.a_success - self.b_success

    @property
    def significant(self) -> bool:
        return self.p_value < ALPHA


def exact_mcnemar(a_only: int, b_only: int) -> float:
    """Two-sided exact McNemar p-value from the discordant counts (1.0 when there are none)."""
    n = int(a_only) + int(b_only)
    return 1.0 if n == 0 else float(binomtest(int(a_only), n, 0.5).pvalue)


def paired_comparison(a: pd.DataFrame, b: pd.DataFrame, key: str = "seed", outcome: str = "success") -> PairedComparison:
    """a, b: per-episode tables (results.load's episodes) with `key` and a boolean `outcome`."""
    joined = a[[key, outcome]].merge(b[[key, outcome]], on=key, suffixes=("_a", "_b"))
    if joined.empty:
        raise PairingError(f"the two cells share no episode {key}: they were not run on the same seeds")
    sa, sb = joined[f"{outcome}_a"].astype(bool), joined[f"{outcome}_b"].astype(bool)
    a_only, b_only = int((sa & ~sb).sum()), int((~sa & sb).sum())
    return PairedComparison(len(joined), float(sa.mean()), float(sb.mean()), a_only, b_only,
                            exact_mcnemar(a_only, b_only))


def episodes_of(folder: str | Path) -> pd.DataFrame:
    """A cell's episode rows, its files and summary checked first (results/cell.read_cell)."""
    from .cell import read_cell

    return read_cell(folder).episodes
