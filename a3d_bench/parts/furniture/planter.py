"""Planter (pick-up, test): a tapered ceramic pot, round or polygonal, wider at the top than at the
bottom: 3-5 stacked wall rings whose radius grows ring by ring (a stepped taper) on a flat bottom,
and an outward lip band at the top (the rim a hand pinches: the top ring's wall plus the lip).

Unseen against the training baskets: a round or polygonal tapered body (the rim overhangs the
foot), a thick rim band sticking out of the wall, and a heavy material (terracotta, ~1900 kg/m^3)
on thin walls, so that most of the mass is in the wall and the rim.
"""
from __future__ import annotations

import numpy as np

from ..spec import PartSpec, Primitive
from . import Param, register_furniture
from ._shapes import lift_assembly, ring_segments

SCHEMA = {
    "radius": Param(0.08, 0.06, 0.12, draw=(0.07, 0.09)),          # bottom ring's outer (vertex) radius
    "height": Param(0.13, 0.08, 0.22, draw=(0.1, 0.16)),
    "wall": Param(0.007, 0.005, 0.012, draw=(0.005, 0.008)),
    "rings": Param(4, choices=(3, 4, 5)),
    "taper": Param(0.5, 0.0, 0.7, draw=(0.3, 0.65)),               # radius step per ring / the wall
    "lip": Param(0.008, 0.003, 0.016, draw=(0.005, 0.01)),         # how far the lip sticks out
    "lip_height": Param(0.028, 0.022, 0.045, draw=(0.022, 0.032)),  # the lip band (the tool's grasp)
    "sides": Param(16, choices=(8, 12, 16)),                       # 16: round; multiples of 4
}
VARIANTS = []
DENSITY = 1900.0  # kg/m^3, terracotta


@register_furniture("planter", ("pickup",), SCHEMA, VARIANTS)
def generate(variant: str, p: dict):
    r0, h, t, n = p["radius"], p["height"], p["wall"], int(p["rings"])
    lh, lip, sides = p["lip_height"], p["lip"], int(p["sides"])
    step = p["taper"] * t             # < t: each ring overlaps the one below
    tb = t                            # bottom thickness
    a = np.linspace(0, 2 * np.pi, sides, endpoint=False)
    foot = tuple((float(r0 * np.cos(x)), float(r0 * np.sin(x))) for x in a)
    prims = (Primitive("prism", (tb / 2,), (0, 0, tb / 2), foot),)
    ring_h = (h - lh - tb) / n
    for k in range(n):
        rk = r0 + k * step
        prims += ring_segments(rk - t, rk, tb + k * ring_h, ring_h, sides)
    r_top = r0 + (n - 1) * step
    prims += ring_segments(r_top - t, r_top + lip, h - lh, lh, sides)   # the lip band
    part = PartSpec(f"planter-{variant}-body", "planter", "base", {"variant": variant, **p}, prims, DENSITY, 0.6,
                    (0.72, 0.4, 0.26))
    return [part], [lift_assembly("planter", variant, part)]
