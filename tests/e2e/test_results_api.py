"""Results as typed tables (a3d_bench.results): Parquet with list columns, the CSV fallback read
back the same, many folders at once, and clear errors for folders without finished results."""
from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from a3d_bench import results
from a3d_bench.eval.runner import EvalConfig, evaluate


@pytest.fixture(scope="module")
def two_runs(tmp_path_factory):
    root = tmp_path_factory.mktemp("runs")
    for method in ("none", "random"):
        evaluate(EvalConfig("push", method, "train", episodes=2, rounds=1, seed=1), out=root / method, progress=False)
    return root


def test_load_gives_list_columns_and_matches_the_csv(two_runs):
    episodes, attempts, config = results.load(two_runs / "random")
    assert config["eval"]["method"] == "random" and len(episodes) == 2
    assert episodes["success"].dtype == bool and attempts["reward"].dtype == np.float64
    m = attempts["m"].iloc[0]
    assert isinstance(m, list) and len(m) == 12 and all(isinstance(x, float) for x in m)
    assert len(attempts["p_op"].iloc[0]) == 3 and len(attempts["rotation_matrix"].iloc[0]) == 9
    for name in ("episodes.parquet", "attempts.parquet"):
        (two_runs / "random" / name).rename(two_runs / "random" / (name + ".bak"))
    try:
        with pytest.raises(results.ResultsFolderError):  # sealed: the manifest's Parquet files are missing
            results.load(two_runs / "random")
        e2, a2, _ = results.load(two_runs / "random", verify=False)  # the CSV path of an unsealed folder
    finally:
        for name in ("episodes.parquet", "attempts.parquet"):
            (two_runs / "random" / (name + ".bak")).rename(two_runs / "random" / name)
    assert list(a2["m"]) == list(attempts["m"]) and list(a2["p_sp"]) == list(attempts["p_sp"])
    assert list(e2["success"]) == list(episodes["success"])


def test_load_many_names_each_run(two_runs):
    episodes, attempts = results.load_many(two_runs)
    assert set(episodes["run"]) == {"none", "random"} and set(episodes["method"]) == {"none", "random"}
    assert (episodes.groupby("method")["success"].mean()["none"]) == 0.0
    assert len(attempts) >= len(episodes)


def test_unfinished_or_foreign_folders_are_clear_errors(tmp_path):
    with pytest.raises(results.ResultsFolderError, match="no config.json"):
        results.load(tmp_path)
    (tmp_path / "config.json").write_text("{}")
    with pytest.raises(results.ResultsFolderError, match="--resume"):
        results.load(tmp_path)
    with pytest.raises(results.ResultsFolderError, match="no finished"):
        results.load_many(tmp_path)


def test_report_keeps_configs_apart_and_skips_foreign_summaries(tmp_path):
    from a3d_bench.results.table import results_table

    root = tmp_path / "runs"
    evaluate(EvalConfig("push", "none", "train", episodes=1, rounds=1), out=root / "a", progress=False)
    evaluate(EvalConfig("push", "none", "train", episodes=1, rounds=1, task_overrides={"support_preload": 3.0}),
             out=root / "b", progress=False)
    evaluate(EvalConfig("pull", "none", "train", episodes=1, rounds=1), out=root / "c", progress=False)
    (root / "broken").mkdir()
    (root / "broken" / "summary.json").write_text("{not json")
    (root / "foreign").mkdir()
    (root / "foreign" / "summary.json").write_text('{"accuracy": 0.9}')
    warnings: list[str] = []
    table = results_table(root, "success", warnings)
    rows = list(table.index)
    assert len(rows) == 2 and all(r.startswith("none @") for r in rows), rows  # a and b apart, c with a
    assert any("task_overrides.support_preload" in w and "separate rows" in w for w in warnings), warnings
    assert any(str(root / "broken" / "summary.json") in w for w in warnings)
    assert any(str(root / "foreign" / "summary.json") in w and "not an a3d-bench" in w for w in warnings)
    filled = table.notna().sum(axis=1).sort_values()
    assert list(filled) == [1, 2], "the default-config row holds push and pull, the override row push only"


def test_success_per_hidden_parameter_bins_every_episode(two_runs):
    from typer.testing import CliRunner

    from a3d_bench.cli import app
    from a3d_bench.results.by_hidden import BreakdownError, breakdown, to_markdown

    episodes, _ = results.load_many(two_runs)
    table = breakdown(episodes, "push", bins=3)
    params = ["rail_friction_scale", "rail_asymmetry", "mass_scale", "friction_scale"]
    assert sorted(table["parameter"].unique()) == sorted(params)
    per = table.groupby(["parameter", "method"])["episodes"].sum()
    assert (per == 2).all(), per  # each episode in exactly one bin of each parameter
    assert table[["success", "first_attempt_success"]].stack().between(0, 100).all()
    assert (table.loc[table["method"] == "none", "success"] == 0).all()
    assert (table["gain"] == table["success"] - table["first_attempt_success"]).all()
    # the bin of each episode's drawn value, recomputed from the prior's range
    row = episodes[episodes["method"] == "random"].iloc[0]
    a = row["hidden_rail_asymmetry"]
    want = "[-0.8, -0.267)" if a < -0.8 / 3 else ("[-0.267, 0.267)" if a < 0.8 / 3 else "[0.267, 0.8]")
    got = table[(table["parameter"] == "rail_asymmetry") & (table["method"] == "random")]["bin"].astype(str).tolist()
    assert want in got, (a, got)
    md = to_markdown(table)
    assert md.startswith("Train split") and "| none | random |" in md and "rail_asymmetry" in md
    with pytest.raises(BreakdownError, match="no episodes of task 'screw'.*push"):
        breakdown(episodes, "screw")
    with pytest.raises(BreakdownError, match="unknown task 'drill'"):
        breakdown(episodes, "drill")
    res = CliRunner().invoke(app, ["report", "--runs", str(two_runs), "--by-hidden"])
    assert res.exit_code == 0, res.output
    assert "## push" in res.output and "mass_scale" in res.output


def test_paired_support_probe_pairs_the_committed_cells_by_seed():
    """probes/probe_paired_supports.py pairs two stored cells' first attempts by episode seed: all 300
    of the table's push episodes pair up, every pair lands in one distance bin, and the success it
    reports per method is that cell's stored first-attempt success."""
    root = Path(__file__).parents[2]
    done = subprocess.run([sys.executable, "probes/probe_paired_supports.py", "--task", "push", "--split", "train",
                           "--a", "a3d", "--b", "heuristic"], cwd=root, capture_output=True, text=True)
    assert done.returncode == 0, done.stderr[-2000:]
    out = json.loads(done.stdout)

    def first(method):
        path = root / "leaderboard" / "v0.3" / "cells" / f"push-train-{method}" / "summary.json"
        return round(json.loads(path.read_text())["first_attempt_success"], 3)

    assert out["paired_episodes"] == 300 and sum(b["episodes"] for b in out["bins"]) == 300
    assert (out["a3d_success"], out["heuristic_success"]) == (first("a3d"), first("heuristic"))


def test_two_runs_of_one_cell_are_never_chosen_between_by_folder_name(tmp_path):
    """Issue 40 item 2: runs of one method and cell on other seeds or episode counts are two rows,
    with a warning naming the fields; two folders of the very same cell (config and seeds) are refused,
    naming both, in the table and in the paper's layout alike."""
    from a3d_bench.results.table import ReportError, paper_values, results_table

    root = tmp_path / "runs"
    evaluate(EvalConfig("push", "none", "train", episodes=2, rounds=1, seed=0), out=root / "z-seed0", progress=False)
    evaluate(EvalConfig("push", "none", "train", episodes=1, rounds=1, seed=3), out=root / "a-seed3", progress=False)
    warnings: list[str] = []
    table = results_table(root, "success", warnings)
    assert len(table.index) == 2 and all(r.startswith("none @") for r in table.index), list(table.index)
    assert any("protocol.seed" in w and "protocol.episodes" in w for w in warnings), warnings
    assert len(paper_values(root).success.dropna(how="all").index) == 2
    import shutil

    shutil.copytree(root / "z-seed0", root / "copy-of-seed0")
    for call in (lambda: results_table(root, "success"), lambda: paper_values(root)):
        with pytest.raises(ReportError, match="2 folders hold the same cell") as e:
            call()
        assert str(root / "z-seed0") in str(e.value) and str(root / "copy-of-seed0") in str(e.value)
