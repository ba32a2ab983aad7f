"""Training DP3 by imitation on the successful support attempts of an interaction dataset.

The same HDF5 datasets as A3D; DP3 gets no interaction context (that is the point of the
baseline), so every successful attempt, first or later, is one (cloud, p_op) -> action example.
Optimiser and schedule as the DP3 authors': AdamW lr 1e-4, betas (0.95, 0.999), weight decay
1e-6, cosine schedule with 500 warm-up steps (diffusers' `get_scheduler`), an EMA of the weights
(the EMA is what is saved and evaluated). Resumable: OUT/last.pt every `checkpoint_every` steps
holds the weights, EMA, optimiser, schedule and history; batches are drawn from a generator seeded
by (seed, step), so a resumed run equals an uninterrupted one. It runs on the CPU or a GPU (`device`,
a3d_bench/torch_device.py: the same random draws on either). OUT/model.pt is the result,
OUT/curves.png the loss curves.
"""
from __future__ import annotations

import json
import time
from dataclasses import asdict, dataclass
from pathlib import Path

import h5py
import numpy as np
import torch
from tqdm.auto import tqdm

from ..provenance import DP3_MODEL
from ..seeds import dp3_batch_seed
from .. import benchmark_version
from ..data.schema import DatasetError
from ..faults import unit_written
from ..models.dp3 import DP3Config, DP3Policy, action_to_frame, policy_inputs
from ..operation_frame import HORIZONTAL_MOTION_TASKS
from ..torch_device import check_device_name, cpu_state, resolve_device
from ..models.checkpoint import DP3_KIND as KIND, CheckpointError, read_checkpoint, save_checkpoint
from .curves import write_curves
from ..data.store import dataset_identity, verify_dataset



@dataclass(frozen=True)
class DP3TrainConfig:
    dataset: str
    out: str
    steps: int = 3000
    batch_size: int = 64
    lr: float = 1e-4
    weight_decay: float = 1e-6
    warmup: int = 500
    ema_decay: float = 0.995
    seed: int = 0
    checkpoint_every: int = 200
    threads: int = 0
    device: str = "auto"  # auto (a GPU if torch sees one), cpu, cuda, cuda:N

    def __post_init__(self):
        for k in ("steps", "batch_size", "checkpoint_every"):
            v = getattr(self, k)
            if not isinstance(v, int) or isinstance(v, bool) or v < 1:
                raise ValueError(f"DP3TrainConfig.{k} must be a whole number >= 1, got {v!r}")
        if not (self.lr > 0 and 0 <= self.ema_decay < 1 and self.warmup >= 0):
            raise ValueError("lr must be > 0, ema_decay in [0, 1) and warmup >= 0")
        if bad_device := check_device_name(self.device):
            raise ValueError(f"DP3TrainConfig: {bad_device}")


def load_examples(path, mcfg: DP3Config) -> tuple[dict, dict]:
    """Tensors of the successful attempts with a support: xyz (R, n_points, 3) centred base cloud,
    state (R, state_inputs) and action (R, 6) [support point, direction], all in the model's frame
    (models/dp3.policy_inputs)."""
    ident = dataset_identity(path)
    verify_dataset(ident)
    from ..parts.catalog import Catalog  # as A3D's training (training/prepared.py): this catalog's furniture only

    Catalog.load().check_record(ident["task"], ident["catalog_version"], ident["catalog_digest"],
                                f"dataset {ident['name']} {ident['version']}")
    n_points = mcfg.n_points
    with h5py.File(Path(ident["path"]) / "data.h5", "r") as f:
        keep = np.nonzero(f["success"][...] & f["has_support"][...])[0]
        if len(keep) == 0:
            raise DatasetError(f"dataset {ident['name']} {ident['version']} has no successful supported attempt "
                               f"to imitate")
        if n_points > f["points"].shape[2]:
            raise DatasetError(f"n_points {n_points} exceeds the dataset's {f['points'].shape[2]} points per part")
        needs_grasp = mcfg.grasp_state or (mcfg.frame != "world" and mcfg.task in HORIZONTAL_MOTION_TASKS)
        if needs_grasp and "tool_grasp" not in f:
            raise DatasetError(f"dataset {ident['name']} {ident['version']} (schema {f.attrs['schema_version']}) has no "
                               f"tool_grasp column (schema 1.1), which this DP3 config's inputs need: regenerate it, or "
                               f"train with --set frame=world --set grasp_state=false")
        base = f["points"][keep, 0, :n_points, :3]  # a farthest-point prefix is the FPS subsample
        p_op, sp, sd = f["p_op"][keep], f["support_point"][keep], f["support_direction"][keep]
        grasp = f["tool_grasp"][keep] if "tool_grasp" in f else None
    xyz, state, frame = policy_inputs(mcfg, base, p_op, grasp)
    data = {"xyz": xyz, "state": state,
            "action": torch.as_tensor(action_to_frame(mcfg, sp, sd, frame), dtype=torch.float32)}
    return data, ident


def _ema(model: DP3Policy, decay: float):
    from torch.optim.swa_utils import AveragedModel, get_ema_multi_avg_fn

    return AveragedModel(model, multi_avg_fn=get_ema_multi_avg_fn(decay), use_buffers=True)


def train_dp3(mcfg: DP3Config, cfg: DP3TrainConfig, progress: bool = True) -> Path:
    from diffusers.optimization import get_scheduler

    device = resolve_device(cfg.device)
    if cfg.threads:
        torch.set_num_threads(cfg.threads)
    data, ident = load_examples(cfg.dataset, mcfg)
    if ident["task"] != mcfg.task:
        raise DatasetError(f"dataset {ident['name']} is for task {ident['task']!r}, the model for {mcfg.task!r}")
    out = Path(cfg.out)
    last = out / "last.pt"
    torch.manual_seed(cfg.seed)
    model = DP3Policy(mcfg)
    model.fit_normaliser(data["action"])
    model.to(device)
    ema = _ema(model, cfg.ema_decay)
    opt = torch.optim.AdamW(model.parameters(), lr=cfg.lr, betas=(0.95, 0.999), weight_decay=cfg.weight_decay)
    sched = get_scheduler("cosine", optimizer=opt, num_warmup_steps=cfg.warmup, num_training_steps=cfg.steps)
    noise = model.scheduler()
    step, history = 0, []
    if last.exists():
        ck = read_checkpoint(last)
        same_model = not DP3_MODEL.differences(ck.get("model_config") or {}, mcfg.to_dict())
        if (ck.get("kind") != KIND or not same_model or ck.get("dataset", {}).get("sha256") != ident["sha256"]
                or ck.get("train_config", {}).get("steps") != cfg.steps):
            raise CheckpointError(f"{last} belongs to another DP3 run (model config, dataset or steps differ); "
                                  f"use another --out")
        model.load_state_dict(ck["model"])
        ema.load_state_dict(ck["ema"])
        opt.load_state_dict(ck["optim"])
        sched.load_state_dict(ck["sched"])
        step, history = ck["step"], ck["history"]
    out.mkdir(parents=True, exist_ok=True)
    n = len(data["action"])
    bar = tqdm(total=cfg.steps, initial=step, desc=f"train dp3 {mcfg.task}", unit="step", disable=not progress)
    saved = 0
    while step < cfg.steps:
        t_step = time.perf_counter()
        g = torch.Generator().manual_seed(dp3_batch_seed(cfg.seed, step))
        idx = torch.randint(0, n, (min(cfg.batch_size, n),), generator=g)
        model.train()
        loss = model.loss(*(data[k][idx].to(device) for k in ("xyz", "state", "action")), noise, g)
        opt.zero_grad(set_to_none=True)
        loss.backward()
        opt.step()
        sched.step()
        ema.update_parameters(model)
        step += 1
        history.append({"step": step, "loss": float(loss.detach()), "lr": sched.get_last_lr()[0],
                        "seconds": time.perf_counter() - t_step, "threads": torch.get_num_threads(),
                        "device": device.type})
        bar.update(1)
        bar.set_postfix(loss=f"{float(loss.detach()):.4f}")
        if step % cfg.checkpoint_every == 0 and step < cfg.steps:
            _save(last, model, ema, mcfg, cfg, ident, step, history, opt, sched, n)
            saved += 1
            unit_written(saved)
    bar.close()
    _save(last, model, ema, mcfg, cfg, ident, step, history, opt, sched, n)
    write_curves(out, {"dp3": history})
    final = out / "model.pt"
    head = _record(mcfg, cfg, ident, n)
    save_checkpoint(final, {**head, "model": cpu_state(ema.module)})
    (out / "metrics.json").write_text(json.dumps({"dataset": head["dataset"], "examples": n,
                                                  "final_loss_mean_last_100": float(np.mean(
                                                      [h["loss"] for h in history[-100:]]))}, indent=1))
    return final


def _dataset_record(ident: dict) -> dict:
    return {k: ident.get(k) for k in ("name", "version", "sha256", "schema_version", "task", "split", "samples",
                                      "catalog_version", "catalog_digest", "code_version", "benchmark_version")}


def _record(mcfg, cfg, ident, n) -> dict:
    """What both the resumable last.pt and the final model.pt say about the run."""
    return {"kind": KIND, "model_config": mcfg.to_dict(), "train_config": asdict(cfg),
            "dataset": _dataset_record(ident), "examples": n,
            # the data's benchmark version (a checkpoint is of the version its data was made at), not this install's
            "benchmark_version": ident.get("benchmark_version") or benchmark_version(mcfg.task)}


def _save(path, model, ema, mcfg, cfg, ident, step, history, opt, sched, n) -> None:
    save_checkpoint(path, {**_record(mcfg, cfg, ident, n), "step": step, "history": history,
                           "model": cpu_state(model), "ema": cpu_state(ema), "optim": opt.state_dict(),
                           "sched": sched.state_dict()})
