"""Stool (screw, test): a thick small seat (round, square or triangular) with three or four leg holes."""
from __future__ import annotations

import numpy as np

from ..spec import PartSpec, Primitive
from . import Param, register_furniture
from ._shapes import WOOD, circle_points, leg_part, screw_assemblies

SCHEMA = {
    "seat": Param("round", choices=("round", "square", "triangle")),
    "size": Param(0.17, 0.1, 0.3, draw=(0.16, 0.22)),
    "thickness": Param(0.04, 0.02, 0.07, draw=(0.035, 0.055)),
    "hole_radius": Param(0.12, 0.04, 0.25, draw=(0.09, 0.12)),
    "leg_profile": Param("round", choices=("round", "square")),
    "leg_radius": Param(0.018, 0.01, 0.035, draw=(0.014, 0.022)),
    "leg_length": Param(0.22, 0.1, 0.4, draw=(0.18, 0.28)),
}
VARIANTS = [
    {"name": "round", "seat": "round", "size": 0.17, "hole_radius": 0.12},
    {"name": "square", "seat": "square", "size": 0.16, "hole_radius": 0.15, "leg_profile": "square"},
    {"name": "triangle", "seat": "triangle", "size": 0.2, "hole_radius": 0.12, "thickness": 0.05},
]


@register_furniture("stool", ("screw",), SCHEMA, VARIANTS)
def generate(variant: str, p: dict):
    s, t = p["size"], p["thickness"]
    if p["seat"] == "round":
        prim = Primitive("cylinder", (s, t / 2), (0, 0, t / 2))
        holes = circle_points(p["hole_radius"], 3, np.pi / 2)
    elif p["seat"] == "square":
        prim = Primitive("box", (s, s, t / 2), (0, 0, t / 2))
        holes = circle_points(p["hole_radius"], 4, np.pi / 4)
    else:
        poly = circle_points(s, 3, np.pi / 2)
        prim = Primitive("prism", (t / 2,), (0, 0, t / 2), tuple(map(tuple, poly)))
        holes = circle_points(min(p["hole_radius"], 0.6 * s), 3, np.pi / 2)
    seat = PartSpec(f"stool-{variant}-seat", "stool", "base", {"variant": variant, **p}, (prim,), WOOD, 0.3,
                    (0.5, 0.35, 0.25))
    leg = leg_part(f"stool-{variant}-leg", "stool", variant, p["leg_profile"], p["leg_radius"], p["leg_length"])
    return [seat, leg], screw_assemblies("stool", variant, seat, holes, [leg], t, 370.0)
