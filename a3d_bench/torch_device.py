"""Where training runs: the `--device` of `a3d-bench train` (auto, cpu, cuda, cuda:N) resolved to a
torch.device, and the helpers that keep a run's random draws the same on either device.

Every random draw of training (batch rows, yaw turns, cVAE noise, base points, DP3 noise and
timesteps) comes from a CPU generator seeded per step and is moved to the device after it is drawn:
a run on a GPU draws the same numbers as on the CPU (its arithmetic still differs in float
rounding), and a run resumed on the other device draws what it would have drawn. Checkpoints are
written with CPU tensors, so a model trained on a GPU loads anywhere.
"""
from __future__ import annotations

import re

import torch

from .errors import ConfigError

DEVICE_NAMES = ("auto", "cpu", "cuda", "cuda:N")


def check_device_name(name: str) -> str | None:
    """None if `name` is a device this module understands, else what is wrong with it."""
    if name in ("auto", "cpu", "cuda") or re.fullmatch(r"cuda:\d+", str(name)):
        return None
    return f"device {name!r} is not one of {', '.join(DEVICE_NAMES)}"


def resolve_device(name: str) -> torch.device:
    """`auto`: the first CUDA device if torch sees one, else the CPU; a CUDA device that is not
    there is an error, not a silent fall-back to the CPU."""
    bad = check_device_name(name)
    if bad:
        raise ConfigError(bad)
    if name == "auto":
        return torch.device("cuda" if torch.cuda.is_available() else "cpu")
    dev = torch.device(name)
    if dev.type == "cuda":
        n = torch.cuda.device_count() if torch.cuda.is_available() else 0
        if (dev.index or 0) >= n:
            raise ConfigError(f"device {name!r}: torch {torch.__version__} sees {n} CUDA device(s) here "
                              f"(a CPU build or no GPU); use --device cpu or auto")
    return dev


def to_device(batch: dict, device: torch.device) -> dict:
    """A batch dict with its tensors on `device` (other values as they are)."""
    return {k: v.to(device) if isinstance(v, torch.Tensor) else v for k, v in batch.items()}


def cpu_state(module: torch.nn.Module) -> dict:
    """The module's state dict as CPU tensors (what checkpoints hold)."""
    return {k: v.detach().cpu() for k, v in module.state_dict().items()}


def randn(shape, generator: torch.Generator | None, device: torch.device) -> torch.Tensor:
    """Standard normal noise drawn from `generator` (on its device) and moved to `device`."""
    if generator is None:
        return torch.randn(shape, device=device)
    return torch.randn(shape, generator=generator, device=generator.device).to(device)


def randint(high: int, shape, generator: torch.Generator | None, device: torch.device) -> torch.Tensor:
    if generator is None:
        return torch.randint(0, high, shape, device=device)
    return torch.randint(0, high, shape, generator=generator, device=generator.device).to(device)


def multinomial(weights: torch.Tensor, n: int, generator: torch.Generator | None) -> torch.Tensor:
    """Rows of `weights` sampled with replacement, drawn on the generator's device."""
    if generator is None:
        return torch.multinomial(weights, n, replacement=True)
    return torch.multinomial(weights.to(generator.device), n, replacement=True,
                             generator=generator).to(weights.device)
