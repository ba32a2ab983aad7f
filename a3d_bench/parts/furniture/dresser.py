"""Dresser (push and pull, test): a chest of 2-4 stacked drawers. One assembly per drawer slot: that
slot's drawer box runs on rails, the other slots are closed drawer fronts fixed to the body.

Unseen against the training drawers: the body has dividers and a face of closed fronts and knobs,
and the operated drawer sits at different heights in a taller, heavier body.
"""
from __future__ import annotations

from ..spec import AssemblySpec, Coupling, PartSpec, Primitive
from . import Param, register_furniture
from ._shapes import WOOD, open_box, rail_strength

SCHEMA = {
    "width": Param(0.4, 0.25, 0.6, draw=(0.3, 0.48)),
    "depth": Param(0.3, 0.2, 0.45, draw=(0.26, 0.34)),
    "height": Param(0.34, 0.18, 0.5, draw=(0.26, 0.42)),
    "wall": Param(0.015, 0.01, 0.025, draw=(0.012, 0.018)),
    "drawers": Param(3, choices=(2, 3, 4)),
    "travel_fraction": Param(0.4, 0.2, 0.6, draw=(0.3, 0.45)),
}
VARIANTS = [
    {"name": "two", "width": 0.46, "depth": 0.3, "height": 0.26, "drawers": 2},
    {"name": "three", "width": 0.4, "depth": 0.32, "height": 0.36, "drawers": 3},
    {"name": "four-narrow", "width": 0.3, "depth": 0.28, "height": 0.4, "drawers": 4, "travel_fraction": 0.35},
]


def slot_bounds(h: float, t: float, n: int) -> list[tuple[float, float]]:
    """(z bottom, height) of each of n drawer openings between the bottom, dividers and top plate."""
    s = (h - 2 * t - (n - 1) * t) / n
    return [(t + k * (s + t), s) for k in range(n)]


@register_furniture("dresser", ("push", "pull"), SCHEMA, VARIANTS)
def generate(variant: str, p: dict):
    w, d, h, t, n = p["width"], p["depth"], p["height"], p["wall"], int(p["drawers"])
    slots = slot_bounds(h, t, n)
    dividers = tuple(Primitive("box", (d / 2, w / 2 - t, t / 2), (0, 0, z - t / 2)) for z, _ in slots[1:])
    body_plates = open_box(w, d, h, t, open_side="front") + dividers
    # every slot has the same height, so one drawer box fits them all (4 mm clearance all round)
    bw, bd, bh = w - 2 * t - 0.008, d - t - 0.004, slots[0][1] - 0.008
    box = PartSpec(f"dresser-{variant}-box", "dresser", "operated", {"variant": variant},
                   open_box(bw, bd, bh, 0.01, open_side="top")
                   + (Primitive("box", (0.012, 0.03, 0.008), (bd / 2 + 0.012, 0, bh / 2)),),
                   WOOD, 0.3, (0.8, 0.62, 0.45))
    parts, assemblies = [box], []
    for k, (z, _) in enumerate(slots):
        # the other slots: a closed front (flush with the body) and its knob
        fronts = tuple(q for j, (zj, sj) in enumerate(slots) if j != k for q in (
            Primitive("box", (0.006, w / 2 - t - 0.002, sj / 2 - 0.002), (d / 2 - 0.006, 0, zj + sj / 2)),
            Primitive("box", (0.012, 0.03, 0.008), (d / 2 + 0.012, 0, zj + sj / 2))))
        body = PartSpec(f"dresser-{variant}-s{k}-body", "dresser", "base", {"variant": variant, "slot": k, **p},
                        body_plates + fronts, WOOD, 0.3, (0.55, 0.4, 0.3))
        origin = (t / 2, 0.0, z + 0.004)
        travel = round(p["travel_fraction"] * bd, 4)
        assemblies.append(AssemblySpec(
            f"dresser-{variant}-s{k}", "dresser", ("push", "pull"), body.id, box.id, origin,
            Coupling("rail", (1, 0, 0), (origin[0] + bd / 2 + 0.024, 0.0, origin[2] + bh / 2), travel,
                     rail_strength(body)),
            {"variant": variant, "slot": k}))
        parts.append(body)
    return parts, assemblies
