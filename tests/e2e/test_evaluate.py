"""`evaluate` end to end at small size: results on disk, summary, the Rerun recording read back, report."""
from __future__ import annotations

import pytest

import json
import subprocess
import sys
from pathlib import Path

import pandas as pd
from typer.testing import CliRunner

from a3d_bench.cli import app
from a3d_bench.eval.protocol import run_episode
from a3d_bench.eval.runner import EvalConfig, evaluate, make_env
from a3d_bench.methods import make_method
from a3d_bench.results.table import results_table

RERUN = Path(sys.executable).with_name("rerun")


def test_evaluate_writes_results_and_rerun(tmp_path):
    out, rrd = tmp_path / "res", tmp_path / "run.rrd"
    res = runner_invoke(["evaluate", "--method", "heuristic", "--task", "push", "--split", "train", "--episodes", "2",
                         "--rounds", "2", "--seed", "5", "--out", str(out), "--rerun", str(rrd), "--quiet"])
    assert res.exit_code == 0, res.output
    assert "success" in res.output and str(rrd) in res.output
    cfg = json.loads((out / "config.json").read_text())
    assert cfg["eval"]["method"] == "heuristic" and len(cfg["seeds"]) == 4
    assert cfg["task_config"]["support_stiffness"] == 1e4
    from importlib.metadata import version

    # the packages it ran on, so that a number that moved with an upgrade can be traced
    assert cfg["environment"]["sapien"] == version("sapien") and cfg["environment"]["torch"] == version("torch")
    assert "environment" not in cfg["identity"], "a package upgrade is recorded, it does not make a cell stale"
    eps = pd.read_csv(out / "episodes.csv")
    att = pd.read_csv(out / "attempts.csv")
    assert len(eps) == 4 and set(eps["round"]) == {0, 1}
    assert len(att) >= 4 and {"m", "reward", "max_translation", "p_sp", "episode_seed"} <= set(att.columns)
    assert all(len(json.loads(m)) == 12 for m in att["m"])
    summary = json.loads((out / "summary.json").read_text())
    assert 0.0 <= summary["success_mean"] <= 1.0 and summary["episodes"] == 4

    env = {"RERUN_ANALYTICS": "0", "PATH": str(RERUN.parent)}
    verify = subprocess.run([str(RERUN), "rrd", "verify", str(rrd)], capture_output=True, text=True, env=env)
    assert verify.returncode == 0, verify.stderr
    printed = subprocess.run([str(RERUN), "rrd", "print", str(rrd)], capture_output=True, text=True, env=env).stdout
    for entity in ("/world/parts/base", "/world/parts/operated", "/world/p_op", "/world/support/point",
                   "/world/support/direction", "/world/displacement", "/world/tool_arm", "/status",
                   "/metrics/success", "/displacement/attempt-0/translation_cm", "/displacement/attempt-0/goal"):
        assert f"- {entity} -" in printed, entity
    # the default blueprint travels in the file: its views by name and origin, and Z-up spaces
    from a3d_bench.viz.rerun_log import VIEW_NAMES

    full = subprocess.run([str(RERUN), "rrd", "print", "-vvv", str(rrd)], capture_output=True, text=True,
                          env=env).stdout
    import re

    views = {(m[0], m[1], m[2]) for m in re.findall(r"\[(3D|TimeSeries|TextLog)\]\s*┆\s*\[([^\]]+)\]\s*┆\s*\[([^\]]+)\]", full)}
    assert views == {("3D", VIEW_NAMES["scene"], "world"), ("3D", VIEW_NAMES["before"], "affordance/before"),
                     ("3D", VIEW_NAMES["after"], "affordance/after"),
                     ("TimeSeries", VIEW_NAMES["displacement"], "displacement"),
                     ("TextLog", VIEW_NAMES["status"], "status")}, views
    assert "ViewCoordinates" in full and "- /world -" in printed
    # `a3d-bench view` finds a run's recording from its results folder
    shown = runner_invoke(["view", str(out), "--dry-run"])
    assert shown.exit_code == 0 and shown.output.strip().endswith(str(rrd.resolve())), shown.output
    assert "--serve-web" in runner_invoke(["view", str(rrd), "--web", "--dry-run"]).output
    (tmp_path / "empty").mkdir()
    missing = runner_invoke(["view", str(tmp_path / "empty")])
    assert missing.exit_code == 2 and "no Rerun recording" in missing.output

    # a stored episode re-runs exactly from its seed
    row = att.iloc[0]
    env_ = make_env("push", "train")
    try:
        again = run_episode(env_, make_method("heuristic"), int(row["episode_seed"]))
    finally:
        env_.close()
    assert abs(again.attempts[0].result.max_translation - row["max_translation"]) < 1e-9
    assert again.attempts[0].result.reason == row["reason"]

    table = results_table(tmp_path)
    assert ("train", "push") in table.columns and "heuristic" in table.index
    summary = json.loads((out / "summary.json").read_text())
    res = runner_invoke(["report", "--runs", str(tmp_path), "--metric", "mean_attempts", "--out", str(tmp_path / "t.md")])
    assert res.exit_code == 0, res.output
    assert f"| heuristic | {summary['mean_attempts']:.2f} (n={summary['episodes']}) |" in (tmp_path / "t.md").read_text()
    res = runner_invoke(["report", "--runs", str(tmp_path), "--metric", "first_try"])
    assert res.exit_code == 2 and "unknown metric 'first_try'" in res.output and "first_attempt_success" in res.output


def test_evaluate_bad_input_is_a_clear_error():
    res = runner_invoke(["evaluate", "--method", "nope", "--task", "screw", "--episodes", "1"])
    assert res.exit_code == 2 and "unknown method 'nope'" in res.output and "heuristic" in res.output
    res = runner_invoke(["evaluate", "--method", "random", "--task", "drill", "--episodes", "1"])
    assert res.exit_code == 2 and "valid: screw, push, pull, pickup" in res.output
    res = runner_invoke(["evaluate", "--method", "random", "--split", "val", "--episodes", "1"])
    assert res.exit_code == 2 and "valid: train, validation, test" in res.output
    res = runner_invoke(["evaluate", "--method", "random", "--episodes", "1", "--set", "support_presload=3"])
    assert res.exit_code == 2 and "support_preload" in res.output
    for bad, words in (("support_preload=NaN", ("support_preload", "finite", "nan")),
                       ("support_preload=abc", ("support_preload", "finite", "'abc'")),
                       ("camera_width=100.5", ("camera_width", "whole number", "100.5")),
                       ("tool_arm_collisions=yes", ("tool_arm_collisions", "true or false"))):
        res = runner_invoke(["evaluate", "--method", "random", "--episodes", "1", "--set", bad])
        assert res.exit_code == 2 and all(w in res.output for w in words), (bad, res.output)
    for method, arg, words in (("heuristic", "avoid_radius=abc", ("avoid_radius", "finite number", "'abc'")),
                               ("heuristic", "avoid_radus=0.1", ("avoid_radus", "accepted", "avoid_radius=0.05")),
                               ("random", "max_tilt=NaN", ("max_tilt", "finite number")),
                               ("a3d", "top_k=2.5", ("top_k", "whole number"))):
        res = runner_invoke(["evaluate", "--method", method, "--episodes", "1", "--method-arg", arg])
        assert res.exit_code == 2 and all(w in res.output for w in words), (arg, res.output)


def test_method_arguments_are_checked_against_their_declared_types():
    from a3d_bench.methods import make_method
    from a3d_bench.methods.registry import MethodArgumentError

    assert make_method("random", seed=3, max_tilt=10).max_tilt == 10  # an int is a number
    assert make_method("a3d", top_k=None).top_k is None
    for name, kw in (("random", {"max_tilt": float("inf")}), ("oracle", {"n_random": 1.5}),
                     ("none", {"seeds": 1}), ("hybrid", {"random_weight": "half"}),
                     ("hybrid", {"random_weight": 1.5}), ("random", {"max_tilt": -5}), ("a3d", {"top_k": 0})):
        with pytest.raises(MethodArgumentError, match=next(iter(kw))):
            make_method(name, **kw)


def test_library_api_matches_the_cli(tmp_path):
    """The CLI is a thin layer: the same config through `evaluate()` and through `a3d-bench
    evaluate` stores the same tables and the same summary, and the CLI prints that summary."""
    from a3d_bench.eval.runner import format_summary

    cfg = EvalConfig("push", "heuristic", "train", episodes=2, rounds=1, seed=3, task_overrides={"max_attempts": 2})
    lib = evaluate(cfg, out=tmp_path / "lib", progress=False)
    res = runner_invoke(["evaluate", "--method", "heuristic", "--task", "push", "--split", "train", "--episodes", "2",
                         "--rounds", "1", "--seed", "3", "--set", "max_attempts=2", "--out", str(tmp_path / "cli"),
                         "--quiet"])
    assert res.exit_code == 0, res.output
    cli = json.loads((tmp_path / "cli" / "summary.json").read_text())
    assert cli == json.loads((tmp_path / "lib" / "summary.json").read_text())
    assert {k: v for k, v in lib["summary"].items() if k in cli} == {k: cli[k] for k in lib["summary"] if k in cli}
    assert format_summary(lib["summary"]).splitlines()[0] in res.output
    for table in ("episodes.csv", "attempts.csv"):
        a, b = (pd.read_csv(tmp_path / d / table) for d in ("lib", "cli"))
        volatile = [c for c in ("method_time",) if c in a]
        pd.testing.assert_frame_equal(a.drop(columns=volatile), b.drop(columns=volatile))


def runner_invoke(args):
    return CliRunner().invoke(app, args)
