"""How sure the table is (results/significance.py, results/table.comparisons): Wilson intervals against their
closed form, the exact McNemar test against hand-computed binomial tails, pairing by episode seed,
and the published comparison on the committed v0.3 cells."""
from __future__ import annotations

import math
from pathlib import Path

import pandas as pd
import pytest

from a3d_bench.results.significance import PairingError, exact_mcnemar, paired_comparison, wilson_interval

CELLS = Path(__file__).resolve().parents[2] / "leaderboard" / "v0.3" / "cells"


def test_wilson_interval_matches_its_closed_form():
    k, n, z = 57, 300, 1.959963984540054
    p = k / n
    centre = (p + z * z / (2 * n)) / (1 + z * z / n)
    half = z / (1 + z * z / n) * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n))
    lo, hi = wilson_interval(k, n)
    assert lo == pytest.approx(centre - half, abs=1e-9) and hi == pytest.approx(centre + half, abs=1e-9)
    lo0, hi0 = wilson_interval(0, 30)
    assert lo0 == 0.0 and 0.10 < hi0 < 0.12  # no successes: the interval still has width
    assert all(math.isnan(v) for v in wilson_interval(0, 0))


def test_exact_mcnemar_is_the_binomial_tail_of_the_discordant_pairs():
    assert exact_mcnemar(10, 0) == pytest.approx(2 * 0.5 ** 10)
    # 7 vs 2 discordant: two-sided tail P(X <= 2) + P(X >= 7), X ~ Bin(9, 1/2)
    tail = sum(math.comb(9, i) for i in (0, 1, 2)) / 2 ** 9
    assert exact_mcnemar(7, 2) == pytest.approx(2 * tail)
    assert exact_mcnemar(0, 0) == 1.0
    assert exact_mcnemar(5, 5) == pytest.approx(1.0)


def test_pairs_are_matched_by_seed_not_by_row_order():
    a = pd.DataFrame({"seed": [1, 2, 3, 4, 5], "success": [True, True, False, True, False]})
    b = pd.DataFrame({"seed": [5, 4, 3, 2, 9], "success": [True, False, False, False, True]})  # shuffled, one unshared
    c = paired_comparison(a, b)
    assert c.pairs == 4  # seeds 2, 3, 4, 5
    assert (c.a_only, c.b_only) == (2, 1)  # a only on 2 and 4; b only on 5
    assert c.difference == pytest.approx((2 - 1) / 4)
    with pytest.raises(PairingError, match="share no episode seed"):
        paired_comparison(a, pd.DataFrame({"seed": [100], "success": [True]}))


def test_the_committed_table_compares_a3d_paired_by_seed():
    from a3d_bench.results.table import comparisons, paper_values

    values = paper_values(CELLS)
    comp = comparisons(values)
    push = comp[(comp["column"] == "push") & (comp["rival"] == "heuristic")].iloc[0]
    assert push["pairs"] == 300  # 3 rounds x 100, the same seeds for both methods
    # the success difference is exactly the discordant difference over the pairs
    assert push["difference"] == pytest.approx(100 * (push["method_only"] - push["rival_only"]) / 300)
    assert push["method_success"] == pytest.approx(values.success.loc["a3d", "push"], abs=1e-6)
    # screw: A3D's +52 points over the heuristic is far beyond chance; every column is compared to both rivals
    screw = comp[(comp["column"] == "screw") & (comp["rival"] == "heuristic")].iloc[0]
    assert screw["significant"] and screw["mcnemar_p"] < 1e-10 and screw["difference_ci"][0] > 40
    # every column with an A3D cell (all eight: pick-up 0.4's A3D is retrained) is compared to both rivals
    assert set(comp["column"]) == {"screw", "push", "pull", "pickup", "screw*", "push*", "pull*", "pickup*"}
    assert len(comp) == 16
