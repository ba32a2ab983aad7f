"""Every catalog part loads into a ManiSkill3 scene (CPU physics) and comes to rest on the table."""
from __future__ import annotations

import pytest

from a3d_bench.envs.part_drop import settle
from a3d_bench.parts.catalog import Catalog

TYPES = sorted({p.furniture_type for p in Catalog.load().parts.values()})


@pytest.mark.parametrize("ftype", TYPES)
def test_parts_come_to_rest(catalog, ftype):
    ids = sorted(p for p, s in catalog.parts.items() if s.furniture_type == ftype)
    assert ids
    drift = settle(ids, catalog, settle_s=2.0, measure_s=1.0)
    for pid, (dt, dr) in drift.items():
        assert dt < 1e-3 and dr < 1.0, f"{pid} still moving after settling: {dt * 1000:.2f} mm, {dr:.2f} deg"


def test_parametrisation_covers_catalog(catalog):
    """The drop test runs on the 27 types of catalog 2.0 (a type added without parts would fail here)."""
    tiers = {t for split in catalog.splits.values() for types in split.values() for t in types}
    assert set(TYPES) == tiers and len(TYPES) == 27


def test_a_dropped_part_really_falls(catalog):
    """The settle measurement is not vacuous: a part released 5 cm up moves ~5 cm."""
    dt, _ = settle(["crate-v00-body"], catalog, settle_s=0.0, measure_s=1.0, drop_height=0.05)["crate-v00-body"]
    assert 0.045 < dt < 0.055

