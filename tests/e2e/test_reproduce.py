"""A stored evaluation re-run on this install: the same episodes come back bit for bit, and a
stored episode that is not what this install makes is counted."""
from __future__ import annotations

from pathlib import Path

import pandas as pd
import pytest

from a3d_bench.eval.reproduce import reproduce_cell
from a3d_bench.eval.staleness import stale_folders
from a3d_bench.eval.runner import EvalConfig, evaluate
from a3d_bench.results.cell import seal


def test_a_cell_reproduces_and_a_changed_episode_is_found(tmp_path):
    out = tmp_path / "push-train-heuristic"
    evaluate(EvalConfig("push", "heuristic", "train", episodes=2, rounds=2, seed=5), out=out, progress=False)
    r = reproduce_cell(out, episodes=2)
    assert r["reproduces"] and r["episodes"] == 2 and r["success_equal"] == r["max_translation_equal"] == 2
    assert r["stored_environment"]["sapien"], "the install the cell was made with is shown"
    for name in ("episodes.parquet", "episodes.csv"):  # as a cell made where the base moved 1 um more
        path = out / name
        if path.exists():
            df = pd.read_parquet(path) if name.endswith(".parquet") else pd.read_csv(path)
            first = (df["round"] == 0) & (df["episode"] == 1)
            df.loc[first, "max_translation"] += 1e-6
            df.to_parquet(path) if name.endswith(".parquet") else df.to_csv(path, index=False)
    seal(out)  # as that install would have sealed it
    r = reproduce_cell(out, episodes=2)
    assert not r["reproduces"] and r["max_translation_equal"] == 1 and r["success_equal"] == 2


def test_a_cell_of_benchmark_0x_is_not_rerun_here_and_says_where():
    """The frozen record (leaderboard/v0.3/) re-runs at the git tag benchmark-0.4, not at benchmark
    1.0: a re-run here would measure other physics and furniture, so it is refused by name."""
    cells = Path(__file__).resolve().parents[2] / "leaderboard" / "v0.3" / "cells"
    for name in ("screw-train-random", "pickup-train-heuristic"):
        with pytest.raises(ValueError, match=r"benchmark 0\.[34] .*benchmark 1\.0 in this install.*benchmark-0\.4"):
            reproduce_cell(cells / name, episodes=1)


# the committed benchmark-1.0 cells (leaderboard/v1.0/cells), the first episode of each method row and
# task: a change that silently moves the published table fails here (issue 40 item 8); a change that
# moves results on purpose re-runs the cells or bumps the benchmark version (docs/design.md). A stale
# cell (made with another config or revision than runs now: `report` marks it, `benchmark
# --rerun-stale` replaces it) is not what the code runs, so it is not sampled: it is being re-run.
V10_CELLS = Path(__file__).resolve().parents[2] / "leaderboard" / "v1.0" / "cells"
V10_STALE = {Path(f).name for f in stale_folders(V10_CELLS)} if V10_CELLS.exists() else set()
V10_SAMPLE = sorted({p.name.split("-", 2)[2]: p for p in sorted(V10_CELLS.glob("*-train-*"))
                     if (p / "cell-manifest.json").exists() and p.name not in V10_STALE}.values()) \
    if V10_CELLS.exists() else []


@pytest.mark.parametrize("cell", V10_SAMPLE, ids=[p.name for p in V10_SAMPLE])
def test_the_published_cells_reproduce_bit_for_bit(cell):
    r = reproduce_cell(cell, episodes=1)
    assert r["reproduces"], r
