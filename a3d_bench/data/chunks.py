"""The per-episode chunk files of a generation in progress: their names and what is finished.

`generate` writes one chunk per finished episode (`ep-<episode:07d>-n<rows>-s<success>.h5`, via
temp file + fsync + rename); `store.finalize` merges them. Both read the folder through here.
"""
from __future__ import annotations

import re
from pathlib import Path

CHUNK_RE = re.compile(r"ep-(\d{7})-n(\d)-s(\d)\.h5$")


def chunk_name(episode: int, rows: int, success: bool) -> str:
    return f"ep-{episode:07d}-n{rows}-s{int(success)}.h5"


def finished_chunks(chunk_dir: Path) -> dict[int, tuple[int, int, Path]]:
    """Episode index -> (rows, success, path) of every finished chunk in `chunk_dir`."""
    out = {}
    for p in chunk_dir.glob("ep-*.h5"):
        m = CHUNK_RE.search(p.name)
        if m:
            out[int(m.group(1))] = (int(m.group(2)), int(m.group(3)), p)
    return out


def enough(done: dict, samples: int) -> bool:
    """The consecutive finished episodes 0, 1, 2, ... already hold >= samples rows."""
    total, j = 0, 0
    while j in done and total < samples:
        total += done[j][0]
        j += 1
    return total >= samples
