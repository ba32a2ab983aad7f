"""Bench (screw, test): a long, narrow seat lying upside down with two rows of three leg holes
(both ends and the middle); a leg screws into any of the six.

Unseen against the training desks and the validation tables: the seat is two to three times as long
as it is deep, so the thread drags a long lever about a hole that may sit in the middle of a long
edge (a desk's holes are all near corners), and the middle holes put the hole far from both ends.
"""
from __future__ import annotations

import numpy as np

from ..spec import PartSpec, Primitive
from . import Param, register_furniture
from ._shapes import WOOD, leg_part, screw_assemblies

SCHEMA = {
    "length": Param(0.8, 0.5, 1.0, draw=(0.6, 0.85)),
    "depth": Param(0.28, 0.18, 0.4, draw=(0.22, 0.32)),
    "thickness": Param(0.04, 0.02, 0.06, draw=(0.025, 0.04)),
    "end_inset": Param(0.06, 0.03, 0.15, draw=(0.05, 0.1)),
    "side_inset": Param(0.05, 0.03, 0.1, draw=(0.04, 0.06)),
    "leg_profile": Param("square", choices=("round", "square")),
    "leg_radius": Param(0.022, 0.012, 0.035, draw=(0.016, 0.026)),
    "leg_length": Param(0.28, 0.15, 0.4, draw=(0.2, 0.32)),
}
VARIANTS: list[dict] = []  # catalog 2 draws its variants (parts/editions.py)


@register_furniture("bench", ("screw",), SCHEMA, VARIANTS)
def generate(variant: str, p: dict):
    L, d, t = p["length"], p["depth"], p["thickness"]
    seat = PartSpec(f"bench-{variant}-seat", "bench", "base", {"variant": variant, **p},
                    (Primitive("box", (L / 2, d / 2, t / 2), (0, 0, t / 2)),), WOOD, 0.3, (0.6, 0.45, 0.3))
    leg = leg_part(f"bench-{variant}-leg", "bench", variant, p["leg_profile"], p["leg_radius"], p["leg_length"])
    x = L / 2 - p["end_inset"]
    y = d / 2 - p["side_inset"]
    holes = np.array([[sx * x, sy * y] for sy in (-1, 1) for sx in (-1, 0, 1)])
    return [seat, leg], screw_assemblies("bench", variant, seat, holes, [leg], t, 370.0)
