"""DP3 on a tiny dataset generated with real physics: the DP3 authors' architecture facts, the
diffusers DDIM scheduler with their settings, the limits normaliser fitted and stored, training
that lowers the loss, an EMA that is what gets saved, a killed run that resumes to the same
weights, and the method's support on the base part."""
from __future__ import annotations

import os
import signal
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import torch

from a3d_bench.workflows.generate import GenerateConfig, generate
from a3d_bench.models.dp3 import DP3Config, DP3ConfigError, DP3Policy, PointNetEncoderXYZ
from a3d_bench.models.checkpoint import CheckpointError
from a3d_bench.models.checkpoint import load_dp3
from a3d_bench.training.dp3_train import DP3TrainConfig, load_examples, train_dp3

SMALL = dict(n_points=256, hidden_dim=64, n_blocks=2)


@pytest.fixture(scope="module")
def tiny_push_dataset(tmp_path_factory):
    root = tmp_path_factory.mktemp("data")
    return generate(GenerateConfig("push", samples=24, workers=1, seed=1, out=str(root)), progress=False)


@pytest.fixture(scope="module")
def trained_push_dp3(tiny_push_dataset, tmp_path_factory):
    out = tmp_path_factory.mktemp("dp3")
    train_dp3(DP3Config("push", **SMALL), DP3TrainConfig(str(tiny_push_dataset), str(out), steps=120, batch_size=16,
                                                         lr=1e-3, warmup=10, checkpoint_every=40), progress=False)
    return out


def test_encoder_and_scheduler_follow_the_dp3_authors():
    enc = PointNetEncoderXYZ(64)
    linears = [m for m in enc.modules() if isinstance(m, torch.nn.Linear)]
    assert [(m.in_features, m.out_features) for m in linears] == [(3, 64), (64, 128), (128, 256), (256, 64)]
    assert sum(isinstance(m, torch.nn.LayerNorm) for m in enc.modules()) == 4
    xyz = torch.randn(2, 100, 3)
    perm = xyz[:, torch.randperm(100)]
    assert torch.allclose(enc(xyz), enc(perm), atol=1e-5)  # max-pooled: the order of points does not matter
    from diffusers import DDIMScheduler

    s = DP3Policy(DP3Config()).scheduler()
    assert isinstance(s, DDIMScheduler) and s.config.num_train_timesteps == 100
    assert s.config.beta_schedule == "squaredcos_cap_v2" and s.config.clip_sample and s.config.prediction_type == "sample"
    with pytest.raises(DP3ConfigError, match="inference_steps"):
        DP3Config(inference_steps=200)
    with pytest.raises(DP3ConfigError, match="valid:"):
        DP3Config.from_dict({"task": "push", "horizon": 4})


def test_examples_are_the_successful_supported_attempts(tiny_push_dataset):
    import h5py

    data, ident = load_examples(tiny_push_dataset, DP3Config(task="push", n_points=256))
    with h5py.File(tiny_push_dataset / "data.h5", "r") as f:
        n = int((f["success"][...] & f["has_support"][...]).sum())
    assert len(data["action"]) == n > 0
    assert torch.allclose(data["xyz"].mean(1), torch.zeros(n, 3), atol=1e-5)  # centred clouds
    assert torch.allclose(data["action"][:, 3:].norm(dim=1), torch.ones(n), atol=1e-4)  # unit directions


def test_training_lowers_the_loss_and_saves_the_ema(trained_push_dp3, tiny_push_dataset):
    ck = torch.load(trained_push_dp3 / "last.pt", weights_only=True)
    assert len(ck["history"]) == 120
    model, meta = load_dp3(trained_push_dp3 / "model.pt", "push")
    data, _ = load_examples(tiny_push_dataset, DP3Config(task="push", n_points=256))
    torch.manual_seed(0)  # the trainer's initialisation (seed 0)
    init = DP3Policy(DP3Config("push", **SMALL))
    init.fit_normaliser(data["action"])

    def denoising_loss(m):  # on every example at 32 fixed (noise, step) draws
        g = torch.Generator().manual_seed(7)
        sched = m.scheduler()
        with torch.no_grad():
            return float(np.mean([m.loss(data["xyz"], data["state"], data["action"], sched, g) for _ in range(32)]))
    assert denoising_loss(model) < 0.6 * denoising_loss(init), (denoising_loss(model), denoising_loss(init))
    raw = ck["model"]
    # model.pt holds the EMA (differs from the raw weights) and the fitted normaliser
    assert any(not torch.equal(model.state_dict()[k], raw[k]) for k in raw if k.endswith("weight"))
    assert torch.allclose(model.act_lo, data["action"].min(0).values - 1e-3)
    assert torch.allclose(model.act_hi, data["action"].max(0).values + 1e-3)
    with pytest.raises(CheckpointError, match="not 'screw'"):
        load_dp3(trained_push_dp3 / "model.pt", "screw")
    # the sampler: 10 DDIM steps, actions inside the normaliser's limits, seeded
    a = model.sample(data["xyz"][:3], data["state"][:3], torch.Generator().manual_seed(1))
    b = model.sample(data["xyz"][:3], data["state"][:3], torch.Generator().manual_seed(1))
    assert a.shape == (3, 6) and torch.equal(a, b)
    assert (a >= model.act_lo - 1e-6).all() and (a <= model.act_hi + 1e-6).all()


def test_killed_dp3_training_resumes_to_the_same_weights(tiny_push_dataset, trained_push_dp3, tmp_path):
    from a3d_bench.faults import KILL_AFTER_ENV

    run = tmp_path / "run"
    code = ("from a3d_bench.training.dp3_train import DP3TrainConfig, train_dp3; "
            "from a3d_bench.models.dp3 import DP3Config; "
            f"train_dp3(DP3Config('push', **{SMALL!r}), DP3TrainConfig({str(tiny_push_dataset)!r}, {str(run)!r}, "
            "steps=120, batch_size=16, lr=1e-3, warmup=10, checkpoint_every=40), False)")
    p = subprocess.run([sys.executable, "-c", code], start_new_session=True, env={**os.environ, KILL_AFTER_ENV: "2"})
    assert p.returncode == -signal.SIGKILL
    assert torch.load(run / "last.pt", weights_only=True)["step"] == 80 and not (run / "model.pt").exists()
    train_dp3(DP3Config("push", **SMALL), DP3TrainConfig(str(tiny_push_dataset), str(run), steps=120, batch_size=16,
                                                         lr=1e-3, warmup=10, checkpoint_every=40), progress=False)
    hist = torch.load(run / "last.pt", weights_only=True)["history"]
    assert [h["step"] for h in hist] == list(range(1, 121))  # the first 80 steps were not run again
    a = torch.load(trained_push_dp3 / "model.pt", weights_only=True)["model"]
    b = torch.load(run / "model.pt", weights_only=True)["model"]
    for k in a:
        assert torch.allclose(a[k].float(), b[k].float(), atol=1e-5), k
    with pytest.raises(CheckpointError, match="another DP3 run"):
        train_dp3(DP3Config("push", **{**SMALL, "n_blocks": 3}),
                  DP3TrainConfig(str(tiny_push_dataset), str(run), steps=120, batch_size=16), progress=False)


def test_dp3_method_supports_on_the_base_part(trained_push_dp3, tmp_path):
    from a3d_bench.eval.protocol import run_episode
    from a3d_bench.eval.runner import make_env
    from a3d_bench.methods import make_method

    env = make_env("push", "train", {"max_attempts": 2})
    try:
        obs, _ = env.reset(seed=3)
        m = make_method("dp3", checkpoint=str(trained_push_dp3 / "model.pt"))
        m.reset(3)
        d = m.act(obs, [])
        assert np.linalg.norm(obs.base_points[:, :3] - d.action.point, axis=1).min() < 1e-6
        assert abs(np.linalg.norm(d.action.direction) - 1) < 1e-6 and d.action.direction[2] >= 0
        rec = run_episode(env, make_method("dp3", checkpoint=str(trained_push_dp3 / "model.pt")), 3)
        assert all(a.result.valid or a.result.reason in ("collision", "unreachable") for a in rec.attempts)
        assert (make_method("dp3", checkpoint=str(trained_push_dp3 / "model.pt")).config()["checkpoint"]
                .endswith("model.pt"))
    finally:
        env.close()
    with pytest.raises(CheckpointError, match="no DP3 checkpoint for task 'pickup'.*train --method dp3"):
        make_method("dp3", checkpoint=str(tmp_path / "missing.pt")).bind("pickup")


SHIPPED_DP3 = sorted((Path(__file__).parents[2] / "assets" / "checkpoints").glob("dp3-*.pt"))


@pytest.mark.parametrize("pt", SHIPPED_DP3, ids=[p.stem for p in SHIPPED_DP3])
def test_shipped_dp3_checkpoints_match_their_cards(pt):
    """Every shipped DP3 matches its card (benchmark 1.0's from the 5.0.0 sets)."""
    import hashlib
    import json

    from a3d_bench import benchmark_version

    card = json.loads(pt.with_suffix(".json").read_text())
    assert card["sha256"] == hashlib.sha256(pt.read_bytes()).hexdigest() and pt.stat().st_size < 20e6
    model, ck = load_dp3(pt, card["task"])
    assert ck["dataset"]["sha256"] == card["dataset"]["sha256"]
    assert ck["benchmark_version"] == card["benchmark_version"] == benchmark_version(card["task"])
    assert ck["model_config"] == card["model_config"] and pt.name == f"dp3-{card['task']}.pt"
    assert model.cfg == DP3Config.from_dict(card["model_config"])


def test_a_batch_of_samples_starts_with_the_single_draw():
    """The start-pose rule asks DP3 for 32 samples; the first of each input's is the sample a single
    draw gives (the same generator state), so with the check off, or a clear first sample, the
    support is the one DP3 makes alone."""
    torch.manual_seed(0)
    policy = DP3Policy(DP3Config("push", n_points=64)).eval()
    xyz, state = torch.randn(2, 64, 3), torch.randn(2, policy.cfg.state_inputs)
    with torch.no_grad():
        one = policy.sample(xyz, state, torch.Generator().manual_seed(5))
        many = policy.sample(xyz, state, torch.Generator().manual_seed(5), samples=4)
    assert many.shape == (8, 6)
    torch.testing.assert_close(many[[0, 4]], one)
    assert not torch.allclose(many[1], many[0])
