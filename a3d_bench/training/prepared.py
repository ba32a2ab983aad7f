"""A dataset converted once into model inputs (sub-sampled clouds, nearest indices, context,
backbone geometry) and kept in memory, cached on disk keyed by the dataset hash and the model
config's input keys, so that training steps only index tensors.

Context of a row: the earlier attempts of its episode (up to horizon - 1, oldest first) that had a
support action; their support points are located in the row's own cloud (an episode's clouds
differ only by the base's small displacement, which m carries explicitly).
"""
from __future__ import annotations

import hashlib
import json
from dataclasses import dataclass
from pathlib import Path

import h5py
import numpy as np
import torch
from tqdm.auto import tqdm

from ..atomic import atomic_path
from ..data.schema import DatasetError, check_compatible
from ..data.store import dataset_identity, verify_dataset  # noqa: F401  (also read from here)
from ..models.config import A3DConfig
from ..parts.catalog import Catalog
from ..models.inputs import build_inputs, index_inputs

PREP_VERSION = 3  # 2: the context's displacement features (inputs.displacement_features); 3: the frame, p_op
TARGETS = ("reward", "success", "valid", "episode_id", "attempt")


@dataclass
class PreparedData:
    inputs: dict[str, torch.Tensor]   # model inputs, leading axis = sample
    targets: dict[str, torch.Tensor]  # reward, success, valid, episode_id, attempt
    dataset: dict                     # name, version, sha256, schema_version, task, split, samples

    def __len__(self) -> int:
        return int(self.targets["reward"].shape[0])

    def rows(self, pick) -> tuple[dict, dict]:
        """(inputs, targets) of the rows `pick`."""
        return select_rows(self.inputs, self.targets, pick)

    def split(self, val_fraction: float, seed: int) -> tuple[torch.Tensor, torch.Tensor]:
        """(train, val) sample indices, split by whole episodes (no episode on both sides)."""
        eps = torch.unique(self.targets["episode_id"])
        g = torch.Generator().manual_seed(seed)
        perm = eps[torch.randperm(len(eps), generator=g)]
        n_val = int(round(len(eps) * val_fraction)) if len(eps) > 1 else 0
        val_eps = perm[:n_val]
        is_val = torch.isin(self.targets["episode_id"], val_eps)
        return torch.nonzero(~is_val)[:, 0], torch.nonzero(is_val)[:, 0]


def select_rows(inputs: dict, targets: dict, pick) -> tuple[dict, dict]:
    return index_inputs(inputs, pick), {k: v[pick] for k, v in targets.items()}


def context_arrays(episode: np.ndarray, attempt: np.ndarray, has_support: np.ndarray, sp: np.ndarray,
                   sd: np.ndarray, m: np.ndarray, horizon: int, motion: np.ndarray | None = None):
    """Per row: the support point/direction/m/motion of the up to horizon-1 earlier attempts of its
    episode (rows of an episode are consecutive, attempts ascending) and the mask of real entries."""
    n, h = len(episode), horizon - 1
    cp, cd, cm = np.zeros((n, h, 3), np.float32), np.zeros((n, h, 3), np.float32), np.zeros((n, h, 12), np.float32)
    cmo = np.zeros((n, h, 6), np.float32)
    motion = np.zeros((n, 6), np.float32) if motion is None else motion
    mask = np.zeros((n, h), bool)
    for j in range(1, h + 1):  # j-th most recent earlier attempt, vectorised over rows
        src = np.arange(n) - j
        ok = (src >= 0) & (attempt >= j)
        ok[ok] &= episode[src[ok]] == episode[ok]
        slot = np.clip(np.minimum(attempt, h) - j, 0, max(h - 1, 0))  # oldest first
        rows = np.nonzero(ok)[0]
        s = src[rows]
        cp[rows, slot[rows]], cd[rows, slot[rows]], cm[rows, slot[rows]] = sp[s], sd[s], m[s]
        cmo[rows, slot[rows]] = motion[s]
        mask[rows, slot[rows]] = has_support[s]
    return cp, cd, cm, mask, cmo


COLUMNS = ("n_parts", "p_op", "tool_grasp", "has_support", "support_point", "support_direction", "m", "motion", *TARGETS)


def inputs_from_columns(col: dict[str, np.ndarray], points_of, cfg: A3DConfig, chunk: int = 64,
                        progress: bool = False) -> tuple[dict, dict]:
    """Model inputs and targets of the rows with a support action. `col` holds the COLUMNS of all
    rows (episodes consecutive); points_of(sorted row indices) returns their (R, 2, M, 6) clouds."""
    keep = np.nonzero(col["has_support"])[0]  # rows without a support action teach no network
    cp, cd, cm, mask, cmo = context_arrays(col["episode_id"], col["attempt"].astype(np.int64), col["has_support"],
                                           col["support_point"], col["support_direction"], col["m"], cfg.horizon,
                                           col.get("motion"))
    parts: list[dict] = []
    for lo in tqdm(range(0, len(keep), chunk), desc="prepare inputs", unit="batch", disable=not progress):
        r = keep[lo: lo + chunk]
        grasp = col["tool_grasp"][r] if "tool_grasp" in col else None  # schema < 1.1 has none: world frame only
        parts.append(build_inputs(points_of(r), col["n_parts"][r], col["p_op"][r], cfg, col["support_point"][r],
                                  col["support_direction"][r], cp[r], cd[r], cm[r], mask[r], cmo[r], tool_grasp=grasp))
    inputs = {k: torch.cat([p[k] for p in parts]) for k in parts[0]} if parts else {}
    targets = {k: torch.as_tensor(col[k][keep]) for k in TARGETS}
    targets["reward"] = targets["reward"].float()
    return inputs, targets


def _cache_key(ident: dict, cfg: A3DConfig) -> str:
    keys = {k: cfg.to_dict()[k] for k in ("task", "n_points", "base_fraction", "sa", "horizon", "displacement",
                                          "translation_scale", "rotation_scale", "displacement_clip", "frame")}
    blob = json.dumps({"v": PREP_VERSION, "sha": ident["sha256"], "cfg": keys}, sort_keys=True)
    return hashlib.sha256(blob.encode()).hexdigest()[:16]


def prepare(path, cfg: A3DConfig, cache_dir: Path | None = None, chunk: int = 64,
            progress: bool = True) -> PreparedData:
    ident = dataset_identity(path)
    verify_dataset(ident)
    Catalog.load().check_record(ident["task"], ident["catalog_version"], ident["catalog_digest"],
                                f"dataset {ident['name']} {ident['version']}")
    if ident["task"] != cfg.task:
        raise DatasetError(f"dataset {ident['name']} {ident['version']} is for task {ident['task']!r} but the "
                           f"model is for {cfg.task!r}; use a {cfg.task} dataset (or, to train a {ident['task']} model: "
                           f"`a3d-bench train --set task={ident['task']}`)")
    cache = None
    if cache_dir is not None:
        cache = Path(cache_dir) / f"prepared-{_cache_key(ident, cfg)}.pt"
        if cache.exists():
            blob = torch.load(cache, weights_only=True)
            return PreparedData(blob["inputs"], blob["targets"], ident)
    h5 = Path(ident["path"]) / "data.h5"
    with h5py.File(h5, "r") as f:
        check_compatible(str(f.attrs["schema_version"]), str(h5))
        if cfg.displacement == "motion" and "motion" not in f:
            raise DatasetError(f"dataset {ident['name']} {ident['version']} (schema {f.attrs['schema_version']}) has "
                               f"no `motion` column (added in schema 1.2), which the model's context input "
                               f"displacement='motion' needs: regenerate the dataset with this a3d-bench, or train "
                               f"with --set displacement=raw_m --set motion_field_dim=0 (the raw start-frame m; a near-inert context)")
        col = {k: f[k][...] for k in COLUMNS if k in f}
        inputs, targets = inputs_from_columns(col, lambda r: f["points"][r], cfg, chunk, progress)
    if cache is not None:
        with atomic_path(cache) as tmp:
            torch.save({"inputs": inputs, "targets": targets}, tmp)
    return PreparedData(inputs, targets, ident)
