"""Training A3D on a tiny dataset generated with real physics: losses fall, checkpoints round-trip,
a killed run resumes, mismatches are named, adaptation and evaluation run end to end."""
from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
from pathlib import Path

import pytest
import torch

from a3d_bench.workflows.generate import GenerateConfig, generate
from a3d_bench.data.schema import DatasetError
from a3d_bench.models.config import A3DConfig
from a3d_bench.models.inputs import index_inputs
from a3d_bench.torch_device import resolve_device
from a3d_bench.models.checkpoint import CheckpointError, load_model, read_checkpoint, save_checkpoint
from a3d_bench.training.prepared import context_arrays, prepare
from a3d_bench.training.train import TrainConfig, train
from sizes import SMALL_A3D as SMALL


@pytest.fixture(scope="module")
def tiny_screw_dataset(tmp_path_factory) -> Path:
    root = tmp_path_factory.mktemp("data")
    return generate(GenerateConfig("screw", samples=20, workers=1, seed=3, out=str(root)), progress=False)


@pytest.fixture(scope="module")
def trained_screw_a3d(tiny_screw_dataset, tmp_path_factory) -> Path:
    out = tmp_path_factory.mktemp("run")
    cfg = TrainConfig(str(tiny_screw_dataset), str(out), steps=(40, 40, 40), batch_size=16, val_fraction=0.0,
                      val_every=20, checkpoint_every=10)
    train(A3DConfig.from_dict(SMALL), cfg, progress=False)
    return out


def test_context_arrays_hold_the_earlier_attempts_oldest_first():
    import numpy as np

    episode = np.array([0, 0, 0, 1])
    attempt = np.array([0, 1, 2, 0])
    has = np.array([True, False, True, True])
    sp = np.arange(12, dtype=np.float32).reshape(4, 3)
    motion = np.arange(24, dtype=np.float32).reshape(4, 6)
    cp, cd, cm, mask, cmo = context_arrays(episode, attempt, has, sp, sp, np.zeros((4, 12)), 3, motion)
    assert mask.tolist() == [[False, False], [True, False], [True, False], [False, False]]
    assert cp[2, 0].tolist() == sp[0].tolist() and cp[1, 0].tolist() == sp[0].tolist()
    assert cmo[2, 0].tolist() == motion[0].tolist() and cmo[2, 1].tolist() == motion[1].tolist()


def test_each_loss_falls_in_a_few_steps(trained_screw_a3d):
    hist = read_checkpoint(trained_screw_a3d / "last.pt")["history"]
    for stage in ("scoring", "proposal", "affordance"):
        losses = [r["loss"] for r in hist[stage]]
        first, last = sum(losses[:8]) / 8, sum(losses[-8:]) / 8
        assert last < 0.8 * first, f"{stage}: loss {first:.4f} -> {last:.4f}"
    assert (trained_screw_a3d / "curves.png").stat().st_size > 1000
    assert (trained_screw_a3d / "training.rrd").exists()


def test_checkpoint_round_trip_gives_identical_predictions(trained_screw_a3d, tiny_screw_dataset):
    from a3d_bench.models.networks import A3DModel

    model, ck = load_model(trained_screw_a3d / "model.pt", task="screw")
    assert ck["dataset"]["sha256"] and ck["dataset"]["schema_version"].startswith("1.")
    assert os.path.getsize(trained_screw_a3d / "model.pt") < 50e6
    data = prepare(tiny_screw_dataset, model.cfg, cache_dir=trained_screw_a3d, progress=False)
    x = index_inputs(data.inputs, [0])
    # the weights on disk, read without load_model, in a freshly initialised network
    raw = torch.load(trained_screw_a3d / "model.pt", weights_only=True)["model"]
    torch.manual_seed(123)
    fresh = A3DModel(model.cfg).eval()
    decide = lambda m: m.decide(x, generator=torch.Generator().manual_seed(5))  # noqa: E731
    untrained = decide(fresh)
    fresh.load_state_dict(raw)
    a, b = decide(model), decide(fresh)
    assert torch.equal(a["candidate_score"], b["candidate_score"]) and torch.equal(a["point_idx"], b["point_idx"])
    assert torch.equal(a["affordance"], b["affordance"])
    # a model that kept its initial (stale) weights would be told apart
    assert not torch.allclose(untrained["affordance"], a["affordance"], atol=1e-4)


def test_a3d_support_is_a_base_point_and_top_k_are_the_k_best(trained_screw_a3d):
    import numpy as np

    from a3d_bench.eval.runner import make_env
    from a3d_bench.methods import make_method
    from a3d_bench.models.inputs import observation_inputs, to_world_points

    env = make_env("screw", "train", {"max_attempts": 1})
    try:
        obs, _ = env.reset(seed=2)
        method = make_method("a3d", checkpoint=str(trained_screw_a3d / "model.pt"))
        method.reset(2)
        d = method.act(obs, [])
        # the support point is a point of the base part's observed cloud, in world coordinates
        nearest = np.linalg.norm(obs.base_points[:, :3] - d.action.point, axis=1).min()
        assert nearest < 1e-5, nearest
        assert abs(np.linalg.norm(d.action.direction) - 1.0) < 1e-6
        # the top-K points are exactly the K base points of highest affordance
        model = method.model
        x = observation_inputs(obs, [], model.cfg)
        out = model.decide(x, generator=torch.Generator().manual_seed(0))
        aff = out["affordance"][0]
        base = x["is_base"][0]
        k = model.cfg.top_k
        assert base[out["top_points"][0]].all()
        assert set(out["top_points"][0].tolist()) == set(torch.argsort(aff, descending=True)[:k].tolist())
        assert aff[out["top_points"][0]].min() >= aff[base].sort(descending=True).values[k - 1]
        cloud = to_world_points(x, x["points"][0, :, :3])
        assert np.allclose(np.sort(d.candidates, axis=0), np.sort(cloud[out["top_points"][0]].numpy(), axis=0))
    finally:
        env.close()


def test_mismatches_are_named(trained_screw_a3d, tiny_screw_dataset, tmp_path):
    with pytest.raises(CheckpointError, match="trained for task 'screw', not 'push'"):
        load_model(trained_screw_a3d / "model.pt", task="push")
    with pytest.raises(CheckpointError, match="n_points"):
        load_model(trained_screw_a3d / "model.pt", expect=A3DConfig.from_dict({**SMALL, "n_points": 512}))
    ck = read_checkpoint(trained_screw_a3d / "model.pt")
    ck["dataset"] = {**ck["dataset"], "schema_version": "2.0"}
    save_checkpoint(tmp_path / "future.pt", {k: v for k, v in ck.items() if k not in ("format", "format_version")})
    with pytest.raises(CheckpointError, match="schema '2.0'"):
        load_model(tmp_path / "future.pt")
    with pytest.raises(CheckpointError, match="not an a3d checkpoint"):
        torch.save({"weights": 1}, tmp_path / "other.pt")
        load_model(tmp_path / "other.pt")
    (tmp_path / "noise.pt").write_bytes(os.urandom(2000))
    with pytest.raises(CheckpointError, match="not a readable a3d checkpoint") as err:
        load_model(tmp_path / "noise.pt")
    assert "weights_only" not in str(err.value), "never suggest unpickling an untrusted file"
    with pytest.raises(DatasetError, match="for task 'screw'"):
        prepare(tiny_screw_dataset, A3DConfig(task="push"))
    with pytest.raises(CheckpointError, match="different model config"):  # resume with another architecture
        train(A3DConfig.from_dict({**SMALL, "n_points": 128}),
              TrainConfig(str(tiny_screw_dataset), str(trained_screw_a3d)), progress=False)


def test_killed_training_resumes_from_its_checkpoint(tiny_screw_dataset, tmp_path):
    from a3d_bench.faults import KILL_AFTER_ENV

    steps, mcfg = (6, 12, 6), A3DConfig.from_dict(SMALL)
    ref = tmp_path / "ref"
    train(mcfg, TrainConfig(str(tiny_screw_dataset), str(ref), steps=steps, batch_size=8, checkpoint_every=3), False)
    run = tmp_path / "run"
    code = (f"from a3d_bench.training.train import TrainConfig, train; from a3d_bench.models.config import A3DConfig; "
            f"train(A3DConfig.from_dict({SMALL!r}), TrainConfig({str(tiny_screw_dataset)!r}, {str(run)!r}, "
            f"steps={steps!r}, batch_size=8, checkpoint_every=3), False)")
    # checkpoints of this run: scoring step 3, then proposal steps 3 and 6: killed right after the third
    p = subprocess.run([sys.executable, "-c", code], start_new_session=True, env={**os.environ, KILL_AFTER_ENV: "3"})
    assert p.returncode == -signal.SIGKILL
    assert not (run / "model.pt").exists()
    killed_at = torch.load(run / "last.pt", weights_only=True)
    assert (killed_at["stage"], killed_at["step"]) == (1, 6)
    train(mcfg, TrainConfig(str(tiny_screw_dataset), str(run), steps=steps, batch_size=8, checkpoint_every=3), False)
    # finished steps are not run again: each stage's history holds every step exactly once
    hist = read_checkpoint(run / "last.pt")["history"]
    for stage, n in zip(("scoring", "proposal", "affordance"), steps):
        assert [r["step"] for r in hist[stage]] == list(range(1, n + 1)), stage
    assert {r["device"] for rows in hist.values() for r in rows} == {resolve_device("auto").type}
    a = torch.load(ref / "model.pt", weights_only=True)["model"]
    b = torch.load(run / "model.pt", weights_only=True)["model"]
    assert a.keys() == b.keys()
    for k in a:
        assert torch.allclose(a[k].float(), b[k].float(), atol=1e-5), k


def test_adapt_collects_fresh_attempts_and_resumes(trained_screw_a3d, tiny_screw_dataset, tmp_path):
    from a3d_bench.workflows.adapt import AdaptConfig, adapt

    out = tmp_path / "adapt"
    cfg = AdaptConfig(str(trained_screw_a3d / "model.pt"), str(tiny_screw_dataset), str(out), rounds=1, episodes=1,
                      updates=2, fresh_batch=4, offline_batch=4)
    before = torch.load(trained_screw_a3d / "model.pt", weights_only=True)["model"]
    adapt(cfg, progress=False)
    log = json.loads((out / "adapt.json").read_text())["rounds"]
    assert len(log) == 1 and log[0]["fresh_rows"] >= 1 and "scoring_loss" in log[0]
    assert log[0]["seconds"] > 0 and log[0]["threads"] >= 1
    after = torch.load(out / "model.pt", weights_only=True)["model"]
    assert any(not torch.equal(before[k], after[k]) for k in before), "fine-tuning must change the weights"
    first_round = (out / "fresh" / "round-0000.h5").stat().st_mtime_ns
    adapt(AdaptConfig(**{**cfg.__dict__, "rounds": 2}), progress=False)  # resumes: runs round 1 only
    rounds = json.loads((out / "adapt.json").read_text())["rounds"]
    assert len(rounds) == 2 and rounds[0] == log[0], "the finished round is kept, not re-run"
    assert (out / "fresh" / "round-0000.h5").stat().st_mtime_ns == first_round
    assert len(list((out / "fresh").glob("round-*.h5"))) == 2
    with pytest.raises(CheckpointError, match="updates"):
        adapt(AdaptConfig(**{**cfg.__dict__, "updates": 5}), progress=False)
    # the adapted checkpoint's card: the training record of the adapted model's card + the online phase
    card_script = Path(__file__).parents[2] / "scripts" / "checkpoint_card.py"
    for pt, run in ((trained_screw_a3d / "model.pt", trained_screw_a3d), (out / "model.pt", out)):
        done = subprocess.run([sys.executable, str(card_script), str(pt), str(run)], capture_output=True, text=True)
        assert done.returncode == 0, done.stderr[-2000:]
    base, card = (json.loads(p.read_text()) for p in (trained_screw_a3d / "model.json", out / "model.json"))
    assert card["core_hours"] == base["core_hours"] and card["steps_run"] == base["steps_run"]
    online = card["online_adaptation"]
    assert online["adapted_from"] == {"file": "model.pt", "sha256": base["sha256"]} != card["sha256"]
    assert online["rounds_run"] == 2 and online["episodes"] == 2 and online["fresh_rows"] == rounds[-1]["fresh_rows"]
    assert online["core_hours"] > 0 and online["rounds_without_timing"] == 0
    assert "--rounds 2 --episodes 1" in online["command"], online["command"]
    assert card["dataset"]["path"] == f"datasets/{card['dataset']['name']}/{card['dataset']['version']}"
    # adapting the adapted model again is a new run of its own rounds, not a resume of the old one's
    again = tmp_path / "adapt-again"
    adapt(AdaptConfig(**{**cfg.__dict__, "checkpoint": str(out / "model.pt"), "out": str(again)}), progress=False)
    assert len(json.loads((again / "adapt.json").read_text())["rounds"]) == 1
    assert (again / "fresh" / "round-0000.h5").exists()
    earlier = torch.load(again / "model.pt", weights_only=True)["earlier_adaptations"]
    assert [len(e["adapt_log"]) for e in earlier] == [2]
    done = subprocess.run([sys.executable, str(card_script), str(again / "model.pt"), str(again)], capture_output=True,
                          text=True)
    assert done.returncode == 0, done.stderr[-2000:]
    card2 = json.loads((again / "model.json").read_text())
    assert card2["online_adaptation"]["rounds_run"] == 1
    assert [e["rounds_run"] for e in card2["earlier_online_adaptations"]] == [2]
    assert card2["online_adaptation"]["adapted_from"]["sha256"] == card["sha256"]
    # shipping: the result copied over the model it adapted, its card written twice, names the model it came from
    import shutil

    shutil.copy(again / "model.pt", out / "model.pt")
    for _ in range(2):
        done = subprocess.run([sys.executable, str(card_script), str(out / "model.pt"), str(again)], capture_output=True,
                              text=True)
        assert done.returncode == 0, done.stderr[-2000:]
        shipped = json.loads((out / "model.json").read_text())
        assert shipped["online_adaptation"]["adapted_from"]["sha256"] == card["sha256"] != shipped["sha256"]
        assert [e["rounds_run"] for e in shipped["earlier_online_adaptations"]] == [2]

    other = tmp_path / "other" / "a3d-screw-train" / "1.0.0"  # another dataset (its manifest names another file)
    shutil.copytree(tiny_screw_dataset, other)
    man = json.loads((other / "manifest.json").read_text())
    (other / "manifest.json").write_text(json.dumps({**man, "sha256": "0" * 64}))
    fresh_out = tmp_path / "adapt-other"
    with pytest.raises(CheckpointError, match="not the file the checkpoint was trained on .*--rebuilt-data"):
        adapt(AdaptConfig(str(trained_screw_a3d / "model.pt"), str(other), str(fresh_out), rounds=1, episodes=1),
              progress=False)
    renamed = tmp_path / "other" / "a3d-screw-train" / "9.0.0"  # another version: named as such
    shutil.copytree(other, renamed)
    (renamed / "manifest.json").write_text(json.dumps({**man, "sha256": "0" * 64, "config": {**man["config"],
                                                                                            "version": "9.0.0"}}))
    with pytest.raises(CheckpointError, match="trained on dataset a3d-screw-train 1.0.0, not on a3d-screw-train 9.0.0"):
        adapt(AdaptConfig(str(trained_screw_a3d / "model.pt"), str(renamed), str(fresh_out), rounds=1, episodes=1),
              progress=False)
    assert not fresh_out.exists() or not any(fresh_out.iterdir()), "a refused dataset leaves nothing in --out"


def test_a3d_evaluates_and_logs_affordance_to_rerun(trained_screw_a3d, tmp_path):
    from a3d_bench.eval.runner import EvalConfig, evaluate

    rrd = tmp_path / "a3d.rrd"
    res = evaluate(EvalConfig("screw", "a3d", episodes=1, rounds=1,
                              method_kwargs={"checkpoint": str(trained_screw_a3d / "model.pt")}), out=tmp_path / "ev",
                   rerun=rrd, progress=False)
    assert res["summary"]["episodes"] == 1
    assert json.loads((tmp_path / "ev" / "config.json").read_text())["method_config"]["use_context"] is True
    import pandas as pd

    att = pd.read_csv(tmp_path / "ev" / "attempts.csv")
    # every attempt is a well-formed support on the base part (a tiny model's direction may still make the
    # gripper collide on its way in: a physical outcome, not a malformed action)
    malformed = {"off_part", "direction", "rotation", "nan", "shape", "type", "method_error"}
    assert len(att) >= 1 and not att["reason"].isin(malformed).any() and att["p_sp"].notna().all(), att["reason"]
    # and each was executed: the gripper closed on something (the base, or the table beside it when a
    # tiny model's direction misses; an attempt that holds anyway is a success with table contact)
    touched = att["contact_with"].fillna("").astype(str)
    assert (~touched.isin(["", "none"])).all(), touched.tolist()
    rerun = Path(sys.executable).with_name("rerun")
    printed = subprocess.run([str(rerun), "rrd", "print", str(rrd)], capture_output=True, text=True,
                             env={"RERUN_ANALYTICS": "0", "PATH": str(rerun.parent)}).stdout
    for entity in ("/world/parts/base", "/world/candidates", "/world/support/direction", "/world/displacement",
                   "/affordance/after"):
        assert f"- {entity} -" in printed, entity
    with pytest.raises(CheckpointError, match="no A3D checkpoint"):
        evaluate(EvalConfig("screw", "a3d-no-adapt", episodes=1, rounds=1,
                            method_kwargs={"checkpoint": str(tmp_path / "missing.pt")}), progress=False)


SHIPPED_TASKS = sorted(p.stem.split("-", 1)[1] for p in
                       (Path(__file__).parents[2] / "assets" / "checkpoints").glob("a3d-*.json"))


def test_a_rebuilt_offline_dataset_is_accepted_only_when_asked_and_only_if_it_is_a_rebuild():
    """Data files are not committed; a rebuild from the card may differ in a few episodes (another
    sha256). `rebuilt_data` accepts it when everything but the hash matches, nothing else."""
    from a3d_bench.workflows.adapt import check_offline_dataset

    trained_on = {"name": "a3d-pull-train", "version": "3.1.0", "task": "pull", "split": "train", "samples": 10000,
                  "catalog_digest": "b06331aa", "schema_version": "1.2", "sha256": "e6b5" + "0" * 60}
    check_offline_dataset(dict(trained_on), trained_on, False, "D")  # the same file
    rebuilt = {**trained_on, "sha256": "b308" + "0" * 60}
    with pytest.raises(CheckpointError, match="pass --rebuilt-data"):
        check_offline_dataset(rebuilt, trained_on, False, "D")
    check_offline_dataset(rebuilt, trained_on, True, "D")
    for key, value in (("samples", 3000), ("catalog_digest", "757000a4"), ("schema_version", "1.1")):
        with pytest.raises(CheckpointError, match=f"differs from that data in {key}, so it is not a rebuild"):
            check_offline_dataset({**rebuilt, key: value}, trained_on, True, "D")
    with pytest.raises(CheckpointError, match="not on a3d-pull-train 3.2.0"):
        check_offline_dataset({**rebuilt, "version": "3.2.0"}, trained_on, True, "D")


def test_the_card_counts_each_steps_threads_into_core_hours(trained_screw_a3d, tmp_path):
    """Every step records its seconds and torch threads; the checkpoint card sums seconds x threads,
    so a run resumed with another --threads is costed right."""
    import shutil

    hist = read_checkpoint(trained_screw_a3d / "last.pt")["history"]
    rows = [r for stage in ("scoring", "proposal", "affordance") for r in hist[stage]]
    assert rows and all(r["threads"] == torch.get_num_threads() and r["seconds"] > 0 for r in rows)
    run = tmp_path / "run"
    run.mkdir()
    ck = read_checkpoint(trained_screw_a3d / "last.pt")
    for r in ck["history"]["scoring"][:10]:  # as the part of a run that ran before a resume with --threads 4
        r["threads"] = 4
    save_checkpoint(run / "last.pt", ck)
    shutil.copy(trained_screw_a3d / "model.pt", run / "model.pt")
    card_script = Path(__file__).parents[2] / "scripts" / "checkpoint_card.py"
    done = subprocess.run([sys.executable, str(card_script), str(run / "model.pt"), str(run)],
                          capture_output=True, text=True)
    assert done.returncode == 0, done.stderr[-2000:]
    card = json.loads((run / "model.json").read_text())
    one = torch.get_num_threads()
    assert card["steps_by_threads"] == ({"4": 10, str(one): len(rows) - 10} if one != 4 else {"4": len(rows)})
    seconds = [r["seconds"] for r in ck["history"]["scoring"][:10]], [r["seconds"] for r in rows[10:]]
    assert card["core_hours"] == pytest.approx((4 * sum(seconds[0]) + one * sum(seconds[1])) / 3600, abs=1e-4)
    assert card["steps_without_timing"] == 0 and card["steps_run"] == {"scoring": 40, "proposal": 40, "affordance": 40}


@pytest.mark.parametrize("task", SHIPPED_TASKS)
def test_shipped_checkpoint_matches_its_card(task):
    from a3d_bench.methods import make_method

    import hashlib

    path = make_method("a3d").default_checkpoint(task)
    card = json.loads(path.with_suffix(".json").read_text())
    assert card["task"] == task and card["file"] == path.name
    assert path.stat().st_size < 50e6
    assert hashlib.sha256(path.read_bytes()).hexdigest() == card["sha256"]
    from a3d_bench import benchmark_version

    # every shipped A3D is of its task's benchmark version (1.0's from the 5.0.0 sets)
    assert card["benchmark_version"] == benchmark_version(task)
    model, ck = load_model(path, task=task)
    assert ck["dataset"]["sha256"] == card["dataset"]["sha256"]
    manifest = json.loads((Path(__file__).parents[2] / "datasets" / card["dataset"]["name"] /
                           card["dataset"]["version"] / "manifest.json").read_text())
    assert manifest["sha256"] == card["dataset"]["sha256"], "the card names the committed dataset manifest"
    assert manifest["config"]["task"] == task
    assert A3DConfig.from_dict(ck["model_config"]) == A3DConfig.from_dict(card["model_config"])
    m = make_method("a3d")
    m.bind(task)
    assert m.config()["trained_on_benchmark"] == benchmark_version(task) == card["benchmark_version"]
    assert m.config()["checkpoint_sha256"] == card["sha256"], "a stored cell names the checkpoint's content"
    assert not any(isinstance(mod, torch.nn.BatchNorm1d) for mod in m.model.modules()), "folded at load"
    assert m.model.cfg == model.cfg


def test_a_task_without_a_shipped_checkpoint_is_named(tmp_path, monkeypatch):
    import a3d_bench.methods.a3d as a3d
    from a3d_bench.methods import make_method

    monkeypatch.setattr(a3d.A3DSupport, "checkpoint_dir", tmp_path)
    with pytest.raises(CheckpointError, match="no A3D checkpoint for task 'push'"):
        make_method("a3d").bind("push")


def test_damaged_or_missing_data_and_empty_runs_are_refused(tiny_screw_dataset, tmp_path):
    import shutil

    from a3d_bench.errors import ConfigError

    flipped = tmp_path / "flipped" / "a3d-screw-train" / "1.0.0"
    shutil.copytree(tiny_screw_dataset, flipped)
    raw = bytearray((flipped / "data.h5").read_bytes())
    raw[len(raw) // 2] ^= 0xFF
    (flipped / "data.h5").write_bytes(bytes(raw))
    with pytest.raises(DatasetError, match="failed verification: .*sha256"):
        train(A3DConfig.from_dict(SMALL), TrainConfig(str(flipped), str(tmp_path / "run1"), steps=(1, 1, 1)), progress=False)
    card_only = tmp_path / "card" / "a3d-screw-train" / "1.0.0"
    shutil.copytree(tiny_screw_dataset, card_only)
    (card_only / "data.h5").unlink()
    with pytest.raises(DatasetError, match="no data.h5 .*rebuild it with the command"):
        train(A3DConfig.from_dict(SMALL), TrainConfig(str(card_only), str(tmp_path / "run2"), steps=(1, 1, 1)), progress=False)
    with pytest.raises(ConfigError, match="untrained model"):
        TrainConfig(str(tiny_screw_dataset), str(tmp_path / "run3"), steps=(0, 0, 0))
    with pytest.raises(ConfigError, match="leaves no validation rows"):
        train(A3DConfig.from_dict(SMALL), TrainConfig(str(tiny_screw_dataset), str(tmp_path / "run4"), steps=(1, 1, 1),
                                              val_fraction=0.01), progress=False)


def test_the_trained_model_acts_on_the_context(trained_screw_a3d, tiny_screw_dataset):
    """Two contexts whose displacements point opposite ways (the same failed support; the base pushed
    toward +x and turned one way vs toward -x and turned the other) move the context feature f_I of
    each network by more than 1 % of its size and change the scores of the same candidates (with
    the raw start-frame m, f_I moved by ~1e-4 relative and no decision changed)."""
    import h5py
    import numpy as np

    from a3d_bench.methods.base import ContextEntry
    from a3d_bench.models.inputs import observation_inputs
    from a3d_bench.tasks.observation import Observation
    from a3d_bench.tasks.support import make_action

    model, _ = load_model(trained_screw_a3d / "model.pt", task="screw", allow_other_benchmark=True)
    with h5py.File(tiny_screw_dataset / "data.h5") as f:
        obs = Observation(f["points"][0][: int(f["n_parts"][0])], f["p_op"][0], f["tool_state"][0],
                          f["tool_grasp"][0], ("base", "leg"), "screw")
        tried = make_action(f["points"][0, 0, 5, :3].astype(float), np.array([0.3, 0.0, 1.0]))
    xs = []
    for sign in (1.0, -1.0):
        motion = sign * np.array([0.03, 0.01, 0.0, 0.0, 0.0, np.radians(8.0)])
        xs.append(observation_inputs(obs, [ContextEntry(obs, tried, np.eye(4)[:3], 0.03, 8.0, "displaced", motion)],
                                     model.cfg))
    with torch.no_grad():
        for net in (model.scoring, model.proposal, model.affordance):
            a, b = net.scene(xs[0]).f_I[0], net.scene(xs[1]).f_I[0]
            rel = float((a - b).norm() / a.norm())
            assert rel > 0.01, f"{type(net).__name__}: f_I moves by {rel:.2e} of its size"
        out = model.decide(xs[0], generator=torch.Generator().manual_seed(0))
        s_a, s_b = (model.scoring.score(model.scoring.scene(x), out["candidate_idx"], out["candidate_dir"])
                    for x in xs)
    change = float((s_a - s_b).abs().mean())
    print(f"mean score change {change:.4f}")
    assert change > 1e-3, f"the candidates' scores barely depend on the context ({change:.2e})"
