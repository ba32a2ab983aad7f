"""Bucket (pick-up, test): a cylindrical wall of convex sectors on a disc bottom."""
from __future__ import annotations

from ..spec import PartSpec, Primitive
from . import Param, register_furniture
from ._shapes import lift_assembly, ring_segments

SCHEMA = {
    "radius": Param(0.12, 0.06, 0.2, draw=(0.08, 0.16)),
    "height": Param(0.18, 0.08, 0.3, draw=(0.1, 0.24)),
    "wall": Param(0.01, 0.005, 0.02, draw=(0.008, 0.014)),
    "segments": Param(16, 8, 24, draw=(12, 20), step=1),
}
VARIANTS = [
    {"name": "small", "radius": 0.09, "height": 0.12},
    {"name": "tall", "radius": 0.11, "height": 0.24, "segments": 20},
    {"name": "wide", "radius": 0.16, "height": 0.14, "wall": 0.014, "segments": 12},
]


@register_furniture("bucket", ("pickup",), SCHEMA, VARIANTS)
def generate(variant: str, p: dict):
    r, h, t = p["radius"], p["height"], p["wall"]
    prims = (Primitive("cylinder", (r, t / 2), (0, 0, t / 2)),) + ring_segments(r - t, r, t, h - t, int(p["segments"]))
    part = PartSpec(f"bucket-{variant}-body", "bucket", "base", {"variant": variant, **p}, prims, 900.0, 0.5,
                    (0.3, 0.45, 0.7))
    return [part], [lift_assembly("bucket", variant, part)]
