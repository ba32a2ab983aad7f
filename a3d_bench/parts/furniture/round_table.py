"""Round table (screw, test): a disc top with holes on a circle (or a single centre pedestal hole)."""
from __future__ import annotations

import numpy as np

from ..spec import PartSpec, Primitive
from . import Param, register_furniture
from ._shapes import WOOD, circle_points, leg_part, screw_assemblies

SCHEMA = {
    "radius": Param(0.3, 0.15, 0.5, draw=(0.24, 0.38)),
    "thickness": Param(0.03, 0.015, 0.06, draw=(0.025, 0.045)),
    "n_holes": Param(3, 1, 6, draw=(3, 4), step=1),
    "hole_radius": Param(0.22, 0.0, 0.45, draw=(0.14, 0.2)),
    "leg_profile": Param("round", choices=("round", "square")),
    "leg_radius": Param(0.022, 0.01, 0.05, draw=(0.018, 0.028)),
    "leg_length": Param(0.3, 0.1, 0.45, draw=(0.25, 0.35)),
}
VARIANTS = [
    {"name": "three-leg", "radius": 0.3, "n_holes": 3, "hole_radius": 0.24},
    {"name": "four-leg", "radius": 0.36, "n_holes": 4, "hole_radius": 0.29, "leg_profile": "square"},
    {"name": "pedestal", "radius": 0.26, "n_holes": 1, "hole_radius": 0.0, "leg_radius": 0.04,
     "thickness": 0.04},
]


@register_furniture("round_table", ("screw",), SCHEMA, VARIANTS)
def generate(variant: str, p: dict):
    t = p["thickness"]
    top = PartSpec(f"round_table-{variant}-top", "round_table", "base", {"variant": variant, **p},
                   (Primitive("cylinder", (p["radius"], t / 2), (0, 0, t / 2)),), WOOD, 0.3, (0.55, 0.4, 0.3))
    leg = leg_part(f"round_table-{variant}-leg", "round_table", variant, p["leg_profile"], p["leg_radius"],
                   p["leg_length"])
    n = int(p["n_holes"])
    holes = circle_points(p["hole_radius"], n, np.pi / 6) if p["hole_radius"] > 0 else np.zeros((1, 2))
    return [top, leg], screw_assemblies("round_table", variant, top, holes, [leg], t, 370.0)
