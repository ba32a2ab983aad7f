"""A checkpoint trained on another benchmark version of its task refuses to load, by name and with
the way out in the message (benchmark 1.0: every 0.x checkpoint); one of this version loads. The
checkpoints are written here from freshly initialised networks with the records a training run
writes (what is tested is the version rule, not what a network learned)."""
from __future__ import annotations

import pytest
import torch

from a3d_bench import benchmark_version
from a3d_bench.data.schema import SCHEMA_VERSION
from a3d_bench.models.networks import A3DModel
from a3d_bench.models.checkpoint import DP3_KIND, CheckpointError, load_dp3, load_model, save_checkpoint
from a3d_bench.models.config import A3DConfig
from a3d_bench.models.dp3 import DP3Config, DP3Policy
from a3d_bench.parts.catalog import Catalog
from sizes import SMALL_A3D


def _a3d_checkpoint(path, task: str, version: str):
    cat = Catalog.load()
    cfg = A3DConfig.from_dict({**SMALL_A3D, "task": task})
    ds = {"name": f"a3d-{task}-train", "version": "1.0.0", "schema_version": SCHEMA_VERSION,
          "benchmark_version": version, "catalog_version": cat.catalog_version,
          "catalog_digest": cat.task_digest(task)}
    save_checkpoint(path, {"model_config": cfg.to_dict(), "model": A3DModel(cfg).state_dict(), "dataset": ds})
    return path


def _dp3_checkpoint(path, task: str, version: str):
    cfg = DP3Config(task)
    ds = {"name": f"a3d-{task}-train", "version": "1.0.0", "schema_version": SCHEMA_VERSION,
          "benchmark_version": version}
    save_checkpoint(path, {"kind": DP3_KIND, "model_config": cfg.to_dict(), "model": DP3Policy(cfg).state_dict(),
                           "dataset": ds, "benchmark_version": version})
    return path


@pytest.mark.parametrize("old", ["0.3", "0.4"])
def test_a_checkpoint_of_benchmark_0x_refuses_and_says_how_to_go_on(tmp_path, old):
    torch.manual_seed(0)
    path = _a3d_checkpoint(tmp_path / "a3d.pt", "pickup", old)
    with pytest.raises(CheckpointError, match=rf"trained on pickup data of benchmark version {old}, and pickup is "
                                              rf"benchmark 1\.0 now.*retrain.*allow_other_benchmark=true"):
        load_model(path, "pickup")
    _, meta = load_model(path, "pickup", allow_other_benchmark=True)  # run anyway: not a benchmark number
    assert meta["model_config"]["task"] == "pickup"
    with pytest.raises(CheckpointError, match=rf"benchmark version {old}, and screw is benchmark 1\.0 now.*retrain"):
        load_dp3(_dp3_checkpoint(tmp_path / "dp3.pt", "screw", old), "screw")


@pytest.mark.parametrize("task", ["screw", "push", "pull", "pickup"])
def test_a_checkpoint_of_this_benchmark_loads(tmp_path, task):
    assert benchmark_version(task) == "1.0"
    load_model(_a3d_checkpoint(tmp_path / "a3d.pt", task, "1.0"), task)
    load_dp3(_dp3_checkpoint(tmp_path / "dp3.pt", task, "1.0"), task)


def test_one_checkpoint_argument_names_a_file_per_task(tmp_path):
    """`checkpoint=DIR/a3d-{task}/model.pt` binds each task to its own file (a selection or a run over
    several tasks with one argument); the bound config names the task's file and its content."""
    from a3d_bench.digest import sha256_file
    from a3d_bench.methods import make_method

    torch.manual_seed(0)
    for task in ("push", "pull"):
        (tmp_path / f"a3d-{task}").mkdir()
        _a3d_checkpoint(tmp_path / f"a3d-{task}" / "model.pt", task, "1.0")
    m = make_method("a3d", checkpoint=str(tmp_path / "a3d-{task}" / "model.pt"))
    for task in ("push", "pull"):
        m.bind(task)
        assert m.model.cfg.task == task
        assert m.config()["checkpoint_sha256"] == sha256_file(tmp_path / f"a3d-{task}" / "model.pt")
    with pytest.raises(CheckpointError, match=r"no A3D checkpoint for task 'screw' at .*a3d-screw/model\.pt"):
        m.bind("screw")
