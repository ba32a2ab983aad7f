"""Chair (screw, test): a seat with a back rail standing along one edge; legs screw in near the corners."""
from __future__ import annotations

from ..spec import PartSpec, Primitive
from . import Param, register_furniture
from ._shapes import WOOD, inset_vertices, leg_part, outline, screw_assemblies

SCHEMA = {
    "width": Param(0.42, 0.3, 0.6, draw=(0.38, 0.52)),
    "depth": Param(0.4, 0.3, 0.6, draw=(0.36, 0.5)),
    "thickness": Param(0.03, 0.015, 0.05, draw=(0.025, 0.04)),
    "back_height": Param(0.12, 0.04, 0.3, draw=(0.06, 0.22)),
    "back_thickness": Param(0.025, 0.015, 0.05, draw=(0.02, 0.035)),
    "hole_inset": Param(0.045, 0.02, 0.1, draw=(0.04, 0.07)),
    "leg_profile": Param("square", choices=("round", "square")),
    "leg_radius": Param(0.018, 0.01, 0.035, draw=(0.014, 0.022)),
    "leg_length": Param(0.2, 0.1, 0.35, draw=(0.15, 0.28)),
}
VARIANTS = [
    {"name": "dining", "width": 0.42, "depth": 0.4, "back_height": 0.12},
    {"name": "wide-low-back", "width": 0.52, "depth": 0.42, "back_height": 0.06, "leg_profile": "round"},
    {"name": "deep-high-back", "width": 0.4, "depth": 0.5, "back_height": 0.22, "back_thickness": 0.035,
     "hole_inset": 0.07},
]


@register_furniture("chair", ("screw",), SCHEMA, VARIANTS)
def generate(variant: str, p: dict):
    w, d, t = p["width"], p["depth"], p["thickness"]
    bt, bh = p["back_thickness"], p["back_height"]
    seat = Primitive("box", (w / 2, d / 2, t / 2), (0, 0, t / 2))
    back = Primitive("box", (w / 2, bt / 2, bh / 2), (0, d / 2 - bt / 2, t + bh / 2))
    base = PartSpec(f"chair-{variant}-seat", "chair", "base", {"variant": variant, **p}, (seat, back), WOOD, 0.3,
                    (0.35, 0.42, 0.55))
    leg = leg_part(f"chair-{variant}-leg", "chair", variant, p["leg_profile"], p["leg_radius"], p["leg_length"])
    holes = inset_vertices(outline("rectangle", w, d), p["hole_inset"])
    holes = holes[holes[:, 1] < d / 2 - bt - p["leg_radius"] - 0.01]  # the back rail covers the rear holes
    return [base, leg], screw_assemblies("chair", variant, base, holes, [leg], t, 180.0)
