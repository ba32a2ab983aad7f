"""Shared fixtures: the committed catalog, a freshly built catalog in a temporary folder."""
from __future__ import annotations

import os

# One torch thread for the tests and the processes they start (set before torch is imported): the
# tests' networks are small, and torch's default pool of one thread per core spends its time waiting
# on a core another process holds. Measured on the 2-core machine beside two benchmark cells: 60 A3D
# training steps took 72.7 s at 2 threads and 36.0 s at 1.
os.environ.setdefault("OMP_NUM_THREADS", "1")

import pytest  # noqa: E402

from a3d_bench.parts.catalog import Catalog, build_catalog


@pytest.fixture(scope="session")
def catalog() -> Catalog:
    return Catalog.load()


@pytest.fixture()
def built_catalog(tmp_path) -> Catalog:
    build_catalog(tmp_path / "assets")
    return Catalog.load(tmp_path / "assets")

