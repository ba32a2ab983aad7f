"""`a3d-bench train --method a3d`: the three stages in the paper's order, resumable.

Each stage trains its own network (the others frozen, in eval mode) with Adam, weight decay and a
StepLR schedule, for `steps` updates or until the learning rate falls below `min_lr`, on the CPU or a
GPU (`device`, a3d_bench/torch_device.py: the same random draws on either). Batches are
drawn with a generator seeded from (seed, stage, step), so a resumed run draws the same batches
as an uninterrupted one. `OUT/last.pt` is rewritten every `checkpoint_every` steps and at each
stage end; `OUT/model.pt` (weights and metadata only, no optimiser) when all stages are done;
`OUT/curves.png` and `OUT/training.rrd` (Rerun scalars) hold train/validation curves.
"""
from __future__ import annotations

import json
import time
from dataclasses import asdict, dataclass, field
from pathlib import Path

import torch
from tqdm.auto import tqdm

from ..provenance import A3D_MODEL
from ..seeds import a3d_batch_seed
from ..faults import unit_written
from ..errors import ConfigError
from ..models.config import A3DConfig
from ..models.networks import A3DModel
from ..torch_device import check_device_name, cpu_state, resolve_device, to_device
from .augment import augment_batch
from ..models.checkpoint import CheckpointError, read_checkpoint, save_checkpoint
from .curves import write_curves
from .losses import LOSSES, STAGES, network_of, stage_rows
from .prepared import PreparedData, prepare


@dataclass(frozen=True)
class TrainConfig:
    dataset: str
    out: str
    steps: tuple[int, int, int] = (1500, 1500, 1500)  # scoring, proposal, affordance
    batch_size: int = 64
    lr: float = 1e-3
    weight_decay: float = 1e-5
    lr_step: int = 500
    lr_gamma: float = 0.9
    min_lr: float = 5e-7
    val_fraction: float = 0.1
    val_every: int = 100
    val_batches: int = 4
    checkpoint_every: int = 50
    seed: int = 0
    threads: int = 0  # 0 = torch's default
    augment_yaw: float = 0.0  # deg: each training row turned about z by U(-a, a) (training/augment.py); 0 = off
    device: str = "auto"  # auto (a GPU if torch sees one), cpu, cuda, cuda:N
    extra: dict = field(default_factory=dict)  # free-form notes stored with the checkpoint

    def __post_init__(self):
        object.__setattr__(self, "steps", tuple(int(s) for s in self.steps))
        errs = []
        if len(self.steps) != 3 or min(self.steps) < 0:
            errs.append(f"steps must be 3 non-negative numbers (scoring, proposal, affordance), got {self.steps}")
        elif sum(self.steps) == 0:
            errs.append("steps 0,0,0 would write an untrained model; give at least one stage > 0 updates")
        for k in ("batch_size", "lr_step", "val_every", "val_batches", "checkpoint_every"):
            if getattr(self, k) < 1:
                errs.append(f"{k} must be >= 1, got {getattr(self, k)}")
        if not 0 <= self.val_fraction < 1:
            errs.append(f"val_fraction must be in [0, 1), got {self.val_fraction}")
        if not 0 <= self.augment_yaw <= 180:
            errs.append(f"augment_yaw must be in [0, 180] deg, got {self.augment_yaw}")
        if bad_device := check_device_name(self.device):
            errs.append(bad_device)
        if self.lr <= 0 or not 0 < self.lr_gamma <= 1:
            errs.append(f"need lr > 0 and 0 < lr_gamma <= 1, got {self.lr}, {self.lr_gamma}")
        if errs:
            raise ConfigError("invalid train config: " + "; ".join(errs))

    def resume_identity(self) -> dict:
        d = asdict(self)
        for k in ("dataset", "out", "threads", "device", "val_every", "checkpoint_every", "extra", "steps"):
            d.pop(k)
        return d


def _batch(data: PreparedData, rows: torch.Tensor, size: int, g: torch.Generator):
    return data.rows(rows[torch.randint(len(rows), (size,), generator=g)])


def _on(device: torch.device, x: dict, y: dict) -> tuple[dict, dict]:
    return to_device(x, device), to_device(y, device)


@torch.no_grad()
def validate(model: A3DModel, stage: str, data: PreparedData, rows: torch.Tensor, cfg: TrainConfig,
             seed: int) -> dict:
    if len(rows) == 0:
        return {}
    model.eval()
    out: dict[str, float] = {}
    n = 0
    for i in range(cfg.val_batches):
        lo = i * cfg.batch_size
        if lo >= len(rows):
            break
        r = rows[lo: lo + cfg.batch_size]
        g = torch.Generator().manual_seed(seed + i)
        loss, metrics = LOSSES[stage](model, *_on(next(model.parameters()).device, *data.rows(r)), g)
        for k, v in {"loss": float(loss), **metrics}.items():
            out[k] = out.get(k, 0.0) + v * len(r)
        n += len(r)
    return {k: v / n for k, v in out.items()}


def train(model_cfg: A3DConfig, cfg: TrainConfig, progress: bool = True) -> Path:
    """Train (or resume, or recognise as finished) and return the path of model.pt."""
    if cfg.augment_yaw and model_cfg.frame == "operation":
        raise ConfigError(f"augment_yaw {cfg.augment_yaw:g} turns the scene about gravity, but the model's inputs are "
                          f"in the operation frame, which already turns with the scene (its x axis is the tool's): "
                          f"a turn would only move the scene against the tool's axis. Leave --augment-yaw out, or "
                          f"train in the world frame with --set frame=world")
    device = resolve_device(cfg.device)  # before anything is written: a missing GPU leaves no run folder
    if cfg.threads:
        torch.set_num_threads(cfg.threads)
    out = Path(cfg.out)
    out.mkdir(parents=True, exist_ok=True)
    data = prepare(cfg.dataset, model_cfg, cache_dir=out, progress=progress)
    if len(data) == 0:
        raise ConfigError(f"dataset {cfg.dataset} has no rows with a support action to train on")
    with torch.random.fork_rng():  # seeded initial weights, without touching the caller's RNG
        torch.manual_seed(cfg.seed)
        model = A3DModel(model_cfg).to(device)  # initialised on the CPU: the same weights on any device
    state = {"stage": 0, "step": 0, "history": {s: [] for s in STAGES}, "val": {}}
    last = out / "last.pt"
    if last.exists():
        ck = read_checkpoint(last)
        _check_resume(ck, model_cfg, cfg, data.dataset, last)
        model.load_state_dict(ck["model"])
        state = {k: ck[k] for k in ("stage", "step", "history", "val")}
        state["optim"], state["sched"] = ck.get("optim"), ck.get("sched")
    train_rows, val_rows = data.split(cfg.val_fraction, cfg.seed)
    if cfg.val_fraction > 0 and len(val_rows) == 0:
        raise ConfigError(f"val_fraction {cfg.val_fraction} of the {len(data)} usable rows of {cfg.dataset} leaves no "
                          f"validation rows: generate more samples, or pass --val-fraction 0 to train without "
                          f"validation")
    saved = 0  # checkpoints written by this run (the fault-injection kill point counts them)
    for si, stage in enumerate(STAGES):
        if si < state["stage"]:
            continue
        net = network_of(model, stage)
        opt = torch.optim.Adam(net.parameters(), lr=cfg.lr, weight_decay=cfg.weight_decay)
        sched = torch.optim.lr_scheduler.StepLR(opt, step_size=cfg.lr_step, gamma=cfg.lr_gamma)
        start = 0
        if si == state["stage"] and state.get("optim") is not None:
            opt.load_state_dict(state["optim"])
            sched.load_state_dict(state["sched"])
            start = state["step"]
        rows, vrows = stage_rows(stage, data.targets, train_rows), stage_rows(stage, data.targets, val_rows)
        if len(rows) == 0:
            raise ConfigError(f"stage {stage}: the dataset has no training rows for it "
                              f"({'no successful attempts' if stage == 'proposal' else 'empty'})")
        total = cfg.steps[si]
        bar = tqdm(total=total, initial=start, desc=f"train {stage}", unit="step", disable=not progress)
        step = start
        while step < total and opt.param_groups[0]["lr"] >= cfg.min_lr:
            t_step = time.perf_counter()
            g = torch.Generator().manual_seed(a3d_batch_seed(cfg.seed, si, step))
            x, y = _batch(data, rows, cfg.batch_size, g)
            x, y = _on(device, augment_batch(x, cfg.augment_yaw, g, model_cfg), y)
            model.eval()
            net.train()
            loss, metrics = LOSSES[stage](model, x, y, g)
            opt.zero_grad(set_to_none=True)
            loss.backward()
            opt.step()
            sched.step()
            step += 1
            state["history"][stage].append({"step": step, "loss": float(loss.detach()), **metrics,
                                            "lr": opt.param_groups[0]["lr"],
                                            "seconds": time.perf_counter() - t_step,  # training cost,
                                            "threads": torch.get_num_threads(),  # per step: a resume may differ
                                            "device": device.type})
            if step % cfg.val_every == 0 or step == total:
                v = validate(model, stage, data, vrows, cfg, cfg.seed)
                state["history"][stage][-1].update({f"val_{k}": x for k, x in v.items()})
                state["val"][stage] = v
                write_curves(out, state["history"])
            bar.update(1)
            bar.set_postfix(loss=f"{float(loss.detach()):.4f}", **{k: f"{v:.3f}" for k, v in list(metrics.items())[:2]})
            if step % cfg.checkpoint_every == 0 and step < total:
                _save(last, model, model_cfg, cfg, data, si, step, state, opt, sched)
                saved += 1
                unit_written(saved)
        bar.close()
        if not state["history"][stage] or "val_loss" not in state["history"][stage][-1]:
            state["val"][stage] = validate(model, stage, data, vrows, cfg, cfg.seed)
        state["optim"] = None
        _save(last, model, model_cfg, cfg, data, si + 1, 0, state, None, None)
        state["stage"], state["step"] = si + 1, 0
    write_curves(out, state["history"])
    final = out / "model.pt"
    _save(final, model, model_cfg, cfg, data, len(STAGES), 0, state, None, None, history=False)
    (out / "metrics.json").write_text(json.dumps({"dataset": data.dataset, "val": state["val"],
                                                  "train_rows": len(train_rows), "val_rows": len(val_rows)},
                                                 indent=1))
    return final


def _save(path, model, model_cfg, cfg, data, stage, step, state, opt, sched, history=True) -> None:
    save_checkpoint(path, {
        "model_config": model_cfg.to_dict(), "train_config": {**asdict(cfg), "steps": list(cfg.steps)},
        "dataset": data.dataset, "stage": stage, "step": step, "val": state["val"],
        "history": state["history"] if history else {}, "model": cpu_state(model),
        "optim": opt.state_dict() if opt is not None else None,
        "sched": sched.state_dict() if sched is not None else None})


def _check_resume(ck: dict, model_cfg: A3DConfig, cfg: TrainConfig, dataset: dict, path: Path) -> None:
    # a run started before a model-config key existed was made at its declared default (provenance.A3D_MODEL)
    diff = A3D_MODEL.differences(ck["model_config"], model_cfg.to_dict())
    if diff:
        raise CheckpointError(f"{path} was started with a different model config (differs in {diff}); "
                              f"use another --out or the same config")
    old_t = dict(ck["train_config"])
    old_t["steps"] = tuple(old_t["steps"])
    old_id = TrainConfig(**old_t).resume_identity()
    new_id = cfg.resume_identity()
    diff = sorted(k for k in new_id if old_id.get(k) != new_id[k])
    if diff:
        raise CheckpointError(f"{path} was started with a different training config (differs in {diff}); "
                              f"use another --out or the same settings")
    if ck["dataset"].get("sha256") != dataset["sha256"]:
        was = f"{ck['dataset'].get('name')} {ck['dataset'].get('version')}"
        now = f"{dataset['name']} {dataset['version']}"
        old_sha, new_sha = ck["dataset"].get("sha256", "")[:12], dataset["sha256"][:12]
        if was == now:
            raise CheckpointError(f"{path} was started on {was} with sha256 {old_sha}; that dataset's data now has "
                                  f"sha256 {new_sha} (regenerated or changed since): use another --out, or restore "
                                  f"the original data")
        raise CheckpointError(f"{path} was started on dataset {was} (sha256 {old_sha}), not on {now} "
                              f"(sha256 {new_sha}): use another --out or the same dataset")
