"""Square table (screw, test): a square top with four corner holes and square or round legs."""
from __future__ import annotations

from ..spec import PartSpec, Primitive
from . import Param, register_furniture
from ._shapes import WOOD, inset_vertices, leg_part, outline, screw_assemblies

SCHEMA = {
    "size": Param(0.5, 0.25, 0.9, draw=(0.4, 0.7)),
    "thickness": Param(0.03, 0.015, 0.06, draw=(0.025, 0.045)),
    "hole_inset": Param(0.05, 0.02, 0.15, draw=(0.04, 0.09)),
    "leg_profile": Param("square", choices=("round", "square")),
    "leg_radius": Param(0.022, 0.01, 0.04, draw=(0.018, 0.028)),
    "leg_length": Param(0.3, 0.1, 0.45, draw=(0.25, 0.35)),
}
VARIANTS = [
    {"name": "small", "size": 0.4, "hole_inset": 0.04},
    {"name": "medium", "size": 0.55, "leg_profile": "round", "leg_radius": 0.025},
    {"name": "large-thick", "size": 0.7, "thickness": 0.045, "hole_inset": 0.09, "leg_length": 0.35},
]


@register_furniture("square_table", ("screw",), SCHEMA, VARIANTS)
def generate(variant: str, p: dict):
    s, t = p["size"], p["thickness"]
    top = PartSpec(f"square_table-{variant}-top", "square_table", "base", {"variant": variant, **p},
                   (Primitive("box", (s / 2, s / 2, t / 2), (0, 0, t / 2)),), WOOD, 0.3, (0.62, 0.5, 0.38))
    leg = leg_part(f"square_table-{variant}-leg", "square_table", variant, p["leg_profile"], p["leg_radius"],
                   p["leg_length"])
    holes = inset_vertices(outline("rectangle", s, s), p["hole_inset"])
    return [top, leg], screw_assemblies("square_table", variant, top, holes, [leg], t, 370.0)
