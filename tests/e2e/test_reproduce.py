"""A stored evaluation re-run on this install: the same episodes come back bit for bit, and a
stored episode that is not what this install makes is counted."""
from __future__ import annotations

import pandas as pd

from a3d_bench.eval.reproduce import reproduce_cell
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


# one committed cell per method row and per task (and both splits): the published table's guard
PUBLISHED_SAMPLE = ("screw-train-random", "push-test-heuristic", "pull-train-dp3", "pickup-test-heuristic",
                    "push-train-a3d-no-topk", "pull-test-a3d-no-adapt", "screw-test-a3d")


def test_the_published_cells_reproduce_bit_for_bit():
    """Rule: the committed leaderboard re-runs exactly on this install (first episode of a sample
    covering every method row and every task): a change that silently moves the published table
    fails here (issue 40 item 8). A change that moves results on purpose re-runs the cells or bumps
    the benchmark version (docs/design.md)."""
    from pathlib import Path

    cells = Path(__file__).resolve().parents[2] / "leaderboard" / "v0.3" / "cells"
    methods, tasks = set(), set()
    for name in PUBLISHED_SAMPLE:
        r = reproduce_cell(cells / name, episodes=1)
        assert r["reproduces"], r
        task, split, method = name.split("-", 2)
        methods.add(method)
        tasks.add(task)
    assert tasks == {"screw", "push", "pull", "pickup"}
    assert methods == {"random", "heuristic", "dp3", "a3d", "a3d-no-topk", "a3d-no-adapt"}


def test_a_cell_is_adopted_only_by_a_method_that_makes_its_episodes(tmp_path):
    """`adopt_cell`: the a3d-world-frame screw cell is filed as the cell of `a3d` on the same
    (world-frame) checkpoint, passed by path, after a bit-for-bit re-run, and is then not stale; a
    method with other settings is refused before anything runs; a stored support that the method
    does not make is refused."""
    import json
    import shutil
    from pathlib import Path

    from a3d_bench.eval.benchmark import stale_folders
    from a3d_bench.eval.reproduce import adopt_cell

    root = Path(__file__).resolve().parents[2]
    published = root / "leaderboard" / "v0.3" / "cells" / "screw-train-a3d-world-frame"
    cell = tmp_path / "stored" / "screw-train-a3d-world-frame"
    shutil.copytree(published, cell)
    out = tmp_path / "cells"
    world = {"checkpoint": str(root / "assets" / "checkpoints" / "world-frame" / "a3d-screw.pt")}
    refused_shipped = adopt_cell(cell, "a3d", out, episodes=1)  # a3d's own screw checkpoint is another model
    assert not refused_shipped["adopted"] and "checkpoint_sha256" in refused_shipped["why"]
    r = adopt_cell(cell, "a3d", out, episodes=1, method_kwargs=world)
    assert r["reproduces"] and r["adopted"], r
    folder = out / "screw-train-a3d"
    config = json.loads((folder / "config.json").read_text())
    assert config["identity"]["eval"]["method"] == "a3d" and config["adopted"]["from"] == cell.name
    assert json.loads((folder / "summary.json").read_text())["success_mean"] == \
        json.loads((cell / "summary.json").read_text())["success_mean"]
    assert stale_folders(out) == {}

    refused = adopt_cell(cell, "a3d-no-adapt", out, episodes=1)
    assert not refused["adopted"] and refused["episodes"] == 0 and "use_context" in refused["why"]

    attempts = pd.read_parquet(cell / "attempts.parquet")
    first = attempts.index[(attempts["round"] == 0) & (attempts["episode"] == 0) & (attempts["attempt"] == 0)][0]
    p = list(attempts.at[first, "p_sp"])
    p[0] += 1e-4  # as a cell whose first support lay 0.1 mm elsewhere
    attempts.at[first, "p_sp"] = p
    attempts.to_parquet(cell / "attempts.parquet")
    seal(cell)
    shutil.rmtree(folder)
    changed = adopt_cell(cell, "a3d", out, episodes=1, method_kwargs=world)
    assert not changed["reproduces"] and not changed["adopted"] and not folder.exists()
