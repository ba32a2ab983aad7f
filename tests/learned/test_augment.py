"""Yaw augmentation on inputs prepared from a tiny real push dataset: the cached backbone geometry
stays valid for the turned cloud, the context motion turns with it, a turn and its inverse give the
inputs back, and a training run with it records the setting and refuses a bad one."""
from __future__ import annotations

import math
from pathlib import Path

import pytest
import torch

from a3d_bench.workflows.generate import GenerateConfig, generate
from a3d_bench.errors import ConfigError
from a3d_bench.models.config import A3DConfig
from a3d_bench.models.networks import point_motion
from a3d_bench.models.pointnet2 import compute_geometry
from a3d_bench.training.augment import random_yaw, turn_inputs, yaw_matrices
from a3d_bench.models.checkpoint import read_checkpoint
from a3d_bench.training.prepared import prepare
from a3d_bench.training.train import TrainConfig, train
from sizes import SMALL_A3D as SMALL



@pytest.fixture(scope="module")
def push_data(tmp_path_factory) -> Path:
    root = tmp_path_factory.mktemp("data")
    return generate(GenerateConfig("push", samples=16, workers=1, seed=5, out=str(root)), progress=False)


@pytest.fixture(scope="module")
def prepared(push_data, tmp_path_factory):
    cfg = A3DConfig.from_dict({**SMALL, "task": "push"})
    return cfg, prepare(str(push_data), cfg, cache_dir=tmp_path_factory.mktemp("cache"), progress=False)


def test_yaw_matrices_turn_x_to_y_and_keep_z():
    r = yaw_matrices(torch.tensor([math.pi / 2]))[0]
    assert torch.allclose(r @ torch.tensor([1.0, 0, 0]), torch.tensor([0.0, 1, 0]), atol=1e-6)
    assert torch.allclose(r @ torch.tensor([0.0, 0, 1]), torch.tensor([0.0, 0, 1]), atol=1e-6)
    a = random_yaw(1000, 30.0, torch.Generator().manual_seed(0))
    assert a.abs().max() <= math.radians(30.0) and a.std() > 0.2


def test_the_cached_geometry_is_that_of_the_turned_cloud(prepared):
    cfg, data = prepared
    x, _ = data.rows(torch.arange(len(data)))
    turned = turn_inputs(x, random_yaw(len(data), 180.0, torch.Generator().manual_seed(1)), cfg)
    assert not torch.allclose(turned["points"][..., :2], x["points"][..., :2])
    assert torch.equal(turned["points"][..., 2], x["points"][..., 2]), "z is untouched"
    sizes = (cfg.n_base, cfg.n_points - cfg.n_base)
    geo = compute_geometry(turned["points"][..., :3].contiguous(), cfg.sa, sizes)
    for k, v in geo.items():
        if k.startswith("weight"):  # inverse-distance weights: float noise where a point is its centroid
            assert torch.allclose(v, x[k], atol=1e-2), k
        else:  # indices: equal but for float ties at a ball's radius
            assert (v == x[k]).float().mean() > 0.999, k
    # normals stay unit, directions turn with the cloud (same angle to the support point's normal)
    assert torch.allclose(turned["points"][..., 3:6].norm(dim=-1), x["points"][..., 3:6].norm(dim=-1), atol=1e-5)
    n0 = x["points"][torch.arange(len(data)), x["sp_idx"], 3:6]
    n1 = turned["points"][torch.arange(len(data)), x["sp_idx"], 3:6]
    assert torch.allclose((n0 * x["direction"]).sum(-1), (n1 * turned["direction"]).sum(-1), atol=1e-5)


def test_the_context_motion_turns_with_the_cloud(prepared):
    cfg, data = prepared
    x, _ = data.rows(torch.arange(len(data)))
    assert x["ctx_mask"].any(), "the tiny dataset holds later attempts with a context"
    angles = random_yaw(len(data), 180.0, torch.Generator().manual_seed(2))
    turned = turn_inputs(x, angles, cfg)
    r = yaw_matrices(angles)
    v0 = point_motion(x["points"][..., :3], x["ctx_m"], cfg)
    v1 = point_motion(turned["points"][..., :3], turned["ctx_m"], cfg)
    unclipped = (v0.abs() < cfg.displacement_clip * 0.7).all(-1) & (v1.abs() < cfg.displacement_clip * 0.7).all(-1)
    expect = torch.einsum("bij,bqhj->bqhi", r, v0)
    assert unclipped.float().mean() > 0.5
    assert torch.allclose(v1[unclipped], expect[unclipped], atol=1e-4)


def test_a_turn_and_its_inverse_give_the_inputs_back(prepared):
    cfg, data = prepared
    x, _ = data.rows(torch.arange(len(data)))
    a = random_yaw(len(data), 90.0, torch.Generator().manual_seed(3))
    back = turn_inputs(turn_inputs(x, a, cfg), -a, cfg)
    for k in ("points", "direction", "ctx_direction"):
        assert torch.allclose(back[k], x[k], atol=1e-5), k
    assert torch.equal(back["sp_idx"], x["sp_idx"]) and torch.equal(back["group1"], x["group1"])


def test_training_with_yaw_augmentation_records_it(push_data, tmp_path):
    with pytest.raises(ConfigError, match="augment_yaw must be in \\[0, 180\\] deg, got 200"):
        TrainConfig(str(push_data), str(tmp_path), steps=(1, 1, 1), augment_yaw=200)
    cfg = TrainConfig(str(push_data), str(tmp_path), steps=(6, 6, 6), batch_size=8, val_fraction=0.0,
                      val_every=3, checkpoint_every=3, augment_yaw=180.0)
    # in the operation frame a turn about gravity would only move the scene against the tool's axis
    with pytest.raises(ConfigError, match="already turns with the scene"):
        train(A3DConfig.from_dict({**SMALL, "task": "push"}), cfg, progress=False)
    assert not (tmp_path / "last.pt").exists()  # refused before anything is written
    train(A3DConfig.from_dict({**SMALL, "task": "push", "frame": "world"}), cfg, progress=False)
    ck = read_checkpoint(tmp_path / "model.pt")
    assert ck["train_config"]["augment_yaw"] == 180.0


def test_the_cli_refuses_yaw_augmentation_for_dp3(push_data, tmp_path):
    from typer.testing import CliRunner

    from a3d_bench.cli import app

    res = CliRunner().invoke(app, ["train", "--method", "dp3", "--dataset", str(push_data), "--out",
                                   str(tmp_path / "run"), "--augment-yaw", "90"])
    assert res.exit_code != 0
    assert "--augment-yaw 90.0 is an A3D training option" in res.output
    assert not (tmp_path / "run").exists(), "refused before anything is written"
