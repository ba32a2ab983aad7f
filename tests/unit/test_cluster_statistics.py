"""Statistics over assemblies (results/clusters.py) on synthetic cells whose answers are known, and
on the committed v0.3 cells where the episode-level test and the assembly-level one disagree."""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from a3d_bench.results.clusters import ClusterError, cell_interval, paired_cluster_comparison, per_type

CELLS = Path(__file__).resolve().parents[2] / "leaderboard" / "v0.3" / "cells"


def _cell(success_by_assembly: dict[str, list[bool]], types: dict[str, str] | None = None) -> pd.DataFrame:
    rows, seed = [], 0
    for asm, outcomes in success_by_assembly.items():
        for s in outcomes:
            rows.append({"seed": seed, "assembly": asm, "furniture_type": (types or {}).get(asm, asm.split("-")[0]),
                         "success": s})
            seed += 1
    return pd.DataFrame(rows)


def test_one_dominating_assembly_widens_the_interval_far_beyond_wilson():
    # 10 assemblies of 30 episodes: one always succeeds, nine never: pooled 10 %
    cell = _cell({f"a-{i}": [i == 0] * 30 for i in range(10)})
    k = cell_interval(cell)
    assert k.success == pytest.approx(0.1) and k.assemblies == 10 and k.episodes == 300
    # resampling assemblies: the winner is drawn 0..several times, so the interval reaches 0 and ~30 %
    assert k.low == 0.0 and k.high >= 0.29
    from a3d_bench.results.significance import wilson_interval

    lo, hi = wilson_interval(30, 300)
    assert hi - lo < 0.08 < (k.high - k.low) / 3


def test_identical_methods_differ_by_zero_and_never_significantly():
    rng = np.random.default_rng(0)
    a = _cell({f"a-{i}": list(rng.random(20) < 0.3 + 0.05 * i) for i in range(12)})
    c = paired_cluster_comparison(a, a.copy())
    assert c.difference == 0 and c.low == 0 and c.high == 0 and c.p_value == 1.0 and not c.significant


def test_a_method_that_wins_on_every_assembly_is_significant():
    rng = np.random.default_rng(1)
    base = {f"a-{i}": list(rng.random(20) < 0.2) for i in range(15)}
    worse = _cell(base)
    better = worse.copy()
    better["success"] = better["success"] | (better["seed"] % 4 == 0)  # a quarter more on every assembly
    assert (better.groupby("assembly")["success"].mean() > worse.groupby("assembly")["success"].mean()).all()
    c = paired_cluster_comparison(better, worse)
    assert c.significant and c.low > 0 and c.p_value < 0.001 and c.assemblies == 15
    r = paired_cluster_comparison(worse, better)
    assert r.significant and r.high < 0 and r.difference == pytest.approx(-c.difference)


def test_seeded_and_paired_by_seed():
    a = _cell({f"a-{i}": [i % 2 == 0] * 10 + [True] for i in range(8)})
    b = a.sample(frac=1.0, random_state=3)  # shuffled rows: pairing is by seed, not position
    b["success"] = ~b["success"]
    c1, c2 = paired_cluster_comparison(a, b), paired_cluster_comparison(a, b)
    assert c1 == c2  # the same resamples every time
    with pytest.raises(ClusterError, match="share no episode seed"):
        paired_cluster_comparison(a, b.assign(seed=b["seed"] + 1000))
    with pytest.raises(ClusterError, match="other assemblies"):
        paired_cluster_comparison(a, b.assign(assembly="x-0"))
    with pytest.raises(ClusterError, match="no 'assembly' column"):
        cell_interval(a.drop(columns="assembly"))


def test_one_assembly_has_no_interval():
    k = cell_interval(_cell({"a-0": [True, False, True]}))
    assert np.isnan(k.low) and np.isnan(k.high)
    c = paired_cluster_comparison(_cell({"a-0": [True, True]}), _cell({"a-0": [False, False]}))
    assert not c.significant and c.p_value == 1.0


def test_per_type_weighs_types_alike():
    cell = _cell({"big-0": [True] * 10, "big-1": [True] * 10, "big-2": [True] * 10, "small-0": [False] * 10})
    t = per_type(cell)
    assert t["big"] == 1.0 and t["small"] == 0.0 and t["mean over types"] == 0.5
    assert cell["success"].mean() == 0.75


def test_push_star_is_not_significant_over_assemblies_where_mcnemar_says_it_is():
    from a3d_bench.results.significance import episodes_of, paired_comparison

    a3d, heuristic = episodes_of(CELLS / "push-test-a3d"), episodes_of(CELLS / "push-test-heuristic")
    c = paired_cluster_comparison(a3d, heuristic)
    assert c.assemblies == 15 and c.difference == pytest.approx(-31 / 300)
    assert c.low == pytest.approx(-0.209, abs=0.002) and c.high == pytest.approx(0.007, abs=0.002)
    assert not c.significant
    assert paired_comparison(a3d, heuristic).significant  # episode-level: p = 0.003


def test_compare_pairs_over_assemblies_and_a_cell_against_itself_differs_by_nothing(tmp_path):
    import shutil

    from a3d_bench.results.compare import compare, to_markdown

    shutil.copytree(CELLS / "push-train-heuristic", tmp_path / "mine" / "push-train-heuristic")
    table = compare(tmp_path / "mine", CELLS, ("heuristic",))
    (row,) = table.to_dict("records")
    assert row["difference"] == 0 and row["difference_ci"] == (0.0, 0.0) and not row["significant"]
    assert row["assemblies"] == 16 and row["mcnemar_p"] == 1.0
    assert "interval over assemblies" in to_markdown(table)
