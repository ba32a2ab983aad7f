"""Model selection by the protocol's rule (eval/selection.py): decided on validation (train where a
catalog has none), never on test; ties go to first-attempt success, then to the incumbent."""
from __future__ import annotations

import json

import pytest

from a3d_bench.eval.locked_tier import TestTierLocked
from a3d_bench.eval.selection import SELECTION_SEED, Contender, SelectionConfig, decide, run_selection
from a3d_bench.errors import ConfigError


def test_the_rule_and_its_ties():
    a = {"push": {"success": 0.6, "first_attempt": 0.2}, "pull": {"success": 0.4, "first_attempt": 0.2}}
    b = {"push": {"success": 0.5, "first_attempt": 0.3}, "pull": {"success": 0.5, "first_attempt": 0.3}}
    assert decide(a, b)["chosen"] == "incumbent" and decide(a, b)["decided_by"] == "mean first-attempt success (success tied)"
    assert decide({"push": {"success": 0.51, "first_attempt": 0.0}}, {"push": {"success": 0.5, "first_attempt": 0.9}})[
        "chosen"] == "candidate"
    assert decide(b, b)["chosen"] == "incumbent" and "tie on both" in decide(b, b)["decided_by"]


def test_refusals(tmp_path, monkeypatch):
    from a3d_bench.parts.catalog import CATALOG_ENV, PUBLISHED_ROOTS

    with pytest.raises(TestTierLocked, match="model selection on the test tier"):
        SelectionConfig(str(tmp_path), ("push",), Contender("random"), Contender("none"), "test")
    with pytest.raises(ConfigError, match="same method"):
        SelectionConfig(str(tmp_path), ("push",), Contender("none"), Contender("none"), "train")
    monkeypatch.setenv(CATALOG_ENV, str(PUBLISHED_ROOTS["1.1.0"]))  # benchmark 0.3's catalog: train and test only
    with pytest.raises(ConfigError, match="no validation furniture"):
        run_selection(SelectionConfig(str(tmp_path / "s"), ("push",), Contender("random"), Contender("none")),
                      progress=False)
    assert not (tmp_path / "s").exists()


def test_a_selection_runs_both_on_the_same_episodes_and_writes_its_decision(tmp_path):
    cfg = SelectionConfig(str(tmp_path / "sel"), ("push",), Contender("heuristic"), Contender("none"), "train",
                          episodes=2, workers=1)
    r = run_selection(cfg, progress=False)
    assert r["chosen"] == "candidate" and r["incumbent_mean_success"] == 0.0
    seeds = {who: json.loads((tmp_path / "sel" / who / f"push-train-{m}" / "config.json").read_text())["seeds"]
             for who, m in (("candidate", "heuristic"), ("incumbent", "none"))}
    assert seeds["candidate"] == seeds["incumbent"] and seeds["candidate"][0] == SELECTION_SEED
    md = (tmp_path / "sel" / "selection.md").read_text()
    assert "candidate chosen" in md and "| push |" in md
    assert json.loads((tmp_path / "sel" / "selection.json").read_text())["paired_over_assemblies"]["push"]["assemblies"] >= 1
