"""Model checkpoints (A3D and DP3): written atomically, read back with every compatibility check named.

A checkpoint is one torch file holding plain data only (loaded with weights_only=True):
format/version, the model config, the training config, the dataset identity (name, version,
sha256, schema), the stage reached, validation metrics, history and the state dicts.
"""
from __future__ import annotations

from pathlib import Path

import torch

from ..atomic import atomic_path
from ..data.schema import SCHEMA_VERSION
from .config import A3DConfig
from ..provenance import A3D_MODEL, DP3_MODEL
from .dp3 import DP3Config, DP3Policy
from .networks import A3DModel
from ..repo_paths import shown_path

FORMAT = "a3d-checkpoint"
FORMAT_VERSION = 1
DP3_KIND = "dp3"  # the `kind` of a DP3 checkpoint (A3D checkpoints have none)


class CheckpointError(ValueError):
    """A checkpoint that cannot be used where it was asked for; the message names the mismatch."""


def save_checkpoint(path: Path, payload: dict) -> None:
    with atomic_path(path) as tmp:
        torch.save({"format": FORMAT, "format_version": FORMAT_VERSION, **payload}, tmp)


def read_checkpoint(path: Path) -> dict:
    path = Path(path)
    if not path.is_file():
        raise CheckpointError(f"checkpoint {shown_path(path)} does not exist")
    try:
        ck = torch.load(path, map_location="cpu", weights_only=True)
    except Exception as e:  # noqa: BLE001 - any unreadable file gets the same clear error
        # never pass on torch's advice to retry with weights_only=False: that unpickles arbitrary code
        raise CheckpointError(f"{path} is not a readable a3d checkpoint ({type(e).__name__}: not a torch "
                              f"file, damaged, or holding objects other than tensors and plain data, which are "
                              f"never unpickled)") from None
    if not isinstance(ck, dict) or ck.get("format") != FORMAT:
        raise CheckpointError(f"{path} is not an a3d checkpoint (no format {FORMAT!r})")
    if ck.get("format_version") != FORMAT_VERSION:
        raise CheckpointError(f"{path} has checkpoint format {ck.get('format_version')}, this code reads "
                              f"{FORMAT_VERSION}")
    schema = str(ck.get("dataset", {}).get("schema_version", ""))
    if schema.split(".")[0] != SCHEMA_VERSION.split(".")[0]:
        raise CheckpointError(f"{path} was trained on dataset schema {schema!r}, incompatible with this code's "
                              f"schema {SCHEMA_VERSION}; retrain on a regenerated dataset")
    return ck


def upgraded_model_config(d: dict) -> dict:
    """A stored A3D model config with the keys added after it set to what its network was trained
    with (provenance.A3D_MODEL declares them)."""
    return A3D_MODEL.read(d)


def checkpoint_benchmark(ck: dict) -> str | None:
    """The benchmark version of the data a checkpoint was trained on (None: unknown): its own record
    (DP3's), else its dataset's, else the one its dataset's code version implemented."""
    from .. import benchmark_of

    ds = ck.get("dataset", {})
    return ck.get("benchmark_version") or ds.get("benchmark_version") or benchmark_of(ds.get("code_version"))


def check_benchmark(path, trained_on: str | None, task: str, escape: str | None = None) -> None:
    """Raise CheckpointError unless data of `task`'s current benchmark version trained it."""
    from .. import benchmark_version

    now = benchmark_version(task)
    if trained_on != now:
        raise CheckpointError(f"checkpoint {shown_path(path)} was trained on {task} data of benchmark version "
                              f"{trained_on or 'unknown (before 0.3)'}, and {task} is benchmark {now} now (other "
                              f"physics or hidden parameters): retrain it on a dataset generated with this version"
                              + (f", or pass {escape}" if escape else ""))


def load_model(path: Path, task: str | None = None, expect: A3DConfig | None = None,
               allow_other_benchmark: bool = False) -> tuple[A3DModel, dict]:
    """The trained model (eval mode) and its checkpoint metadata; raises CheckpointError naming a
    task, architecture, catalog or benchmark-version mismatch. Inference-only keys (top_k,
    proposals) may differ. `allow_other_benchmark` runs a model trained on another benchmark
    version's data anyway (the result is then not a benchmark number; the method config says so)."""
    ck = read_checkpoint(path)
    cfg = A3DConfig.from_dict(upgraded_model_config(ck["model_config"]))
    if not allow_other_benchmark:
        check_benchmark(path, checkpoint_benchmark(ck), cfg.task,
                        "--method-arg allow_other_benchmark=true to run it anyway (not a benchmark result)")
    if task is not None and cfg.task != task:
        raise CheckpointError(f"checkpoint {shown_path(path)} was trained for task {cfg.task!r}, not {task!r}; "
                              f"train one with a {task} dataset (a3d-bench train --dataset ...)")
    if expect is not None:
        diff = cfg.architecture_diff(expect)
        if diff:
            raise CheckpointError(f"checkpoint {shown_path(path)} has a different model config in {diff}: checkpoint "
                                  + ", ".join(f"{k}={cfg.to_dict()[k]!r}" for k in diff) + "; requested "
                                  + ", ".join(f"{k}={expect.to_dict()[k]!r}" for k in diff))
        cfg = cfg.with_(top_k=expect.top_k, proposals=expect.proposals)
    model = A3DModel(cfg)
    try:
        model.load_state_dict(ck["model"])
    except RuntimeError as e:
        raise CheckpointError(f"checkpoint {shown_path(path)} does not match the A3D network of this code: {e}") from None
    model.eval()
    from ..parts.catalog import Catalog, CatalogMismatch

    ds = ck.get("dataset", {})
    try:
        Catalog.load().check_record(cfg.task, ds.get("catalog_version"), ds.get("catalog_digest"),
                                    f"checkpoint {shown_path(path)} (trained on dataset {ds.get('name')} {ds.get('version')})")
    except CatalogMismatch as e:
        raise CheckpointError(str(e)) from None
    return model, ck


def load_dp3(path, task: str | None = None) -> tuple[DP3Policy, dict]:
    """The trained DP3 policy (its EMA weights, eval mode) and its checkpoint metadata; raises
    CheckpointError on another kind of checkpoint or another task."""
    ck = read_checkpoint(path)
    if ck.get("kind") != DP3_KIND:
        raise CheckpointError(f"{path} is not a DP3 checkpoint (kind {ck.get('kind', 'a3d')!r})")
    mcfg = DP3Config.from_dict(DP3_MODEL.read(ck["model_config"]))
    if task is not None and mcfg.task != task:
        raise CheckpointError(f"{path} was trained for task {mcfg.task!r}, not {task!r}")
    check_benchmark(path, checkpoint_benchmark(ck), mcfg.task)
    model = DP3Policy(mcfg)
    model.load_state_dict(ck["model"])
    return model.eval(), ck
