"""A method from outside the package (docs/your-method.md): the example package installed with pip
from a temporary copy into a folder of its own, evaluated through the CLI by import path and by entry
point, through `benchmark` with 2 workers (identical results), compared with a published cell
paired by seed; bad paths exit 2 with the reason."""
from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pandas as pd
import pytest

ROOT = Path(__file__).resolve().parents[2]
EXAMPLE = ROOT / "docs" / "examples" / "my-support-method"
CLI = [sys.executable, "-m", "a3d_bench.cli"]


ENV: dict[str, str] = {}  # what the commands run with besides this process's environment (`installed_example`)


def _run(args, cwd, ok=True):
    r = subprocess.run(CLI + args, cwd=cwd, capture_output=True, text=True, timeout=900, env={**os.environ, **ENV})
    if ok:
        assert r.returncode == 0, r.stdout[-2000:] + r.stderr[-3000:]
    return r


@pytest.fixture(scope="module")
def installed_example(tmp_path_factory):
    """The example package installed with pip into a folder of this test's own (not into the venv: two
    test workers installing and uninstalling one package in one venv would pull it from under each
    other); every command below runs with that folder on PYTHONPATH, entry points included."""
    pkg = tmp_path_factory.mktemp("pkg") / "my-support-method"
    shutil.copytree(EXAMPLE, pkg, ignore=shutil.ignore_patterns("*.egg-info", "__pycache__", "build"))
    target = tmp_path_factory.mktemp("site")
    pip = [sys.executable, "-m", "pip", "install", "-q", "--no-deps", "--no-build-isolation", "--no-index",
           "--target", str(target), str(pkg)]
    subprocess.run(pip, check=True, capture_output=True, timeout=300)
    ENV["PYTHONPATH"] = str(target)
    try:
        yield pkg
    finally:
        ENV.pop("PYTHONPATH", None)


def _episodes(folder: Path) -> pd.DataFrame:
    return pd.read_parquet(folder / "episodes.parquet")[["seed", "success", "attempts", "max_translation"]]


def test_an_outside_method_runs_by_path_by_entry_point_and_in_benchmark_workers(installed_example, tmp_path):
    args = ["--task", "push", "--split", "train", "--episodes", "2", "--rounds", "1", "--seed", "0", "--quiet"]
    _run(["evaluate", "--method", "my_support_method:FarFaceSupport", "--out", str(tmp_path / "by-path"), *args],
         tmp_path)
    _run(["evaluate", "--method", "far-face", "--out", str(tmp_path / "by-entry-point"), *args], tmp_path)
    cfg = json.loads((tmp_path / "by-path" / "config.json").read_text())
    src = cfg["identity"]["method_source"]
    assert src["import_path"] == "my_support_method:FarFaceSupport"
    assert src["package"] == "my-support-method" and src["version"] == "0.1.0"
    assert json.loads((tmp_path / "by-entry-point" / "config.json").read_text())["identity"]["method_source"][
        "entry_point"] == "far-face"
    listed = _run(["methods"], tmp_path).stdout
    assert "far-face  (entry point, group a3d_bench.methods)" in listed
    # the benchmark's worker processes import it too, and get the same episodes
    _run(["benchmark", "--methods", "my_support_method:FarFaceSupport", "--tasks", "push", "--splits", "train",
          "--episodes", "2", "--rounds", "1", "--workers", "2", "--out", str(tmp_path / "table"), "--quiet"], tmp_path)
    cell = tmp_path / "table" / "push-train-my_support_method:FarFaceSupport"
    pd.testing.assert_frame_equal(_episodes(cell), _episodes(tmp_path / "by-path"))
    pd.testing.assert_frame_equal(_episodes(tmp_path / "by-entry-point"), _episodes(tmp_path / "by-path"))
    # and it compares with the published heuristic episode by episode (a 2-episode run of the same seeds
    # is another protocol: refused, naming the fields)
    refused = _run(["compare", "--runs", str(tmp_path / "by-path"), "--methods", "heuristic", "--against",
                    "leaderboard/v0.3/cells"], ROOT, ok=False)
    said = refused.stderr + refused.stdout
    assert refused.returncode == 2 and "eval.episodes: 2 vs 100" in said and "benchmark_version" in said, said
    missing = _run(["compare", "--runs", str(tmp_path / "by-path"), "--against", str(tmp_path / "none")], ROOT,
                   ok=False)
    assert missing.returncode == 2 and "no such folder of published cells" in missing.stderr + missing.stdout


@pytest.mark.parametrize("method, reason", [
    ("nosuch:Thing", "cannot import module 'nosuch'"),
    ("a3d_bench.geometry:quat_to_mat", "is not a method class"),
    ("a3d_bench.methods.heuristic:NoSuchClass", "has no attribute 'NoSuchClass'"),
    ("tests_broken_ctor:Broken", "its constructor raised RuntimeError: no weights here"),
])
def test_bad_method_paths_exit_2_with_the_reason(method, reason, tmp_path):
    (tmp_path / "tests_broken_ctor.py").write_text(
        "from a3d_bench.methods import Decision, SupportMethod\n"
        "class Broken(SupportMethod):\n"
        "    def __init__(self, seed: int = 0):\n"
        "        raise RuntimeError('no weights here')\n"
        "    def act(self, obs, context, env=None):\n"
        "        return Decision(None)\n")
    import os

    env = {**os.environ, "PYTHONPATH": str(tmp_path)}
    r = subprocess.run(CLI + ["evaluate", "--method", method, "--task", "push", "--episodes", "1", "--rounds", "1",
                              "--out", str(tmp_path / "out"), "--quiet"], cwd=tmp_path, capture_output=True, text=True,
                       timeout=600, env=env)
    assert r.returncode == 2, r.stdout + r.stderr
    assert reason in r.stdout + r.stderr


def test_an_example_submission_passes_the_check_and_a_tampered_one_does_not(installed_example, tmp_path):
    """`a3d-bench submit --check` (eval/submission.py) on the example method's cells: passes, with a
    bit-for-bit re-run of its first episode; refused for an edited summary and for a cell of another
    protocol, each named. (The protocol is shrunk to the cells' 2 episodes x 1 round here.)"""
    method = "my_support_method:FarFaceSupport"
    sub = tmp_path / "submission"
    _run(["benchmark", "--methods", method, "--tasks", "push", "--splits", "train", "--episodes", "2", "--rounds", "1",
          "--workers", "1", "--out", str(sub), "--quiet"], tmp_path)
    (sub / "benchmark.json").unlink()
    (sub / "submission.json").write_text(json.dumps({"method": method, "source": {"package": "my-support-method",
                                                                                   "version": "0.1.0"},
                                                     "code_commit": "example", "submitted_by": "the test suite"}))
    small = ["--episodes", "2", "--rounds", "1", "--rerun", "1"]
    ok = _run(["submit", "--check", str(sub), *small], tmp_path)
    assert "re-runs bit for bit" in ok.stdout and "1 cell(s) pass" in ok.stdout
    full = _run(["submit", "--check", str(sub)], tmp_path, ok=False)  # the benchmark's own protocol: 3 x 100
    assert full.returncode == 2 and "eval.episodes is 2, the protocol's is 100" in full.stderr

    edited = tmp_path / "edited"
    shutil.copytree(sub, edited)
    cell = next(edited.glob("push-train-*"))
    s = json.loads((cell / "summary.json").read_text())
    (cell / "summary.json").write_text(json.dumps({**s, "success_mean": 0.99}))
    r = _run(["submit", "--check", str(edited), *small], tmp_path, ok=False)
    assert r.returncode == 2 and "summary.json" in r.stderr and cell.name in r.stderr

    other = tmp_path / "other"
    _run(["evaluate", "--method", method, "--task", "push", "--split", "train", "--episodes", "2", "--rounds", "1",
          "--seed", "5", "--out", str(other / "push-train-mine"), "--quiet"], tmp_path)
    shutil.copy(sub / "submission.json", other / "submission.json")
    r = _run(["submit", "--check", str(other), *small], tmp_path, ok=False)
    assert r.returncode == 2 and "push-train-mine: eval.seed is 5, the protocol's is 0" in r.stderr
