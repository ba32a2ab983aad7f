"""A checkpoint trained on another benchmark version of its task refuses to load (the pick-up
checkpoints of benchmark 0.3 under pick-up 0.4), with the way out in the message; a task whose
version did not change keeps its checkpoints."""
from __future__ import annotations

from pathlib import Path

import pytest
import torch

from a3d_bench.models.checkpoint import CheckpointError, load_dp3, load_model

CKPT = Path(__file__).resolve().parents[2] / "assets" / "checkpoints"


def test_a_pickup_checkpoint_of_benchmark_03_refuses_and_says_how_to_go_on(tmp_path):
    with pytest.raises(CheckpointError, match=r"trained on pickup data of benchmark version 0\.3, and pickup is "
                                              r"benchmark 0\.4 now.*retrain.*allow_other_benchmark=true"):
        load_model(CKPT / "world-frame" / "a3d-pickup.pt", "pickup")
    model, meta = load_model(CKPT / "world-frame" / "a3d-pickup.pt", "pickup", allow_other_benchmark=True)
    assert meta["model_config"]["task"] == "pickup"
    # DP3 pick-up is retrained on pick-up 0.4 and loads; the same weights stamped 0.3 refuse
    _, ck = load_dp3(CKPT / "dp3-pickup.pt", "pickup")
    assert ck["benchmark_version"] == "0.4"
    old = {**ck, "benchmark_version": "0.3", "dataset": {**ck["dataset"], "benchmark_version": "0.3"}}
    torch.save(old, tmp_path / "dp3-pickup-0.3.pt")
    with pytest.raises(CheckpointError, match=r"pickup is benchmark 0\.4 now.*retrain"):
        load_dp3(tmp_path / "dp3-pickup-0.3.pt", "pickup")


@pytest.mark.parametrize("task", ["screw", "push", "pull"])
def test_the_other_tasks_checkpoints_still_load(task):
    load_model(CKPT / f"a3d-{task}.pt", task)
    load_dp3(CKPT / f"dp3-{task}.pt", task)
