"""Basket (pick-up, train): an open rectangular container, optionally with a raised rim band."""
from __future__ import annotations

from ..spec import PartSpec, Primitive
from . import Param, register_furniture
from ._shapes import lift_assembly, open_box

SCHEMA = {
    "width": Param(0.3, 0.15, 0.5),
    "depth": Param(0.22, 0.12, 0.4),
    "height": Param(0.14, 0.06, 0.3),
    "wall": Param(0.008, 0.004, 0.02),
    "rim": Param(0.0, 0.0, 0.02),
}
VARIANTS = [
    {"name": "small", "width": 0.24, "depth": 0.18, "height": 0.1},
    {"name": "long", "width": 0.4, "depth": 0.2, "height": 0.12, "rim": 0.01},
    {"name": "deep", "width": 0.28, "depth": 0.24, "height": 0.2, "wall": 0.01},
    {"name": "flat-rim", "width": 0.34, "depth": 0.26, "height": 0.08, "rim": 0.015},
]


@register_furniture("basket", ("pickup",), SCHEMA, VARIANTS)
def generate(variant: str, p: dict):
    w, d, h, t, rim = p["width"], p["depth"], p["height"], p["wall"], p["rim"]
    prims = open_box(w, d, h, t, open_side="top")
    if rim > 0:  # an outer band just below the top edge
        z = h - rim / 2 - 0.005
        prims += (Primitive("box", (rim / 2, w / 2, rim / 2), (d / 2 + rim / 2, 0, z)),
                  Primitive("box", (rim / 2, w / 2, rim / 2), (-d / 2 - rim / 2, 0, z)))
    part = PartSpec(f"basket-{variant}-body", "basket", "base", {"variant": variant, **p}, prims, 500.0, 0.5,
                    (0.75, 0.55, 0.3))
    return [part], [lift_assembly("basket", variant, part)]
