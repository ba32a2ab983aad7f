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


def nominal_overrides(task: str) -> dict:
    """Task overrides under which the heuristic's static rule holds: every hidden parameter at its
    nominal value, and for screw a loose thread (at the nominal torque the v0.3 screw needs more
    than the 8 N press, by design: pressing alone must not win across the hidden torque range)."""
    return {"hidden": "none", **({"strength_scale": 0.6} if task == "screw" else {})}
