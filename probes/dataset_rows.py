"""The probes' one chunked reader of a dataset's per-row base clouds (data.h5 `points[:, 0]`): a
10,000-row dataset's clouds do not fit in memory at once, so probes walk them a chunk at a time."""
from __future__ import annotations

from collections.abc import Iterator

import h5py
import numpy as np


def base_clouds(h5: h5py.File, chunk: int = 500, channels: slice = slice(None)) -> Iterator[tuple[slice, np.ndarray]]:
    """(rows, cloud) per chunk: `rows` the slice of dataset rows, `cloud` (len(rows), P, C) their
    first-frame base clouds' `channels` (xyz = slice(0, 3), xyz + normals = slice(0, 6))."""
    n = len(h5["points"])
    for i in range(0, n, chunk):
        rows = slice(i, min(i + chunk, n))
        yield rows, h5["points"][rows, 0, :, channels]
