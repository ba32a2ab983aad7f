"""Cross foot (screw, test): the cross-shaped foot of a coat stand or a swivel chair lying upside down:
three to five thin arms from a central hub, a leg (caster stem) hole near the end of each arm.

Unseen against the training desks and the validation tables: the base is mostly empty space between
narrow arms, light for its span, and every hole is at the end of an arm far from the hub that
carries most of the mass, so the thread's drag acts on a long lever.
"""
from __future__ import annotations

import numpy as np

from ..spec import PartSpec, Primitive
from . import Param, register_furniture
from ._shapes import WOOD, circle_points, leg_part, screw_assemblies

SCHEMA = {
    "arms": Param(4, choices=(3, 4, 5)),
    "span": Param(0.3, 0.18, 0.45, draw=(0.22, 0.36)),        # hub centre to arm end
    "arm_width": Param(0.05, 0.03, 0.08, draw=(0.04, 0.065)),
    "thickness": Param(0.035, 0.02, 0.06, draw=(0.028, 0.05)),
    "hub_radius": Param(0.06, 0.04, 0.1, draw=(0.05, 0.08)),
    "hole_inset": Param(0.03, 0.02, 0.06, draw=(0.025, 0.04)),
    "leg_profile": Param("round", choices=("round", "square")),
    "leg_radius": Param(0.018, 0.01, 0.025, draw=(0.014, 0.02)),
    "leg_length": Param(0.2, 0.1, 0.35, draw=(0.14, 0.26)),
}
VARIANTS: list[dict] = []  # catalog 2 draws its variants (parts/editions.py)


def arm_polygon(angle: float, span: float, width: float) -> tuple[tuple[float, float], ...]:
    """A convex quad from the hub centre to `span` along `angle`, `width` wide (CCW)."""
    u = np.array([np.cos(angle), np.sin(angle)])
    n = np.array([-u[1], u[0]]) * width / 2
    quad = [-n, u * span - n, u * span + n, n]
    return tuple((float(x), float(y)) for x, y in quad)


@register_furniture("cross_foot", ("screw",), SCHEMA, VARIANTS)
def generate(variant: str, p: dict):
    k, s, aw, t = int(p["arms"]), p["span"], p["arm_width"], p["thickness"]
    angles = np.arange(k) * 2 * np.pi / k + np.pi / 2
    prims = (Primitive("cylinder", (p["hub_radius"], t / 2), (0, 0, t / 2)),) + tuple(
        Primitive("prism", (t / 2,), (0, 0, t / 2), arm_polygon(a, s, aw)) for a in angles)
    base = PartSpec(f"cross_foot-{variant}-foot", "cross_foot", "base", {"variant": variant, **p}, prims, WOOD, 0.3,
                    (0.3, 0.3, 0.33))
    leg = leg_part(f"cross_foot-{variant}-stem", "cross_foot", variant, p["leg_profile"], p["leg_radius"],
                   p["leg_length"])
    holes = circle_points(s - p["hole_inset"], k, np.pi / 2)
    return [base, leg], screw_assemblies("cross_foot", variant, base, holes, [leg], t, 370.0)
