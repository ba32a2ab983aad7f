"""Writing a file so that a reader (or a crash) never sees it half written: the content goes to a
temporary file beside the target, is flushed to disk (fsync), and replaces the target in one rename;
the folder is synced too, so the rename itself survives a power cut. The one implementation for
results, dataset chunks, manifests, checkpoints, caches and recordings.
"""
from __future__ import annotations

import os
from contextlib import contextmanager
from pathlib import Path
from typing import Iterator

TMP_SUFFIX = ".tmp"  # what a write in flight is called (generate removes stale `*.tmp` chunks on resume)


def _fsync_path(path: Path) -> None:
    fd = os.open(path, os.O_RDONLY)
    try:
        os.fsync(fd)
    finally:
        os.close(fd)


@contextmanager
def atomic_path(path: str | Path) -> Iterator[Path]:
    """Yield the temporary path to write `path`'s new content to (with any writer: torch.save, h5py,
    a subprocess); on leaving the block without an error it is synced and renamed over `path`; on an
    error it is removed and `path` is left as it was."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(path.name + TMP_SUFFIX)
    try:
        yield tmp
        _fsync_path(tmp)
        os.replace(tmp, path)
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise
    try:
        _fsync_path(path.parent)
    except OSError:  # a filesystem that cannot sync a folder: the file itself is on disk
        pass


def write_text(path: str | Path, text: str) -> None:
    with atomic_path(path) as tmp:
        tmp.write_text(text)


def write_bytes(path: str | Path, data: bytes) -> None:
    with atomic_path(path) as tmp:
        tmp.write_bytes(data)
