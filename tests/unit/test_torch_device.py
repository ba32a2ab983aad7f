"""Where training runs (a3d_bench/torch_device.py): device names checked with the accepted ones named,
a GPU that is not there refused before anything is written, and random draws taken from the CPU
generator, so a run draws the numbers it drew before devices existed. The GPU path itself needs a GPU:
CI has none, so these tests run the CPU side and the refusals."""
from __future__ import annotations

import pytest
import torch
from typer.testing import CliRunner

from a3d_bench import torch_device as draws
from a3d_bench.cli import app
from a3d_bench.errors import ConfigError
from a3d_bench.models.config import A3DConfig
from a3d_bench.models.dp3 import DP3Config
from a3d_bench.training.dp3_train import DP3TrainConfig, train_dp3
from a3d_bench.training.train import TrainConfig, train

MISSING_GPU = f"cuda:{torch.cuda.device_count() + 1}"  # one more than this machine has


@pytest.mark.parametrize("name", ["tpu", "gpu", "cuda:x", ""])
def test_an_unknown_device_is_named_with_the_accepted_ones(name):
    with pytest.raises(ConfigError, match=r"not one of auto, cpu, cuda, cuda:N"):
        TrainConfig("d", "o", device=name)
    with pytest.raises(ValueError, match=r"not one of auto, cpu, cuda, cuda:N"):
        DP3TrainConfig("d", "o", device=name)


def test_auto_takes_a_gpu_only_when_torch_sees_one():
    assert draws.resolve_device("auto").type == ("cuda" if torch.cuda.is_available() else "cpu")
    assert draws.resolve_device("cpu") == torch.device("cpu")
    with pytest.raises(ConfigError, match=rf"{MISSING_GPU}.*CUDA device\(s\) here.*--device cpu or auto"):
        draws.resolve_device(MISSING_GPU)


def test_a_missing_gpu_is_refused_before_the_run_folder_is_made(tmp_path):
    out = tmp_path / "run"
    with pytest.raises(ConfigError, match="CUDA device"):
        train(A3DConfig.from_dict({"task": "screw"}), TrainConfig(str(tmp_path / "no-data"), str(out),
                                                                   device=MISSING_GPU), progress=False)
    with pytest.raises(ConfigError, match="CUDA device"):
        train_dp3(DP3Config.from_dict({"task": "screw"}), DP3TrainConfig(str(tmp_path / "no-data"), str(out),
                                                                          device=MISSING_GPU), progress=False)
    assert not out.exists()
    res = CliRunner().invoke(app, ["train", "-d", str(tmp_path / "no-data"), "-o", str(out), "--device", "tpu"])
    assert res.exit_code != 0 and "not one of auto, cpu, cuda, cuda:N" in res.output, res.output
    assert not out.exists()


def test_draws_come_from_the_generator_as_torch_draws_them():
    """The helpers give the numbers torch's own calls give with the same seeded CPU generator (what the
    training code called before it could run on a GPU), so CPU runs and their checkpoints are unchanged."""
    def g():
        return torch.Generator().manual_seed(7)

    cpu = torch.device("cpu")
    assert torch.equal(draws.randn((3, 4), g(), cpu), torch.randn((3, 4), generator=g()))
    assert torch.equal(draws.randint(10, (5,), g(), cpu), torch.randint(0, 10, (5,), generator=g()))
    w = torch.tensor([[0.0, 1.0, 1.0, 0.0], [1.0, 0.0, 0.0, 1.0]])
    got = draws.multinomial(w, 6, g())
    assert torch.equal(got, torch.multinomial(w, 6, replacement=True, generator=g()))
    assert bool((w.gather(1, got) > 0).all()), "only rows' non-zero entries are drawn"
