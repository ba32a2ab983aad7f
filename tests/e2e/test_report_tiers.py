"""The report keeps the tiers apart: a validation cell beside a train cell of the same method and
task lands in its own column (task†), never in the train column, and the paper's table shows only
train and test."""
from __future__ import annotations

from pathlib import Path

from a3d_bench.eval.runner import EvalConfig, evaluate
from a3d_bench.results.formats import success_markdown, validation_markdown
from a3d_bench.results.table import COLUMNS, paper_values, results_table, to_markdown


def test_validation_cells_have_their_own_columns(tmp_path):
    for split, seed in (("train", 0), ("validation", 0)):
        evaluate(EvalConfig("push", "random", split, episodes=2, rounds=1, seed=seed),
                 out=tmp_path / f"push-{split}-random", progress=False)
    values = paper_values(tmp_path)
    folders = {col: Path(f).name for (row, col), f in values.folders.items() if row == "random"}
    assert folders == {"push": "push-train-random", "push†": "push-validation-random"}
    assert values.columns() == COLUMNS + ["push†"]
    assert "push†" not in success_markdown(values)  # the paper's layout: train and test only
    md = to_markdown(results_table(tmp_path))
    assert "| method | push | push† |" in md and "† = validation tier" in md
    # the selection tier's own table: train beside validation, each cell from its own folder
    val = validation_markdown(values)
    assert "| method | screw | push | pull | pickup | screw† | push† | pull† | pickup† |" in val
    row = [c.strip(" *") for c in val.split("| random |")[1].split("\n")[0].split(" | ")]
    train, validation = (values.success.loc["random", c] for c in ("push", "push†"))
    assert row[1].startswith(f"{train:.1f}") and row[5].startswith(f"{validation:.1f}")
    assert row[0].strip() == "not run" and "*" not in val.split("\n\n")[1].split("\n")[0]
