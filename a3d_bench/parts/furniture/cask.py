"""Cask (pick-up, test): a solid upright barrel with a bulged middle band and end hoops."""
from __future__ import annotations

from ..spec import PartSpec, Primitive
from . import Param, register_furniture
from ._shapes import lift_assembly

SCHEMA = {
    "radius": Param(0.1, 0.05, 0.18),
    "height": Param(0.22, 0.1, 0.35),
    "bulge": Param(0.012, 0.0, 0.03),
}
VARIANTS = [
    {"name": "keg", "radius": 0.09, "height": 0.2},
    {"name": "barrel", "radius": 0.12, "height": 0.28, "bulge": 0.02},
    {"name": "squat", "radius": 0.13, "height": 0.15, "bulge": 0.006},
]


@register_furniture("cask", ("pickup",), SCHEMA, VARIANTS)
def generate(variant: str, p: dict):
    r, h, b = p["radius"], p["height"], p["bulge"]
    band = h / 3
    prims = (Primitive("cylinder", (r, band / 2), (0, 0, band / 2)),
             Primitive("cylinder", (r + b, band / 2), (0, 0, 1.5 * band)),
             Primitive("cylinder", (r, band / 2), (0, 0, 2.5 * band)))
    part = PartSpec(f"cask-{variant}-body", "cask", "base", {"variant": variant, **p}, prims, 350.0, 0.5,
                    (0.55, 0.35, 0.2))
    return [part], [lift_assembly("cask", variant, part)]
