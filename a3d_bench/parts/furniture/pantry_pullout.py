"""Pantry pull-out (push and pull, test): a tall, narrow cabinet with a full-height pull-out: a front
panel and a back panel joined by three shelves, running out along the cabinet's depth, its bar
handle high on the front panel.

Unseen against the training drawers and the validation types: the pulled part is taller than the
body is wide and its handle sits near the top, so the pull tips the narrow body forward about its
front edge as much as it slides it; the body's front is the pull-out's own panel, so the only fixed
faces square to the pull are the narrow frame around it.
"""
from __future__ import annotations

from ..spec import AssemblySpec, Coupling, PartSpec, Primitive
from . import Param, register_furniture
from ._shapes import WOOD, open_box, rail_strength

SCHEMA = {
    "width": Param(0.18, 0.12, 0.26, draw=(0.14, 0.22)),
    "depth": Param(0.3, 0.22, 0.4, draw=(0.26, 0.36)),
    "height": Param(0.48, 0.35, 0.6, draw=(0.4, 0.56)),
    "wall": Param(0.015, 0.01, 0.02, draw=(0.012, 0.018)),
    "plinth": Param(0.04, 0.0, 0.07, draw=(0.02, 0.06)),
    "handle_height": Param(0.8, 0.6, 0.9, draw=(0.7, 0.88)),   # fraction of the panel height
    "travel_fraction": Param(0.5, 0.3, 0.7, draw=(0.4, 0.65)),
}
VARIANTS: list[dict] = []  # catalog 2 draws its variants (parts/editions.py)
GAP = 0.004
PANEL = 0.012


@register_furniture("pantry_pullout", ("push", "pull"), SCHEMA, VARIANTS)
def generate(variant: str, p: dict):
    w, d, h, t, pl = p["width"], p["depth"], p["height"], p["wall"], p["plinth"]
    # the carcass: open at the front, standing on a plinth set back 2 cm
    carcass = tuple(Primitive(q.kind, q.size, (q.pos[0], q.pos[1], q.pos[2] + pl)) for q in
                    open_box(w, d, h - pl, t, open_side="front"))
    plinth = (Primitive("box", (d / 2 - 0.02, w / 2 - 0.01, pl / 2), (-0.02, 0, pl / 2)),) if pl > 0 else ()
    body = PartSpec(f"pantry_pullout-{variant}-cabinet", "pantry_pullout", "base", {"variant": variant, **p},
                    carcass + plinth, WOOD, 0.3, (0.62, 0.6, 0.55))
    # the pull-out: front panel over the opening, back panel, three shelves between them
    ow, oh = w - 2 * t - 2 * GAP, h - pl - 2 * t - 2 * GAP     # inside the carcass
    depth = d - t - GAP - 0.002
    front = Primitive("box", (PANEL / 2, ow / 2, oh / 2), (depth / 2 - PANEL / 2, 0, oh / 2))
    back = Primitive("box", (PANEL / 2, ow / 2, oh / 2), (-depth / 2 + PANEL / 2, 0, oh / 2))
    shelves = tuple(Primitive("box", (depth / 2 - PANEL, ow / 2 - 0.002, 0.006), (0, 0, z))
                    for z in (0.006, oh / 3, 2 * oh / 3))
    hz = p["handle_height"] * oh
    bar = Primitive("box", (0.012, 0.01, 0.05), (depth / 2 + 0.012, 0, min(hz, oh - 0.05)))
    pullout = PartSpec(f"pantry_pullout-{variant}-pullout", "pantry_pullout", "operated", {"variant": variant},
                       (front, back) + shelves + (bar,), WOOD, 0.3, (0.85, 0.8, 0.7))
    origin = (t / 2 + GAP / 2 - 0.001, 0.0, pl + t + GAP)
    anchor = (origin[0] + depth / 2 + 0.024, 0.0, origin[2] + min(hz, oh - 0.05))
    travel = round(p["travel_fraction"] * depth, 4)
    asm = AssemblySpec(f"pantry_pullout-{variant}", "pantry_pullout", ("push", "pull"), body.id, pullout.id, origin,
                       Coupling("rail", (1, 0, 0), anchor, travel, rail_strength(body)), {"variant": variant})
    return [body, pullout], [asm]
