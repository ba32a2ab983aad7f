"""a3d_bench.evaluate, the library's entry point: the name a method is run and recorded under (a
registered name, a registered class, an importable class by its import path, a class of one's
own script for this process only; an instance refused), the same run and cell as the runner
behind `a3d-bench evaluate`, arguments checked before anything runs, the test tier locked."""
from __future__ import annotations

import json
from pathlib import Path

import pandas as pd
import pytest

import a3d_bench
from a3d_bench import results
from a3d_bench.eval.api import method_name
from a3d_bench.eval.locked_tier import TestTierLocked
from a3d_bench.eval.runner import EvalConfig, evaluate as run_evaluation
from a3d_bench.methods import Decision, SupportMethod
from a3d_bench.methods.heuristic import HeuristicSupport
from a3d_bench.methods.registry import MethodArgumentError, method_source, resolve
from a3d_bench.errors import ConfigError

EXAMPLE = Path(__file__).resolve().parents[2] / "docs" / "examples" / "my-support-method"


def test_the_name_a_method_runs_under(monkeypatch):
    assert method_name("heuristic") == "heuristic"
    assert method_name(HeuristicSupport) == "heuristic"  # a registered class keeps its registered name

    class Mine(HeuristicSupport):  # a script's class, subclassing a built-in: not the built-in
        pass

    name = method_name(Mine)
    assert name.endswith(":test_the_name_a_method_runs_under.<locals>.Mine") and resolve(name) is Mine
    assert method_source(name)["importable"] is False

    class Mine(HeuristicSupport):  # noqa: F811 - defined again (a notebook cell re-run): replaces it
        pass

    assert method_name(Mine) == name and resolve(name) is Mine

    monkeypatch.syspath_prepend(str(EXAMPLE))  # an importable class: recorded by its import path
    from my_support_method import FarFaceSupport

    assert method_name(FarFaceSupport) == "my_support_method:FarFaceSupport"
    assert method_source("my_support_method:FarFaceSupport")["import_path"] == "my_support_method:FarFaceSupport"

    with pytest.raises(ConfigError, match="not an instance.*method_args"):
        method_name(HeuristicSupport())
    with pytest.raises(ConfigError, match="a name .* or a SupportMethod class"):
        method_name(len)
    with pytest.raises(Exception, match="not a method class"):
        method_name(dict)


def test_arguments_and_the_locked_tier_are_checked_before_anything_runs(tmp_path):
    with pytest.raises(MethodArgumentError, match="no argument 'nosuch'"):
        a3d_bench.evaluate("random", task="push", method_args={"nosuch": 1}, out=tmp_path / "a")
    with pytest.raises(TestTierLocked):
        a3d_bench.evaluate("none", task="push", split="test", episodes=1, rounds=1, out=tmp_path / "b")
    with pytest.raises(ConfigError, match="unknown task"):
        a3d_bench.evaluate("none", task="nosuch")
    assert not list(tmp_path.iterdir())


def test_the_same_run_and_cell_as_the_runner(tmp_path):
    class Lowest(SupportMethod):  # one's own method, defined here: runs in this process
        def act(self, obs, context, env=None):
            return Decision(None)

    got = a3d_bench.evaluate(Lowest, task="push", episodes=1, rounds=1, seed=1, out=tmp_path / "api")
    summary, episodes, attempts = got
    assert isinstance(episodes, pd.DataFrame) and isinstance(attempts, pd.DataFrame) and len(episodes) == 1
    assert summary["method"] == method_name(Lowest) and summary["episodes"] == 1
    stored_episodes, _, config = results.load(tmp_path / "api")  # a sealed cell
    pd.testing.assert_frame_equal(stored_episodes, episodes, check_dtype=False)
    assert config["identity"]["method_source"]["importable"] is False
    assert json.loads((tmp_path / "api" / "summary.json").read_text()) == summary

    ref = run_evaluation(EvalConfig("push", "random", "train", episodes=1, rounds=1, seed=1), progress=False)
    mine = a3d_bench.evaluate("random", task="push", episodes=1, rounds=1, seed=1)
    assert mine.summary == ref["summary"]
    pd.testing.assert_frame_equal(mine.episodes, ref["episodes"])
    timings = [c for c in ref["attempts"] if c.endswith("_time")]  # wall-clock seconds: never equal twice
    pd.testing.assert_frame_equal(mine.attempts.drop(columns=timings), ref["attempts"].drop(columns=timings))
