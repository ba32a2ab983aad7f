"""Basket (pick-up, train): an open rectangular container, optionally with a raised rim band and
inner dividers (partitions across the width)."""
from __future__ import annotations

from ..spec import PartSpec, Primitive
from . import Param, register_furniture
from ._shapes import lift_assembly, open_box

SCHEMA = {
    "width": Param(0.3, 0.15, 0.5, draw=(0.17, 0.45)),
    "depth": Param(0.22, 0.12, 0.4, draw=(0.14, 0.34)),
    "height": Param(0.14, 0.06, 0.3, draw=(0.065, 0.22)),
    "wall": Param(0.008, 0.004, 0.02, draw=(0.006, 0.018)),
    "rim": Param(0.0, 0.0, 0.02, draw=(0.0, 0.02), step=0.005),
    "dividers": Param(0, choices=(0, 1, 2, 3)),
    "divider_height": Param(0.7, 0.3, 1.0, draw=(0.5, 1.0)),  # fraction of the wall height
}
VARIANTS = [
    {"name": "small", "width": 0.24, "depth": 0.18, "height": 0.1},
    {"name": "long", "width": 0.4, "depth": 0.2, "height": 0.12, "rim": 0.01},
    {"name": "deep", "width": 0.28, "depth": 0.24, "height": 0.2, "wall": 0.01},
    {"name": "flat-rim", "width": 0.34, "depth": 0.26, "height": 0.08, "rim": 0.015},
    {"name": "tiny", "width": 0.17, "depth": 0.14, "height": 0.08, "wall": 0.006},
    {"name": "square", "width": 0.26, "depth": 0.26, "height": 0.14},
    {"name": "tray", "width": 0.42, "depth": 0.3, "height": 0.065, "wall": 0.006},
    {"name": "tall-narrow", "width": 0.2, "depth": 0.16, "height": 0.26, "wall": 0.01},
    {"name": "split-two", "width": 0.36, "depth": 0.22, "height": 0.13, "dividers": 1},
    {"name": "split-three", "width": 0.45, "depth": 0.22, "height": 0.11, "dividers": 2, "divider_height": 0.5},
    {"name": "caddy", "width": 0.32, "depth": 0.2, "height": 0.16, "dividers": 1, "divider_height": 1.0},
    {"name": "organiser", "width": 0.4, "depth": 0.3, "height": 0.09, "dividers": 3, "wall": 0.006},
    {"name": "thick-wall", "width": 0.3, "depth": 0.24, "height": 0.15, "wall": 0.018},
    {"name": "rim-deep", "width": 0.3, "depth": 0.22, "height": 0.22, "rim": 0.02},
    {"name": "wide-shallow", "width": 0.48, "depth": 0.36, "height": 0.1, "rim": 0.008},
    {"name": "rim-split", "width": 0.34, "depth": 0.18, "height": 0.12, "rim": 0.012, "dividers": 1,
     "divider_height": 0.6},
]


@register_furniture("basket", ("pickup",), SCHEMA, VARIANTS)
def generate(variant: str, p: dict):
    w, d, h, t, rim = p["width"], p["depth"], p["height"], p["wall"], p["rim"]
    prims = open_box(w, d, h, t, open_side="top")
    if rim > 0:  # an outer band just below the top edge
        z = h - rim / 2 - 0.005
        prims += (Primitive("box", (rim / 2, w / 2, rim / 2), (d / 2 + rim / 2, 0, z)),
                  Primitive("box", (rim / 2, w / 2, rim / 2), (-d / 2 - rim / 2, 0, z)))
    n = int(p["dividers"])
    if n:  # partitions across the width (parallel to the x walls), evenly spaced, from the bottom up
        dh = p["divider_height"] * (h - t)
        for k in range(1, n + 1):
            y = -w / 2 + k * w / (n + 1)
            prims += (Primitive("box", (d / 2 - t, t / 2, dh / 2), (0, y, t + dh / 2)),)
    part = PartSpec(f"basket-{variant}-body", "basket", "base", {"variant": variant, **p}, prims, 500.0, 0.5,
                    (0.75, 0.55, 0.3))
    return [part], [lift_assembly("basket", variant, part)]
