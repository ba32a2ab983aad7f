"""Shared fixtures: the committed catalog, a freshly built catalog in a temporary folder."""
from __future__ import annotations

import pytest

from a3d_bench.parts.catalog import Catalog, build_catalog


@pytest.fixture(scope="session")
def catalog() -> Catalog:
    return Catalog.load()


@pytest.fixture()
def built_catalog(tmp_path) -> Catalog:
    build_catalog(tmp_path / "assets")
    return Catalog.load(tmp_path / "assets")
