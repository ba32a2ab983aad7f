"""Turning protocol attempts into dataset rows, and writing/reading episode chunk files atomically."""
from __future__ import annotations

import io
from pathlib import Path

import h5py
import numpy as np

from ..atomic import write_bytes
from ..tasks.support import SupportAction
from .schema import FIELDS, HIDDEN_PREFIX, STR, DatasetError, empty_columns, hidden_field, row_fields, to_array

STR_DTYPE = h5py.string_dtype("utf-8")


def attempt_row(rec, attempt, episode_id: int, sampler: str, n_points: int, cfg) -> dict:
    """One schema row from an AttemptRecord of EpisodeRecord `rec`."""
    obs, res, act = attempt.observation, attempt.result, attempt.decision.action
    pts = np.zeros((2, n_points, 6), dtype=np.float32)
    pts[: len(obs.points)] = obs.points
    has = isinstance(act, SupportAction)
    g_d = max(res.max_translation / cfg.max_translation, res.max_rotation / cfg.max_rotation)
    return {
        "points": pts, "n_parts": len(obs.points), "p_op": obs.p_op, "op_direction": attempt.op_direction,
        "tool_state": obs.tool_state, "tool_grasp": obs.tool_grasp, "has_support": has,
        "support_point": act.point if has else np.zeros(3),
        "support_rotation": act.rotation.reshape(-1) if has else np.zeros(9),
        "support_direction": act.direction if has else np.zeros(3),
        "m": np.asarray(res.m).reshape(-1), "motion": np.asarray(res.motion).reshape(6), "translation": res.translation, "rotation": res.rotation,
        "max_translation": res.max_translation, "max_rotation": res.max_rotation,
        "goal_completion": res.goal_completion, "g_d": g_d, "g_c": 1.0 - res.goal_completion,
        "reward": res.reward, "success": res.success, "valid": res.valid, "reason": res.reason,
        "episode_id": episode_id, "attempt": attempt.attempt, "episode_seed": rec.seed, "sampler": sampler,
        "assembly": rec.assembly, "furniture_type": rec.furniture_type,
        "base_part": obs.part_names[0], "operated_part": obs.part_names[1] if len(obs.part_names) > 1 else "",
        **{f"{HIDDEN_PREFIX}{k}": v for k, v in sorted(rec.hidden.items())},
    }


def encode_chunk(rows: list[dict], n_points: int) -> bytes:
    """One episode's rows as the bytes of an HDF5 chunk file (built in memory: a Ray worker
    encodes, the driver only writes the bytes)."""
    fields = row_fields(rows[0]) if rows else FIELDS
    cols = empty_columns(n_points, fields)
    for r in rows:
        for k in cols:
            cols[k].append(r[k])
    buf = io.BytesIO()
    with h5py.File(buf, "w") as f:
        for fld in fields:
            arr = to_array(fld, cols[fld.name], n_points)
            f.create_dataset(fld.name, data=arr, dtype=STR_DTYPE if fld.dtype == STR else fld.dtype)
        f.attrs["n"] = len(rows)
    return buf.getvalue()


def write_chunk_bytes(path: Path, data: bytes) -> None:
    """Write an encoded chunk to `path` atomically (atomic.py: temp file, fsync, rename)."""
    write_bytes(path, data)


def write_chunk(path: Path, rows: list[dict], n_points: int) -> None:
    """Write one episode's rows to `path` atomically."""
    write_chunk_bytes(path, encode_chunk(rows, n_points))


def read_chunk(path: Path) -> dict[str, np.ndarray]:
    try:
        with h5py.File(path, "r") as f:
            out = {}
            for fld in FIELDS + tuple(hidden_field(k) for k in sorted(f) if k.startswith(HIDDEN_PREFIX)):
                d = f[fld.name][...]
                out[fld.name] = d.astype(str) if fld.dtype == STR else d
            return out
    except (OSError, KeyError) as e:
        raise DatasetError(f"corrupt chunk {path}: {e}") from None
