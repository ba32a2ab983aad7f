"""`a3d-bench train` (A3D or DP3) and `adapt` (A3D's online adaptation)."""
from __future__ import annotations

import dataclasses
import json
from pathlib import Path
from typing import Optional

import typer

from ..parts.spec import CatalogError
from .common import fail


def train(
    dataset: Path = typer.Option(..., "--dataset", "-d", help="dataset folder (datasets/NAME/VERSION)"),
    out: Path = typer.Option(..., "--out", "-o", help="run folder: last.pt, model.pt, curves.png, training.rrd"),
    method: str = typer.Option("a3d", "--method", help="the learned method to train: a3d | dp3"),
    steps: Optional[str] = typer.Option(None, help="a3d: updates per stage scoring,proposal,affordance (default "
                                        "1500,1500,1500); dp3: updates (default 3000)"),
    batch_size: int = typer.Option(64, help="batch size"),
    lr: Optional[float] = typer.Option(None, help="learning rate (default a3d: Adam 1e-3; dp3: AdamW 1e-4)"),
    seed: int = typer.Option(0, help="batch sampling and validation split seed"),
    threads: int = typer.Option(0, help="torch CPU threads (0 = torch's default)"),
    device: str = typer.Option("auto", help="where the networks train: auto (a GPU if torch sees one, else "
                               "the CPU) | cpu | cuda | cuda:N"),
    val_fraction: float = typer.Option(0.1, help="a3d: share of the dataset's episodes held out for validation "
                                       "(0 = train without validation, for a tiny dataset)"),
    augment_yaw: float = typer.Option(0.0, help="a3d: turn each training row about gravity by up to this many "
                                      "deg (0 = off; 180 = any yaw; docs/design.md 'Yaw augmentation')"),
    set_: list[str] = typer.Option([], "--set", help="A3D model config override key=value (repeatable)"),
    config: Optional[Path] = typer.Option(None, "--config", help="JSON file of A3D model config keys"),
    quiet: bool = typer.Option(False, help="no progress bar"),
) -> None:
    """Train A3D in the paper's order (scoring, proposal, affordance); resumes from OUT/last.pt."""
    from ..data.schema import DatasetError
    from ..errors import ConfigError
    from ..models.config import A3DConfig, parse_overrides
    from ..models.checkpoint import CheckpointError
    from ..data.store import dataset_identity
    from ..torch_device import check_device_name
    from ..training.train import TrainConfig, train as run_train

    if bad_device := check_device_name(device):
        fail(bad_device)
    if method == "dp3":
        if augment_yaw:
            fail(f"--augment-yaw {augment_yaw} is an A3D training option; DP3 trains without it (pass 0 or leave it out)")
        if val_fraction != 0.1:
            fail(f"--val-fraction {val_fraction} is an A3D training option; DP3 trains on every example (leave it out)")
        return _train_dp3(dataset, out, steps, batch_size, lr, seed, threads, device, set_, config, quiet)
    if method not in ("a3d", "a3d-no-topk", "a3d-no-adapt"):
        fail(f"method {method!r} is not trainable here; valid: a3d (its ablations use the same checkpoint), dp3")
    defaults = {f.name: f.default for f in dataclasses.fields(TrainConfig)}  # one place for the recipe
    steps = steps or ",".join(str(s) for s in defaults["steps"])
    lr = defaults["lr"] if lr is None else lr
    try:
        ident = dataset_identity(dataset)
        keys = {"task": ident["task"]}
        if config is not None:
            keys.update(json.loads(config.read_text()))
        keys.update(parse_overrides(set_))
        mcfg = A3DConfig.from_dict(keys)
        tcfg = TrainConfig(str(dataset), str(out), tuple(int(s) for s in steps.split(",")), batch_size, lr,
                           seed=seed, threads=threads, augment_yaw=augment_yaw, device=device,
                           val_fraction=val_fraction)
        path = run_train(mcfg, tcfg, progress=not quiet)
    except (ConfigError, DatasetError, CheckpointError, ValueError) as e:
        fail(str(e))
    metrics = json.loads((out / "metrics.json").read_text())
    for stage, v in metrics["val"].items():
        typer.echo(f"{stage:10s} validation " + ", ".join(f"{k} {x:.4f}" for k, x in v.items()))
    typer.echo(f"model: {path}\ncurves: {out / 'curves.png'}  (and {out / 'training.rrd'})")


def _train_dp3(dataset, out, steps, batch_size, lr, seed, threads, device, set_, config, quiet) -> None:
    from ..data.schema import DatasetError
    from ..models.config import parse_overrides
    from ..models.dp3 import DP3Config, DP3ConfigError
    from ..models.checkpoint import CheckpointError
    from ..training.dp3_train import DP3TrainConfig, train_dp3
    from ..data.store import dataset_identity

    try:
        keys = {"task": dataset_identity(dataset)["task"]}
        if config is not None:
            keys.update(json.loads(config.read_text()))
        keys.update(parse_overrides(set_))
        mcfg = DP3Config.from_dict(keys)
        if steps is not None and not steps.strip().isdigit():
            raise ValueError(f"--steps for dp3 is one number of updates, got {steps!r}")
        defaults = {f.name: f.default for f in dataclasses.fields(DP3TrainConfig)}
        tcfg = DP3TrainConfig(str(dataset), str(out), int(steps) if steps else defaults["steps"], batch_size,
                              defaults["lr"] if lr is None else lr, seed=seed, threads=threads, device=device)
        path = train_dp3(mcfg, tcfg, progress=not quiet)
    except (DP3ConfigError, DatasetError, CheckpointError, ValueError) as e:
        fail(str(e))
    metrics = json.loads((out / "metrics.json").read_text())
    typer.echo(f"dp3 on {metrics['examples']} successful attempts; mean loss of the last 100 steps "
               f"{metrics['final_loss_mean_last_100']:.4f}")
    typer.echo(f"model: {path}\ncurves: {out / 'curves.png'}")


def adapt(
    checkpoint: Path = typer.Option(..., "--checkpoint", "-c", help="trained model.pt"),
    dataset: Path = typer.Option(..., "--dataset", "-d", help="the offline dataset it was trained on"),
    out: Path = typer.Option(..., "--out", "-o", help="run folder (resumes from OUT/last.pt)"),
    rounds: int = typer.Option(10, help="collect-then-update rounds"),
    episodes: int = typer.Option(4, help="protocol episodes collected per round"),
    updates: int = typer.Option(3, help="updates per network per round"),
    fresh_batch: int = typer.Option(32, help="fresh rows per mixed batch"),
    offline_batch: int = typer.Option(32, help="offline rows per mixed batch"),
    lr: float = typer.Option(1e-4, help="fine-tuning learning rate"),
    seed: int = typer.Option(0, help="adaptation seed (episode seeds are disjoint from evaluation and data)"),
    rebuilt_data: bool = typer.Option(False, "--rebuilt-data", help="accept a rebuild of the training data from "
                                      "its card (same name, version, size, catalog; another sha256)"),
    quiet: bool = typer.Option(False, help="no progress bar"),
) -> None:
    """Online adaptation: collect attempts with the model on the training split, fine-tune on
    mixed fresh + offline batches, repeat."""
    from ..data.schema import DatasetError
    from ..errors import ConfigError
    from ..workflows.adapt import AdaptConfig, adapt as run_adapt
    from ..models.checkpoint import CheckpointError

    try:
        cfg = AdaptConfig(str(checkpoint), str(dataset), str(out), rounds, episodes, updates, fresh_batch,
                          offline_batch, lr, seed=seed, rebuilt_data=rebuilt_data)
        path = run_adapt(cfg, progress=not quiet)
    except (ConfigError, DatasetError, CheckpointError, CatalogError) as e:
        fail(str(e))
    log = json.loads((out / "adapt.json").read_text())["rounds"]
    for r in log:
        typer.echo(f"round {r['round']}: success {r['success']:.2f} over {r['episodes']} episodes, "
                   f"{r['fresh_rows']} fresh rows")
    typer.echo(f"model: {path}")
