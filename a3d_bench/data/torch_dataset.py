"""A PyTorch Dataset over data.h5: each sample with its interaction context, streamed from disk.

Item i is the attempt plus the earlier attempts of its episode (its context), padded to
`horizon - 1` entries with a boolean mask (True = a real entry). Only the small index arrays
(episode id, attempt) are read at construction; everything else is read per item, and each
DataLoader worker opens the file itself.
"""
from __future__ import annotations

from pathlib import Path

import h5py
import numpy as np
import torch
from torch.utils.data import Dataset

from .schema import FIELDS, HIDDEN_PREFIX, STR, check_compatible
from .store import read_manifest, resolve

TENSOR_FIELDS = [f.name for f in FIELDS if f.dtype != STR]
CONTEXT_FIELDS = ("points", "n_parts", "support_point", "support_direction", "support_rotation", "has_support",
                  "m", "translation", "rotation", "reward")


class InteractionDataset(Dataset):
    def __init__(self, path: Path | str, horizon: int = 3, fields: list[str] | None = None):
        self.dir = resolve(path)
        self.manifest = read_manifest(self.dir)
        self.path = self.dir / "data.h5"
        self.horizon = int(horizon)
        if self.horizon < 1:
            raise ValueError(f"horizon must be >= 1, got {horizon}")
        with h5py.File(self.path, "r") as f:
            check_compatible(str(f.attrs["schema_version"]), str(self.path))
            present = [k for k in TENSOR_FIELDS if k in f] + sorted(k for k in f if k.startswith(HIDDEN_PREFIX))
            self.fields = fields or present
            unknown = sorted(set(self.fields) - set(present))
            if unknown:
                raise ValueError(f"unknown or non-numeric field(s) {unknown}; valid: {present}")
            self.attempt = f["attempt"][...].astype(np.int64)
            self.episode = f["episode_id"][...]
        self._file = None

    def __len__(self) -> int:
        return len(self.attempt)

    def _h5(self) -> h5py.File:
        if self._file is None:  # opened lazily: one handle per process (DataLoader workers)
            self._file = h5py.File(self.path, "r")
        return self._file

    def context_indices(self, i: int) -> np.ndarray:
        """Indices of the (up to horizon - 1) attempts before i in its episode, oldest first."""
        k = int(self.attempt[i])
        lo = max(0, k - (self.horizon - 1))
        return np.arange(i - (k - lo), i)

    def __getitem__(self, i: int) -> dict[str, torch.Tensor]:
        if not 0 <= i < len(self):
            raise IndexError(f"sample {i} out of range [0, {len(self)})")
        f = self._h5()
        item = {k: torch.as_tensor(np.asarray(f[k][i])) for k in self.fields}
        ctx = self.context_indices(i)
        h = self.horizon - 1
        mask = torch.zeros(h, dtype=torch.bool)
        mask[: len(ctx)] = True
        item["context_mask"] = mask
        for k in CONTEXT_FIELDS:
            ds = f[k]
            pad = np.zeros((h,) + ds.shape[1:], dtype=ds.dtype)
            if len(ctx):
                pad[: len(ctx)] = ds[int(ctx[0]): int(ctx[-1]) + 1]
            item[f"context_{k}"] = torch.as_tensor(pad)
        return item

    def __getstate__(self):
        state = self.__dict__.copy()
        state["_file"] = None
        return state
