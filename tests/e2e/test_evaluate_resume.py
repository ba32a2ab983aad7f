"""Crash-safe, resumable evaluate on real processes and files: SIGKILL of the process group, then
--resume, equals an uninterrupted run; SIGINT stops with a message saying what is stored and how
to resume; an existing results folder is never overwritten silently; unwritable outputs are
clear errors before the first episode."""
from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pandas as pd
import pytest

from a3d_bench.eval.results_store import ResultsError
from a3d_bench.eval.runner import EvalConfig, evaluate

CLI = [sys.executable, "-m", "a3d_bench.cli"]
ARGS = ["evaluate", "--method", "random", "--task", "push", "--episodes", "12", "--rounds", "1", "--seed", "5",
        "--quiet"]
VOLATILE = ["method_time"]  # wall-clock seconds of the method's decision


def tables(d: Path) -> tuple[pd.DataFrame, pd.DataFrame]:
    e, a = pd.read_csv(d / "episodes.csv"), pd.read_csv(d / "attempts.csv")
    return e, a.drop(columns=VOLATILE)


@pytest.fixture(scope="module")
def reference_run(tmp_path_factory):
    d = tmp_path_factory.mktemp("ref") / "run"
    done = subprocess.run(CLI + ARGS + ["--out", str(d)], capture_output=True, text=True)
    assert done.returncode == 0, done.stderr[-2000:]
    return d


def start_and_wait(out: Path, min_episodes: int) -> subprocess.Popen:
    # SIGINT back to its default in the child: a shell runs background jobs (a CI script's `&`) with
    # SIGINT ignored, which the child would inherit, and Python then installs no Ctrl-C handler
    proc = subprocess.Popen(CLI + ARGS + ["--out", str(out)], start_new_session=True,
                            stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True,
                            preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    deadline = time.time() + 300
    while time.time() < deadline and len(list((out / "episodes").glob("*.json"))) < min_episodes:
        time.sleep(0.05)
    return proc


def test_sigkill_then_resume_equals_uninterrupted(reference_run, tmp_path):
    from a3d_bench.faults import KILL_AFTER_ENV

    out = tmp_path / "run"
    proc = subprocess.run(CLI + ARGS + ["--out", str(out)], start_new_session=True, capture_output=True,
                          env={**os.environ, KILL_AFTER_ENV: "3"})
    assert proc.returncode == -signal.SIGKILL, proc.stderr[-2000:]
    stored = len(list((out / "episodes").glob("*.json")))
    assert stored == 3, f"killed right after the third stored episode, {stored} stored"
    assert not (out / "summary.json").exists()
    refused = subprocess.run(CLI + ARGS + ["--out", str(out)], capture_output=True, text=True)
    assert refused.returncode == 2 and "--resume" in refused.stderr and "--overwrite" in refused.stderr
    before = {p.name: p.stat().st_mtime_ns for p in (out / "episodes").glob("*.json")}
    done = subprocess.run(CLI + ARGS + ["--out", str(out), "--resume"], capture_output=True, text=True)
    assert done.returncode == 0, done.stderr[-2000:]
    after = {p.name: p.stat().st_mtime_ns for p in (out / "episodes").glob("*.json")}
    assert all(after[n] == t for n, t in before.items()), "finished episodes are skipped, not re-run"
    assert len(after) == 12
    for x, y in zip(tables(reference_run), tables(out)):
        pd.testing.assert_frame_equal(x, y)


def test_sigint_says_what_is_stored_and_how_to_resume(tmp_path):
    out = tmp_path / "run"
    proc = start_and_wait(out, 1)
    proc.send_signal(signal.SIGINT)
    _, err = proc.communicate(timeout=120)
    assert proc.returncode == 130, err[-2000:]
    n = len(list((out / "episodes").glob("*.json")))
    assert f"{n} of 12 episodes are stored in {out}" in err and "--resume" in err
    assert "Traceback" not in err


def test_another_config_is_refused_and_overwrite_replaces(reference_run, tmp_path):
    out = tmp_path / "run"
    cfg = EvalConfig("push", "none", "train", episodes=1, rounds=1, seed=5)
    evaluate(cfg, out=out, progress=False)
    with pytest.raises(ResultsError, match="already holds results"):
        evaluate(cfg, out=out, progress=False)
    other = EvalConfig("push", "random", "train", episodes=1, rounds=1, seed=5)
    with pytest.raises(ResultsError, match="another config .*eval"):
        evaluate(other, out=out, progress=False, resume=True)
    r = evaluate(other, out=out, progress=False, overwrite=True)
    assert r["summary"]["method"] == "random" and len(list((out / "episodes").glob("*.json"))) == 1
    resumed = evaluate(other, out=out, progress=False, resume=True)  # complete: nothing runs again
    assert resumed["summary"] == r["summary"]
    foreign = tmp_path / "mine"
    foreign.mkdir()
    (foreign / "notes.txt").write_text("keep me")
    with pytest.raises(ResultsError, match="holds no a3d-bench results"):
        evaluate(cfg, out=foreign, progress=False, overwrite=True)
    assert (foreign / "notes.txt").read_text() == "keep me"


def test_unwritable_outputs_fail_before_the_first_episode(tmp_path):
    blocker = tmp_path / "a-file"
    blocker.write_text("")
    cfg = EvalConfig("push", "none", "train", episodes=1, rounds=1)
    t0 = time.time()
    with pytest.raises(ResultsError, match="cannot write results"):
        evaluate(cfg, out=blocker / "run", progress=False)
    with pytest.raises(ResultsError, match="Rerun recording"):
        evaluate(cfg, out=tmp_path / "run", rerun=blocker / "x.rrd", progress=False)
    assert not (tmp_path / "run").exists(), "a refused recording leaves no results folder that blocks the next run"
    res = subprocess.run(CLI + ["evaluate", "--method", "none", "--task", "push", "--episodes", "1", "--out",
                                str(blocker / "run")], capture_output=True, text=True)
    assert res.returncode == 2 and "cannot write results" in res.stderr and "Traceback" not in res.stderr
    assert time.time() - t0 < 120


def test_a_resume_on_other_packages_keeps_the_first_runs_environment_and_records_its_own(tmp_path):
    import json

    from a3d_bench.package_versions import package_versions

    out = tmp_path / "run"
    cfg = EvalConfig("push", "none", "train", episodes=2, rounds=1, seed=5)
    evaluate(cfg, out=out, progress=False)
    sorted((out / "episodes").glob("*.json"))[-1].unlink()  # as a run killed after its first episode
    path = out / "config.json"
    first = json.loads(path.read_text())
    first["environment"]["numpy"] = "0.0"  # the first run's install
    path.write_text(json.dumps(first))
    evaluate(cfg, out=out, progress=False, resume=True)
    stored = json.loads(path.read_text())
    assert stored["environment"]["numpy"] == "0.0", "the first run's packages are kept"
    assert stored["resumed"] == [{"episodes_stored": 1, "environment": package_versions()}]
    assert stored["identity"] == first["identity"] and stored["seeds"] == first["seeds"]
    evaluate(cfg, out=out, progress=False, resume=True)  # the same install again: nothing new to record
    assert json.loads(path.read_text())["resumed"] == stored["resumed"]


def _episodes_in_recording(rrd) -> set[int]:
    """The `episode` timeline values of the /metrics/success rows of a recording, read back with the
    `rerun` CLI."""
    import os
    import re

    from a3d_bench.viz.rerun_log import rerun_cli

    out = subprocess.run([rerun_cli(), "rrd", "print", "-vvv", str(rrd)], capture_output=True, text=True,
                         env={**os.environ, "RERUN_ANALYTICS": "0"}).stdout
    found, in_metric = set(), False
    for line in out.splitlines():
        if line.startswith("Chunk("):
            in_metric = "- /metrics/success -" in line
        elif in_metric and "row_" in line:
            cells = [c.strip() for c in re.split(r"[┆│]", line) if c.strip()]
            found.add(int(cells[2]))  # RowId, attempt, episode, ...
    return found


def test_a_resumed_runs_recording_holds_every_episode_and_is_never_silently_replaced(tmp_path):
    """Issue 40 item 3: `--resume --rerun` adds the resumed episodes to the first run's recording
    (before: only the resumed ones remained); a new run onto an existing .rrd is refused without
    --overwrite, before any results folder is made."""
    from a3d_bench.eval.runner import EvaluationInterrupted

    cfg = EvalConfig("push", "none", "train", episodes=2, rounds=1)
    out, rrd = tmp_path / "run", tmp_path / "r.rrd"

    def stop_after_one(done, total, successes, stored):
        if done == 1:
            raise KeyboardInterrupt
    with pytest.raises(EvaluationInterrupted):
        evaluate(cfg, out=out, rerun=rrd, progress=False, on_episode=stop_after_one)
    assert _episodes_in_recording(rrd) == {0}
    with pytest.raises(ResultsError, match="Rerun recording .* exists: pass --resume"):
        evaluate(cfg, out=tmp_path / "other", rerun=rrd, progress=False)
    assert not (tmp_path / "other").exists(), "a refused run leaves no folder behind"
    evaluate(cfg, out=out, rerun=rrd, progress=False, resume=True)
    assert _episodes_in_recording(rrd) == {0, 1}
    assert sorted(p.name for p in tmp_path.iterdir()) == ["r.rrd", "run"]  # the part file was merged away
    evaluate(cfg, out=tmp_path / "fresh", rerun=rrd, progress=False, overwrite=True)
    assert _episodes_in_recording(rrd) == {0, 1}  # replaced by a full new run of the same two episodes
