"""The Ray backend against the local one, on a Ray head started here (127.0.0.1, 2 CPUs, stopped
at the end): the same dataset sha256 and the same evaluation tables; a worker killed mid-run is
restarted and its units re-run with the same result; a killed driver resumes from what it wrote;
a missing extra, a worker that cannot start and a mismatched install are named."""
from __future__ import annotations

import json
import os
import signal
import socket
import subprocess
import sys
from pathlib import Path

import pytest

ray = pytest.importorskip("ray", reason="the ray extra: pip install -e '.[ray]' (make test installs it)")

from a3d_bench.workflows.generate import GenerateConfig, generate  # noqa: E402
from a3d_bench.eval.runner import EvalConfig, evaluate  # noqa: E402
from a3d_bench.faults import KILL_AFTER_ENV  # noqa: E402
from a3d_bench.scale.ray_backend import (BackendError, EpisodeRunner, RayOptions, RayPool, RayPools,  # noqa: E402
                                         RaySession, install_identity, require_ray)

CLI = [sys.executable, "-m", "a3d_bench.cli"]
TIMING = ["method_time"]  # wall-clock per decision: differs between any two runs


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


@pytest.fixture(scope="module")
def head(tmp_path_factory):
    """A Ray head on 127.0.0.1 with 2 CPUs; its address. Stopped (and only it) at the end."""
    tmp = tmp_path_factory.mktemp("ray")
    port = _free_port()
    ray_bin = str(Path(sys.executable).with_name("ray"))
    env = {**os.environ, "RAY_USAGE_STATS_ENABLED": "0"}
    # Ray authenticates with a token by default; `ray start` never makes one (a bare ray.init does,
    # so whether one existed depended on the tests that ran before): make it as a cluster's user does
    token = subprocess.run([ray_bin, "get-auth-token", "--generate"], capture_output=True, text=True, env=env)
    assert token.returncode == 0, token.stderr[-2000:]
    start = subprocess.run([ray_bin, "start", "--head", "--node-ip-address", "127.0.0.1", "--port", str(port),
                            "--num-cpus", "2", "--include-dashboard", "false", "--disable-usage-stats",
                            "--temp-dir", str(tmp)], capture_output=True, text=True, env=env)
    assert start.returncode == 0, start.stdout[-2000:] + start.stderr[-2000:]
    address = f"127.0.0.1:{port}"
    try:
        yield address
    finally:
        if ray.is_initialized():
            ray.shutdown()
        subprocess.run([ray_bin, "stop", "--force"], capture_output=True, env=env)


def _strip(df):
    return df.drop(columns=[c for c in TIMING if c in df.columns]).reset_index(drop=True)


REFERENCE = EvalConfig("push", "heuristic", "train", episodes=3, rounds=2, seed=4)


@pytest.fixture(scope="module")
def reference_pair(tmp_path_factory):
    """REFERENCE evaluated on the local backend: (its result, the folder it was written to)."""
    out = tmp_path_factory.mktemp("reference") / "local"
    return evaluate(REFERENCE, out=out, progress=False), out


def test_evaluation_tables_are_identical_on_either_backend(head, reference_pair, tmp_path):
    cfg = REFERENCE
    local, local_out = reference_pair
    remote = evaluate(cfg, out=tmp_path / "ray", progress=False, backend="ray",
                      ray_options=RayOptions(address=head, workers=2))
    assert _strip(local["episodes"]).equals(_strip(remote["episodes"]))
    assert _strip(local["attempts"]).equals(_strip(remote["attempts"]))
    a = json.loads((local_out / "summary.json").read_text())
    b = json.loads((tmp_path / "ray" / "summary.json").read_text())
    assert a == b
    # the table runner's way: cells of one task and split share the actors of one RayPools
    opts = RayOptions(address=head, workers=2)
    with RaySession(opts), RayPools(opts) as pools:
        shared = evaluate(cfg, progress=False, backend="ray", ray_options=opts, ray_pools=pools)
        pids = pools.get("push", "train").pids()
        evaluate(EvalConfig("push", "random", "train", episodes=2, rounds=1), progress=False, backend="ray",
                 ray_options=opts, ray_pools=pools)
        assert pools.get("push", "train").pids() == pids  # no new actors for the second cell
    assert _strip(shared["attempts"]).equals(_strip(local["attempts"]))


def test_a_dataset_has_the_same_sha256_on_either_backend(head, tmp_path):
    base = dict(task="screw", samples=7, seed=2)
    d_local = generate(GenerateConfig(**base, workers=1, out=str(tmp_path / "local")), progress=False)
    d_ray = generate(GenerateConfig(**base, workers=2, out=str(tmp_path / "ray")), progress=False, backend="ray",
                     ray_options=RayOptions(address=head, workers=2))
    sha = [json.loads((d / "manifest.json").read_text())["sha256"] for d in (d_local, d_ray)]
    assert sha[0] == sha[1]


def test_a_killed_worker_is_restarted_and_its_units_rerun(head, reference_pair):
    """SIGKILL one actor's process after the first result: Ray restarts it and re-runs what it held;
    every unit comes back exactly once with the result of an undisturbed run."""
    from a3d_bench.eval.runner import ray_evaluation_unit

    keys = [(r, i) for r in range(REFERENCE.rounds) for i in range(REFERENCE.episodes)]
    units = [(ray_evaluation_unit, "heuristic", {}, REFERENCE.seed, r, i) for r, i in keys]
    opts = RayOptions(address=head, workers=2, in_flight=2)
    with RaySession(opts), RayPool(opts, "push", "train") as pool:
        before = pool.pids()
        got, killed = {}, None
        for key, entry in pool.map_unordered(units):
            got[key] = entry
            if killed is None:
                killed = before[1]
                os.kill(killed, signal.SIGKILL)
        after = pool.pids()
    assert killed not in after, "the killed worker was replaced by a new process"
    assert sorted(got) == keys
    ref = reference_pair[0]["episodes"].set_index(["round", "episode"])
    for key in keys:
        ours = got[key]["episode"]
        theirs = ref.loc[key].to_dict()
        assert ours["success"] == theirs["success"] and ours["seed"] == theirs["seed"]
        assert ours["max_translation"] == pytest.approx(theirs["max_translation"], abs=1e-12)


def test_a_killed_driver_resumes_on_either_backend(head, tmp_path):
    out = tmp_path / "run"
    args = ["evaluate", "--method", "random", "--task", "push", "--episodes", "4", "--rounds", "1", "--seed", "1",
            "--out", str(out), "--quiet", "--backend", "ray", "--address", head]
    p = subprocess.run(CLI + args, capture_output=True, text=True, start_new_session=True,
                       env={**os.environ, KILL_AFTER_ENV: "2"})
    assert p.returncode == -signal.SIGKILL, p.stderr[-2000:]
    stored = {f: f.stat().st_mtime_ns for f in (out / "episodes").glob("*.json")}
    assert len(stored) == 2
    # resume with the local backend: the stored episodes are kept, the rest run here
    p = subprocess.run(CLI + args[:-4] + ["--resume"], capture_output=True, text=True)
    assert p.returncode == 0, p.stderr[-2000:]
    assert {f: f.stat().st_mtime_ns for f in stored} == stored
    ref = evaluate(EvalConfig("push", "random", "train", episodes=4, rounds=1, seed=1), progress=False)
    import pandas as pd

    assert _strip(pd.read_parquet(out / "episodes.parquet")).equals(_strip(ref["episodes"]))


def test_a_worker_that_cannot_start_is_named(head):
    opts = RayOptions(address=head, workers=1)
    with RaySession(opts), pytest.raises(BackendError, match="could not start.*nosuchsplit"):
        with RayPool(opts, "push", "nosuchsplit"):
            pass


def test_a_mismatched_install_is_refused_with_both_versions():
    expect = {**install_identity("push"), "a3d_bench": "9.9.9"}
    with pytest.raises(BackendError, match=r"a3d_bench .* here vs 9\.9\.9 on the driver.*same a3d-bench"):
        EpisodeRunner("push", "train", {}, expect, 1)


def test_a_missing_extra_names_it(monkeypatch):
    monkeypatch.setitem(sys.modules, "ray", None)  # import ray -> ImportError
    with pytest.raises(BackendError, match=r"a3d-bench\[ray\]"):
        require_ray()
    with pytest.raises(BackendError, match=r"a3d-bench\[ray\]"):
        evaluate(EvalConfig("push", "none", episodes=1, rounds=1), progress=False, backend="ray")
