"""Desk (screw, train): a flat top of varied outline lying on the table; a leg screws into a hole near a corner."""
from __future__ import annotations

from ..spec import PartSpec, Primitive
from . import Param, register_furniture
from ._shapes import WOOD, inset_vertices, leg_part, outline, screw_assemblies

SCHEMA = {
    "shape": Param("rectangle", choices=("rectangle", "trapezoid", "triangle", "polygon")),
    "n_sides": Param(6, 5, 8, draw=(5, 8), step=1),
    "width": Param(0.6, 0.3, 1.0, draw=(0.5, 0.7)),
    "depth": Param(0.4, 0.2, 0.8, draw=(0.3, 0.5)),
    "thickness": Param(0.025, 0.012, 0.05, draw=(0.02, 0.035)),
    "hole_inset": Param(0.05, 0.02, 0.15, draw=(0.04, 0.09)),
    "leg_profile": Param("round", choices=("round", "square")),
    "leg_radius": Param(0.02, 0.01, 0.04, draw=(0.015, 0.025)),
    "leg_length": Param(0.25, 0.1, 0.4, draw=(0.2, 0.3)),
}
VARIANTS = [
    {"name": "rect-wide", "shape": "rectangle", "width": 0.64, "depth": 0.4},
    {"name": "rect-narrow", "shape": "rectangle", "width": 0.5, "depth": 0.28, "hole_inset": 0.035,
     "leg_profile": "square", "leg_radius": 0.018},
    {"name": "trapezoid-a", "shape": "trapezoid", "width": 0.6, "depth": 0.38, "leg_length": 0.22},
    {"name": "trapezoid-b", "shape": "trapezoid", "width": 0.7, "depth": 0.3, "hole_inset": 0.07,
     "leg_profile": "square"},
    {"name": "triangle", "shape": "triangle", "width": 0.6, "depth": 0.5, "hole_inset": 0.09},
    {"name": "pentagon", "shape": "polygon", "n_sides": 5, "width": 0.5, "depth": 0.5, "thickness": 0.03},
    {"name": "hexagon", "shape": "polygon", "n_sides": 6, "width": 0.56, "depth": 0.48, "leg_radius": 0.025,
     "leg_length": 0.3},
]


@register_furniture("desk", ("screw",), SCHEMA, VARIANTS)
def generate(variant: str, p: dict):
    poly = outline(p["shape"], p["width"], p["depth"], int(p["n_sides"]))
    t = p["thickness"]
    top = PartSpec(f"desk-{variant}-top", "desk", "base", {"variant": variant, **p},
                   (Primitive("prism", (t / 2,), (0, 0, t / 2), tuple(map(tuple, poly))),), WOOD, 0.3,
                   (0.76, 0.6, 0.42))
    leg = leg_part(f"desk-{variant}-leg", "desk", variant, p["leg_profile"], p["leg_radius"], p["leg_length"])
    holes = inset_vertices(poly, p["hole_inset"])
    return [top, leg], screw_assemblies("desk", variant, top, holes, [leg], t, 370.0)
