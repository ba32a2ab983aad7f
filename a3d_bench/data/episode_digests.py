"""Per-episode digests of a dataset's rows: what lets a partial rebuild be checked without the data file.

A published dataset's manifest lists, in episode order, each episode's row count and a sha256 of its
rows ("ROWS:DIGEST") (every field of data.h5, by name, dtype, shape and bytes; strings UTF-8). data.h5 itself is not
committed; rebuilding its first episodes from the card's command and comparing their digests with
the committed manifest (workflows/rebuild_check.py) says whether this install makes the same data,
episode by episode, in minutes instead of the hours a whole rebuild takes.
"""
from __future__ import annotations

import hashlib

import h5py
import numpy as np

DIGEST_CHARS = 16  # hex characters kept per episode: 64 bits, ample to tell two episodes apart


def _field_bytes(name: str, arr: np.ndarray) -> bytes:
    if arr.dtype.kind in "OSU":
        values = [v.decode() if isinstance(v, bytes) else str(v) for v in arr.reshape(-1)]
        body = "\0".join(values).encode()
        kind = "str"
    else:
        body = np.ascontiguousarray(arr).tobytes()
        kind = arr.dtype.str
    return f"{name}|{kind}|{arr.shape}|".encode() + body


def rows_digest(columns: dict[str, np.ndarray]) -> str:
    """The digest of one episode's rows: every field in name order."""
    h = hashlib.sha256()
    for name in sorted(columns):
        h.update(_field_bytes(name, columns[name]))
    return h.hexdigest()[:DIGEST_CHARS]


def episode_digests(f: h5py.File) -> list[str]:
    """["ROWS:DIGEST", ...] of each episode of an open data.h5, in the file's (episode) order (one
    short string per episode: a manifest line each)."""
    ep = f["episode_id"][...]
    if len(ep) == 0:
        return []
    starts = np.flatnonzero(np.r_[True, ep[1:] != ep[:-1]])
    ends = np.r_[starts[1:], len(ep)]
    out = []
    for a, b in zip(starts, ends):
        out.append(f"{int(b - a)}:{rows_digest({k: f[k][a:b] for k in f.keys()})}")
    return out


def rows_of(entries: list[str], episodes: int) -> int:
    """The rows of the first `episodes` entries of a digest list."""
    return sum(int(e.split(":")[0]) for e in entries[:episodes])


def compare(stored: list[str], rebuilt: list[str], episodes: int) -> list[str]:
    """Problems (empty = the same) between the first `episodes` of two digest lists."""
    problems = []
    if len(stored) < episodes or len(rebuilt) < episodes:
        problems.append(f"need {episodes} episodes, the manifest lists {len(stored)} and the rebuild made {len(rebuilt)}")
    for i, (a, b) in enumerate(zip(stored[:episodes], rebuilt[:episodes])):
        if a != b:
            problems.append(f"episode {i}: the manifest has {a} (rows:digest), the rebuild {b}")
    return problems
