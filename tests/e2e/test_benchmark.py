"""`a3d-bench benchmark` and the published table: cells run on two worker processes with real
physics, finished cells are skipped, a killed run resumes, a method that cannot run is marked
"not run" with its reason, and `report --publish` writes the paper's table (Markdown, CSV,
LaTeX, PNG) from what was stored."""
from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from a3d_bench.eval.benchmark import BenchmarkConfig, cell_state, parse_methods, run_benchmark, stale_folders
from a3d_bench.faults import KILL_AFTER_ENV
from a3d_bench.results.table import COLUMNS, paper_values
from a3d_bench.results.formats import TABLE_FILES, publish, success_markdown
from a3d_bench.errors import ConfigError
from a3d_bench.results.cell import seal

from helpers import alive

CLI = [sys.executable, "-m", "a3d_bench.cli"]


@pytest.fixture
def no_llm_endpoint(tmp_path, monkeypatch):
    for k in ("A3D_LLM_BASE_URL", "A3D_LLM_MODEL", "A3D_LLM_API_KEY"):
        monkeypatch.delenv(k, raising=False)
    monkeypatch.setenv("A3D_LLM_CONFIG", str(tmp_path / "no-llm.json"))


@pytest.fixture(scope="module")
def bench(tmp_path_factory):
    """none, random and llm (no endpoint) on screw/train, 2 rounds x 2 episodes, 2 workers."""
    out = tmp_path_factory.mktemp("bench")
    env = {k: v for k, v in os.environ.items() if not k.startswith("A3D_LLM_")}
    env["A3D_LLM_CONFIG"] = str(out / "no-llm.json")
    args = ["benchmark", "--methods", "none,random,llm", "--tasks", "screw", "--splits", "train", "--episodes", "2",
            "--rounds", "2", "--workers", "2", "--out", str(out), "--quiet"]
    p = subprocess.run(CLI + args, capture_output=True, text=True, env=env)
    assert p.returncode == 0, p.stderr[-2000:]
    return out, args, env, p.stdout


def test_cells_run_and_a_method_without_its_endpoint_is_not_run(bench):
    out, _, _, stdout = bench
    for m in ("none", "random"):
        s = json.loads((out / f"screw-train-{m}" / "summary.json").read_text())
        assert s["episodes"] == 4 and s["rounds"] == 2
    assert json.loads((out / "screw-train-none" / "summary.json").read_text())["success_mean"] == 0.0
    reason = json.loads((out / "screw-train-llm" / "not_run.json").read_text())["reason"]
    assert "A3D_LLM_BASE_URL" in reason
    assert not (out / "screw-train-llm" / "config.json").exists(), "a cell that cannot run writes no results"
    assert "screw-train-llm" in stdout and "not run" in stdout


def test_the_run_record_names_the_ledger_repo_relative(bench):
    """benchmark.json sits beside published cells: it names the committed ledger as
    leaderboard/..., never this machine's absolute path."""
    out, _, _, _ = bench
    ledger = json.loads((out / "benchmark.json").read_text())["ledger"]
    assert ledger and not Path(ledger).is_absolute(), ledger
    assert ledger.startswith("leaderboard/"), ledger


def test_a_second_run_skips_finished_cells(bench):
    out, args, env, _ = bench
    summary = out / "screw-train-random" / "summary.json"
    before = summary.stat().st_mtime_ns
    p = subprocess.run(CLI + args, capture_output=True, text=True, env=env)
    assert p.returncode == 0, p.stderr[-2000:]
    assert summary.stat().st_mtime_ns == before
    assert "done" in p.stdout


def test_the_benchmark_equals_evaluate_cell_by_cell(bench, tmp_path):
    """A cell of the table is exactly `evaluate` of that method, task and split (same seeds)."""
    from a3d_bench.eval.runner import EvalConfig, evaluate

    out = bench[0]
    res = evaluate(EvalConfig("screw", "random", "train", episodes=2, rounds=2), progress=False)
    stored = pd.read_csv(out / "screw-train-random" / "episodes.csv")
    assert stored["success"].tolist() == res["episodes"]["success"].tolist()
    assert stored["seed"].tolist() == res["episodes"]["seed"].tolist()


def test_a_cell_made_with_another_method_config_is_stale_and_rerun_on_request(bench, tmp_path):
    """A finished cell whose method config differs from what would run now (here random's max_tilt;
    in practice a replaced checkpoint) is reported stale and kept; --rerun-stale replaces it."""
    import shutil

    out = tmp_path / "b"
    shutil.copytree(bench[0] / "screw-train-random", out / "screw-train-random")
    before = (out / "screw-train-random" / "summary.json").read_text()
    same = BenchmarkConfig(str(out), ("random",), ("screw",), ("train",), 2, 2, workers=1)
    assert run_benchmark(same, progress=False)["state"].tolist() == ["done"]
    other = BenchmarkConfig(str(out), ("random",), ("screw",), ("train",), 2, 2, workers=1,
                            method_kwargs={"random": {"max_tilt": 10.0}})
    df = run_benchmark(other, progress=False)
    assert df["state"].tolist() == ["stale"] and "max_tilt" in df["reason"][0] and "30" in df["reason"][0]
    assert (out / "screw-train-random" / "summary.json").read_text() == before, "a stale cell is left as it is"
    df = run_benchmark(other, progress=False, rerun_stale=True)
    assert df["state"].tolist() == ["done"]
    stored = json.loads((out / "screw-train-random" / "config.json").read_text())
    assert stored["identity"]["method_config"]["max_tilt"] == 10.0
    assert run_benchmark(other, progress=False)["state"].tolist() == ["done"]
    kept = list((out / ".replaced").glob("screw-train-random-*/summary.json"))
    assert len(kept) == 1 and kept[0].read_text() == before, "the replaced cell is kept, not deleted"
    from a3d_bench.results.table import load_summaries
    from a3d_bench.results import load_many

    assert len(load_summaries(out)) == 1, "the table reads the fresh cell only"
    assert load_many(out)[0]["run"].unique().tolist() == ["screw-train-random"]


def test_a_cell_of_another_version_of_its_task_is_stale_even_if_its_method_cannot_run(bench, tmp_path,
                                                                                        no_llm_endpoint):
    """The stored benchmark version is told without building the method: a cell of an older
    version of its task (a 0.x cell under 1.0, its checkpoint refused) is stale, not left as
    current because nothing could be compared with it."""
    import shutil

    out = tmp_path / "b"
    shutil.copytree(bench[0] / "screw-train-random", out / "screw-train-random")
    config = out / "screw-train-random" / "config.json"
    stored = json.loads(config.read_text())
    stored["identity"]["benchmark_version"] = "0.2"
    config.write_text(json.dumps(stored))
    cfg = BenchmarkConfig(str(out), ("random",), ("screw",), ("train",), 2, 2, workers=1)
    df = run_benchmark(cfg, progress=False)
    assert df["state"].tolist() == ["stale"] and "benchmark_version: stored 0.2, now 1.0" in df["reason"][0]
    # a method that cannot be built here (no LLM endpoint): still judged by its version
    shutil.copytree(out / "screw-train-random", out / "screw-train-llm")
    stored["identity"]["eval"]["method"] = "llm"
    (out / "screw-train-llm" / "config.json").write_text(json.dumps(stored))
    assert "benchmark_version: stored 0.2" in stale_folders(out)[str(out / "screw-train-llm")]


def test_a_cell_of_an_older_method_revision_is_stale(bench, tmp_path, monkeypatch):
    """A method whose behaviour changed without a config key (a fixed bug) bumps its revision for
    the task: a cell stored before, including one stored before revisions existed, reads stale."""
    import shutil

    from a3d_bench.methods.random import RandomSupport

    out = tmp_path / "b"
    shutil.copytree(bench[0] / "screw-train-random", out / "screw-train-random")
    cfg = BenchmarkConfig(str(out), ("random",), ("screw",), ("train",), 2, 2, workers=1)
    config = out / "screw-train-random" / "config.json"
    stored = json.loads(config.read_text())
    assert stored["identity"]["method_config"]["revision"] == 1
    del stored["identity"]["method_config"]["revision"]  # as cells stored before revisions read
    stored["environment"]["numpy"] = "0.0"  # run on other packages: recorded, not another experiment
    config.write_text(json.dumps(stored))
    seal(out / "screw-train-random")  # as such a cell was sealed when it was made
    assert run_benchmark(cfg, progress=False)["state"].tolist() == ["done"]
    monkeypatch.setattr(RandomSupport, "revisions", {"screw": 2})
    df = run_benchmark(cfg, progress=False)
    assert df["state"].tolist() == ["stale"] and "revision: stored 1, now 2" in df["reason"][0]
    stale = stale_folders(out)
    assert list(stale) == [str(out / "screw-train-random")]
    values = paper_values(out, stale=stale)
    assert ("random", "screw") in values.stale
    md = success_markdown(values)
    assert "random | " in md and " ‡" in md.split("random | ")[1].split("\n")[0], "the stale cell is marked"
    assert "stale:" in md and "revision: stored 1, now 2" in md
    assert paper_values(out).stale == {}, "without the check nothing is marked"
    monkeypatch.setattr(RandomSupport, "revisions", {"pickup": 2})  # another task's fix: not this cell
    assert run_benchmark(cfg, progress=False)["state"].tolist() == ["done"]


def test_revisions_count_per_task_and_do_not_split_a_methods_row(bench, monkeypatch):
    """The heuristic is at revision 2 on pick-up and 1 elsewhere: cells at their task's current
    revision share the method's row key; a cell of an older revision does not."""
    from a3d_bench.methods.random import RandomSupport
    from a3d_bench.results.table import config_key
    from a3d_bench.tasks import ENV_CLASSES

    screw = json.loads((bench[0] / "screw-train-random" / "config.json").read_text())
    push = json.loads(json.dumps(screw))
    push["identity"]["eval"]["task"] = "push"
    push["identity"]["task_config"] = json.loads(json.dumps(ENV_CLASSES["push"].default_config.to_dict(), default=str))
    monkeypatch.setattr(RandomSupport, "revisions", {"push": 2})
    push["identity"]["method_config"]["revision"] = 2
    del screw["identity"]["method_config"]["revision"]  # stored before revisions existed: 1
    assert config_key(screw) == config_key(push)
    push["identity"]["method_config"]["revision"] = 1
    assert config_key(screw) != config_key(push)


def test_publish_writes_the_papers_table(bench, tmp_path):
    out = bench[0]
    values = paper_values(out)
    paths = publish(values, tmp_path / "lb")
    assert sorted(p.name for p in paths) == sorted(TABLE_FILES)
    csv = pd.read_csv(tmp_path / "lb" / "table1.csv")
    assert list(csv.columns) == ["method"] + [x for c in COLUMNS for x in (c, f"{c} episodes")]
    assert csv.set_index("method").loc["random", "screw episodes"] == values.episodes.loc["random", "screw"]
    random_success = json.loads((out / "screw-train-random" / "summary.json").read_text())["success_mean"]
    row = csv.set_index("method")
    assert row.loc["random", "screw"] == pytest.approx(100 * random_success, abs=0.01)
    assert np.isnan(row.loc["llm", "screw"]) and np.isnan(row.loc["a3d", "push*"])
    md = (tmp_path / "lb" / "table1.md").read_text()
    assert "| llm | not run |" in md and "A3D_LLM_BASE_URL" in md, "the reason a row was not run is shown"
    assert "**" in md.split("| random |")[1].split("\n")[0], "random is the best paper row on screw here"
    assert "none" in md.split("reference rows")[1], "reference rows are listed after the paper's"
    tex = (tmp_path / "lb" / "table1.tex").read_text()
    assert r"\textbf{" in tex and r"screw$^*$" in tex and tex.count(r"\\") >= 9
    from PIL import Image

    img = np.asarray(Image.open(tmp_path / "lb" / "table1.png").convert("L"), dtype=float)
    assert img.shape[0] > 300 and img.std() > 5, "the figure is not blank"
    assert "(%)" in (tmp_path / "lb" / "first_attempt.md").read_text()
    # the threshold study beside the table, and the caption's sentences on it and on the start-pose rule
    from a3d_bench.results.formats import START_POSE_NOTE

    study = (tmp_path / "lb" / "thresholds.md").read_text()
    assert "## screw" in study and "## Rankings that change inside 0.5x-2x" in study
    assert "Inside 0.5x-2x the motion thresholds" in md and START_POSE_NOTE in md
    curve = np.asarray(Image.open(tmp_path / "lb" / "thresholds.png").convert("L"), dtype=float)
    assert curve.std() > 5, "the threshold figure is not blank"


def test_a_killed_benchmark_resumes_where_it_stopped(tmp_path):
    """SIGKILL of the whole run (driver and workers) right after the first stored episode; the
    rerun keeps that episode's file and completes every cell."""
    out = tmp_path / "b"
    args = ["benchmark", "--methods", "none,heuristic", "--tasks", "push", "--splits", "train", "--episodes", "2",
            "--rounds", "1", "--workers", "2", "--out", str(out), "--quiet"]
    p = subprocess.run(CLI + args, capture_output=True, text=True, start_new_session=True,
                       env={**os.environ, KILL_AFTER_ENV: "1"})
    assert p.returncode != 0
    stored = {f: f.stat().st_mtime_ns for f in out.glob("*/episodes/*.json")}
    assert 1 <= len(stored) < 4 and not list(out.glob("*/summary.json"))
    p = subprocess.run(CLI + args, capture_output=True, text=True)
    assert p.returncode == 0, p.stderr[-2000:]
    assert {f: f.stat().st_mtime_ns for f in stored} == stored, "stored episodes are kept, not re-run"
    assert all(cell_state(BenchmarkConfig(str(out), ("none", "heuristic"), ("push",), ("train",), 2, 1), c) == "done"
               for c in BenchmarkConfig(str(out), ("none", "heuristic"), ("push",), ("train",), 2, 1).cells())


def children(pid: int) -> list[int]:
    out = []
    for stat in Path("/proc").glob("[0-9]*/stat"):
        try:
            ppid = int(stat.read_text().rsplit(")", 1)[1].split()[1])
        except (FileNotFoundError, ProcessLookupError):
            continue
        if ppid == pid and alive(int(stat.parent.name)):
            out.append(int(stat.parent.name))
    return out


def test_a_killed_driver_leaves_no_worker_running(tmp_path):
    """SIGKILL of the driver alone (a closed session) while its workers are inside an episode: they
    and the progress queue's server exit within seconds (scale/parent_watch.py). Without the watch
    a worker runs on to the end of its episode (an oracle decision simulates 40 candidates: tens
    of seconds) and only then fails to report it."""
    out = tmp_path / "b"
    args = ["benchmark", "--methods", "oracle", "--tasks", "push,pull", "--splits", "train", "--episodes", "5",
            "--rounds", "1", "--workers", "2", "--out", str(out), "--quiet"]
    driver = subprocess.Popen(CLI + args, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, start_new_session=True)
    try:
        deadline = time.time() + 240
        while len(list(out.glob("*/config.json"))) < 2 and time.time() < deadline and driver.poll() is None:
            time.sleep(0.5)
        time.sleep(3.0)  # both workers are in their first episode
        workers = children(driver.pid)
        assert len(workers) >= 3, workers  # two cell workers and the queue's manager
        driver.kill()
        driver.wait(timeout=10)
        t0 = time.time()
        while any(alive(w) for w in workers) and time.time() < t0 + 30:
            time.sleep(0.2)
        waited = time.time() - t0
        assert waited < 8, f"workers {[w for w in workers if alive(w)]} outlived the killed driver by {waited:.1f} s"
    finally:
        try:
            os.killpg(driver.pid, signal.SIGKILL)
        except ProcessLookupError:
            pass


def test_bad_benchmark_input_is_named(tmp_path):
    with pytest.raises(ConfigError, match="'dp4'.*valid:"):
        BenchmarkConfig(str(tmp_path), ("random", "dp4"))
    with pytest.raises(ConfigError, match="'lift'"):
        BenchmarkConfig(str(tmp_path), tasks=("lift",))
    with pytest.raises(ConfigError, match="not in the run"):
        BenchmarkConfig(str(tmp_path), ("random",), method_kwargs={"a3d": {"top_k": 5}})
    assert parse_methods("paper")[-1] == "a3d" and "oracle" in parse_methods("all")
    p = subprocess.run(CLI + ["benchmark", "--methods", "rnd", "--out", str(tmp_path / "x")], capture_output=True,
                       text=True)
    assert p.returncode == 2 and "'rnd'" in p.stderr and not (tmp_path / "x").exists()


def test_run_benchmark_in_process_marks_an_unavailable_checkpoint_not_run(tmp_path, no_llm_endpoint):
    """A learned method whose checkpoint is missing is "not run" (with the path), not a failure."""
    cfg = BenchmarkConfig(str(tmp_path / "b"), ("a3d",), ("screw",), ("train",), 1, 1, workers=1,
                          method_kwargs={"a3d": {"checkpoint": str(tmp_path / "missing.pt")}})
    df = run_benchmark(cfg, progress=False)
    assert df["state"].tolist() == ["not run"] and "missing.pt" in df["reason"][0]
