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


class FinishedPrefix:
    """The consecutive finished episodes 0, 1, 2, ... and their rows, advanced as chunks land.

    `done` (episode -> (rows, success, path)) only grows during a generation, so the prefix only
    moves forward: each call costs what it advances, not the whole prefix again."""

    def __init__(self, samples: int):
        self.samples, self.next, self.rows = samples, 0, 0

    def enough(self, done: dict) -> bool:
        """The prefix already holds >= samples rows."""
        while self.next in done and self.rows < self.samples:
            self.rows += done[self.next][0]
            self.next += 1
        return self.rows >= self.samples
