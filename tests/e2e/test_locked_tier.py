"""The locked test tier (eval/locked_tier.py): everything but a final run refuses it, a final run
writes its ledger line before any cell runs, and a second final run of a method on the same
checkpoints needs a reason that the ledger keeps."""
from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

from a3d_bench.eval.benchmark import BenchmarkConfig, run_final
from a3d_bench.eval.locked_tier import TestTierLocked, final_runs, open_final_run, read_ledger
from a3d_bench.eval.runner import EvalConfig, evaluate

CLI = [sys.executable, "-m", "a3d_bench.cli"]
ROOT = Path(__file__).resolve().parents[2]


def _cli(*args, cwd=None):
    return subprocess.run(CLI + list(args), capture_output=True, text=True, cwd=cwd)


@pytest.mark.parametrize("args", [
    ["evaluate", "--method", "random", "--task", "screw", "--split", "test", "--episodes", "1", "--rounds", "1"],
    ["benchmark", "--methods", "random", "--tasks", "screw", "--splits", "train,test", "--episodes", "1"],
    ["generate", "--task", "push", "--split", "test", "--samples", "2"],
])
def test_the_test_tier_is_refused_outside_a_final_run(args, tmp_path):
    r = _cli(*args, "--out", str(tmp_path / "out"))
    assert r.returncode == 2 and "test tier is locked" in r.stderr, (r.stdout, r.stderr)
    assert not (tmp_path / "out").exists(), "nothing is written"


def test_the_library_and_the_other_users_refuse_it_too(tmp_path):
    with pytest.raises(TestTierLocked, match="final run that the ledger records"):
        evaluate(EvalConfig("screw", "random", "test", episodes=1, rounds=1), out=tmp_path / "x", progress=False)
    assert not (tmp_path / "x").exists()
    from a3d_bench.workflows.adapt import AdaptConfig

    with pytest.raises(TestTierLocked, match="online adaptation"):
        AdaptConfig("ck.pt", "data", str(tmp_path / "a"), split="test")
    r = subprocess.run([sys.executable, str(ROOT / "probes" / "probe_paired_supports.py"), "--split", "test"],
                       capture_output=True, text=True)
    assert r.returncode == 2 and "a probe on the test tier is refused" in r.stderr
    assert "Traceback" not in r.stderr, "a refusal, not a crash"
    # adopting a stored test cell for another method is a new measurement on the locked tier
    from a3d_bench.eval.reproduce import adopt_cell

    with pytest.raises(TestTierLocked, match="adopting a cell"):
        adopt_cell(ROOT / "leaderboard" / "v0.3" / "cells" / "screw-test-random", "heuristic", tmp_path / "c",
                   episodes=1)


def test_a_final_run_writes_its_ledger_line_first_and_a_second_needs_a_reason(tmp_path):
    ledger, out = tmp_path / "ledger.jsonl", tmp_path / "final"
    args = ["benchmark", "--final", "--methods", "none", "--tasks", "screw", "--episodes", "1", "--rounds", "1",
            "--workers", "1", "--out", str(out), "--ledger", str(ledger), "--quiet"]
    r = _cli(*args)
    assert r.returncode == 2 and "--requested-by" in r.stderr and not ledger.exists()
    r = _cli(*args, "--requested-by", "the test suite", "--reason", "the lock's test")
    assert r.returncode == 0, r.stderr
    (line,) = read_ledger(ledger)
    assert line["method"] == "none" and line["cells"] == ["screw-test-none"] and line["requested_by"] == "the test suite"
    assert line["reason"] == "the lock's test" and line["revisions"] == {"screw": 1} and line["code"]["commit"]
    assert line["checkpoints"] == {"screw": None} and line["source"]["package"] == "a3d_bench"
    config = json.loads((out / "screw-test-none" / "config.json").read_text())
    assert config["final_run"] == line["run_id"] and (out / "screw-test-none" / "cell-manifest.json").exists()
    assert line["out"] == "final" and str(tmp_path) not in ledger.read_text(), "no machine path in the ledger"

    r = _cli(*args, "--requested-by", "the test suite", "--reason", "again")
    assert r.returncode == 2 and "had its final run on these checkpoints already" in r.stderr
    assert line["run_id"] in r.stderr and len(read_ledger(ledger)) == 1
    r = _cli(*args, "--requested-by", "the test suite", "--reason", "a second look", "--again-because",
             "the first run's machine lost power")
    assert r.returncode == 0, r.stderr
    second = read_ledger(ledger)[1]
    assert second["again_because"] == "the first run's machine lost power" and second["earlier_runs"] == [line["run_id"]]
    assert final_runs(ledger) == {"none": 2}
    r = _cli("report", "--runs", str(out), "--publish", str(tmp_path / "table"), "--ledger", str(ledger))
    assert r.returncode == 0, r.stderr
    table = (tmp_path / "table" / "table1.md").read_text()
    assert "| final runs |" in table and next(ln for ln in table.splitlines() if ln.startswith("| none |")).endswith(
        "| 2 |")


def test_an_unfinished_final_run_continues_under_its_own_id(tmp_path):
    ledger, out = tmp_path / "ledger.jsonl", tmp_path / "final"
    info = {"none": {"source": {"package": "a3d_bench"}, "revisions": {"push": 1}, "checkpoints": {"push": None}}}
    first = open_final_run(info, {"none": ["push-test-none"]}, out, "me", "first", ledger=ledger)
    again = open_final_run(info, {"none": ["push-test-none"]}, out, "me", "resume", ledger=ledger,
                           unfinished={"none": True})
    assert again.run_id == first.run_id and read_ledger(ledger)[1]["continues"] == first.run_id
    assert final_runs(ledger) == {"none": 1}
    with pytest.raises(TestTierLocked, match="already"):  # finished: a second run, which needs its reason
        open_final_run(info, {"none": ["push-test-none"]}, out, "me", "more", ledger=ledger)
    other = {"none": {**info["none"], "checkpoints": {"push": "ab" * 32}}}  # another model: its own first run
    assert open_final_run(other, {"none": ["push-test-none"]}, out, "me", "new model", ledger=ledger).run_id != first.run_id
    # a final run of fewer tasks on a model already run is a second run, not a first one
    more = {"none": {"source": {}, "revisions": {"push": 1, "pull": 1}, "checkpoints": {"push": "cd" * 32, "pull": None}}}
    open_final_run(more, {"none": ["push-test-none", "pull-test-none"]}, tmp_path / "two", "me", "two", ledger=ledger)
    fewer = {"none": {"source": {}, "revisions": {"pull": 1}, "checkpoints": {"pull": None}}}
    with pytest.raises(TestTierLocked, match="already"):
        open_final_run(fewer, {"none": ["pull-test-none"]}, tmp_path / "three", "me", "pull alone", ledger=ledger)


def test_a_final_run_of_a_run_id_not_in_the_ledger_is_refused(tmp_path):
    from a3d_bench.eval.locked_tier import TierAccess

    with pytest.raises(TestTierLocked, match="not in the ledger"):
        evaluate(EvalConfig("screw", "none", "test", episodes=1, rounds=1), progress=False,
                 tier_access=TierAccess("final", "made-up", str(tmp_path / "ledger.jsonl")))
    with pytest.raises(Exception, match="test tier only"):
        BenchmarkConfig(str(tmp_path), ("none",), splits=("train",), final_run="x")
    assert callable(run_final)
