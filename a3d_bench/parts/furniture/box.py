"""Box (pick-up, test): a closed storage box, optionally with an overhanging lid."""
from __future__ import annotations

from ..spec import PartSpec, Primitive
from . import Param, register_furniture
from ._shapes import lift_assembly

SCHEMA = {
    "width": Param(0.3, 0.1, 0.5),
    "depth": Param(0.2, 0.1, 0.4),
    "height": Param(0.15, 0.05, 0.3),
    "lid_overhang": Param(0.0, 0.0, 0.02),
    "lid_height": Param(0.02, 0.01, 0.04),
}
VARIANTS = [
    {"name": "shoebox", "width": 0.32, "depth": 0.2, "height": 0.12, "lid_overhang": 0.008},
    {"name": "cube", "width": 0.2, "depth": 0.2, "height": 0.2},
    {"name": "flat", "width": 0.4, "depth": 0.3, "height": 0.07, "lid_overhang": 0.015},
]


@register_furniture("box", ("pickup",), SCHEMA, VARIANTS)
def generate(variant: str, p: dict):
    w, d, h, o, lh = p["width"], p["depth"], p["height"], p["lid_overhang"], p["lid_height"]
    prims = (Primitive("box", (d / 2, w / 2, (h - lh) / 2), (0, 0, (h - lh) / 2)),
             Primitive("box", (d / 2 + o, w / 2 + o, lh / 2), (0, 0, h - lh / 2)))
    part = PartSpec(f"box-{variant}-body", "box", "base", {"variant": variant, **p}, prims, 250.0, 0.5,
                    (0.8, 0.7, 0.5))
    return [part], [lift_assembly("box", variant, part)]
