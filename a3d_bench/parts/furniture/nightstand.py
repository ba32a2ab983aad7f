"""Nightstand (push and pull, validation): a small carcass raised on four legs under an overhanging top
plate, with one drawer in the slot under the top (below a front rail) and, when the carcass is tall
enough, an open niche below it behind a divider.

Unseen against the training drawers: the base stands on legs (a
small footprint under a top-heavy body, so it tips and walks easily), the drawer runs high above
the table (its handle up to ~0.4 m) under a top that overhangs the front and the sides, and the
body often has an open niche under the drawer.
"""
from __future__ import annotations

from ..spec import AssemblySpec, Coupling, PartSpec, Primitive
from . import Param, register_furniture
from ._shapes import WOOD, open_box, rail_strength

SCHEMA = {
    "width": Param(0.36, 0.25, 0.5, draw=(0.3, 0.45)),
    "depth": Param(0.32, 0.22, 0.42, draw=(0.26, 0.38)),
    "body_height": Param(0.2, 0.12, 0.28, draw=(0.15, 0.25)),    # carcass under the top plate
    "leg_height": Param(0.14, 0.06, 0.22, draw=(0.08, 0.2)),
    "leg": Param(0.018, 0.01, 0.03, draw=(0.014, 0.022)),          # leg half size / radius
    "leg_profile": Param("square", choices=("square", "round")),
    "wall": Param(0.014, 0.008, 0.02, draw=(0.01, 0.016)),
    "top": Param(0.02, 0.01, 0.03, draw=(0.015, 0.025)),           # top plate thickness
    "overhang": Param(0.025, 0.0, 0.06, draw=(0.01, 0.04)),        # top plate beyond the carcass
    "rail": Param(0.05, 0.02, 0.07, draw=(0.045, 0.06)),           # front rail between the drawer and the top
    "drawer_height": Param(0.08, 0.04, 0.2, draw=(0.06, 0.1)),     # the drawer slot (clamped to the carcass)
    "handle": Param("knob", choices=("knob", "bar")),
    "travel_fraction": Param(0.45, 0.25, 0.7, draw=(0.35, 0.6)),
}
VARIANTS = []
GAP = 0.004          # drawer-to-carcass clearance
NICHE_MIN = 0.035    # the smallest open niche worth a divider; below it the drawer takes the carcass
BOX_WALL = 0.01
HANDLES = {"knob": (0.012, 0.02, 0.01), "bar": (0.012, 0.055, 0.007)}  # half sizes (x, y, z)


@register_furniture("nightstand", ("push", "pull"), SCHEMA, VARIANTS)
def generate(variant: str, p: dict):
    w, d, hb, lh, t = p["width"], p["depth"], p["body_height"], p["leg_height"], p["wall"]
    tt, ov, lg, rail = p["top"], p["overhang"], p["leg"], p["rail"]
    inner = hb - t - rail                # between the bottom plate and the front rail
    slot = min(p["drawer_height"], inner)
    niche = inner - slot - t             # open space under the divider
    if niche < NICHE_MIN:
        slot, niche = inner, 0.0
    z_slot = lh + hb - rail - slot       # the slot's floor (divider top or bottom plate top)
    carcass = [
        Primitive("box", (d / 2, w / 2, t / 2), (0, 0, lh + t / 2)),                              # bottom
        Primitive("box", (d / 2, t / 2, (hb - t) / 2), (0, -w / 2 + t / 2, lh + (hb + t) / 2)),    # left
        Primitive("box", (d / 2, t / 2, (hb - t) / 2), (0, w / 2 - t / 2, lh + (hb + t) / 2)),     # right
        Primitive("box", (t / 2, w / 2 - t, (hb - t) / 2), (-d / 2 + t / 2, 0, lh + (hb + t) / 2)),  # back
        Primitive("box", (t / 2, w / 2 - t, rail / 2), (d / 2 - t / 2, 0, lh + hb - rail / 2)),      # front rail
        # the top plate, flush at the back, overhanging the front and both sides
        Primitive("box", (d / 2 + ov / 2, w / 2 + ov, tt / 2), (ov / 2, 0, lh + hb + tt / 2)),
    ]
    if niche > 0:
        carcass.append(Primitive("box", (d / 2 - t / 2, w / 2 - t, t / 2), (t / 2, 0, z_slot - t / 2)))
    lx, ly = d / 2 - lg, w / 2 - lg
    for sx in (-1, 1):
        for sy in (-1, 1):
            if p["leg_profile"] == "round":
                carcass.append(Primitive("cylinder", (lg, lh / 2), (sx * lx, sy * ly, lh / 2)))
            else:
                carcass.append(Primitive("box", (lg, lg, lh / 2), (sx * lx, sy * ly, lh / 2)))
    body = PartSpec(f"nightstand-{variant}-body", "nightstand", "base", {"variant": variant, **p},
                    tuple(carcass), WOOD, 0.3, (0.52, 0.36, 0.24))
    # the drawer: front 2 mm inside the carcass front, GAP clear of the sides, back, floor and top
    bw, bd, bh = w - 2 * t - 2 * GAP, d - t - GAP - 0.002, slot - 2 * GAP
    hx, hy, hz = HANDLES[p["handle"]]
    grip = Primitive("box", (hx, hy, hz), (bd / 2 + hx, 0, bh / 2))
    drawer = PartSpec(f"nightstand-{variant}-drawer", "nightstand", "operated",
                      {"variant": variant, "handle": p["handle"]},
                      open_box(bw, bd, bh, BOX_WALL, open_side="top") + (grip,), WOOD, 0.3, (0.78, 0.6, 0.42))
    origin = (d / 2 - 0.002 - bd / 2, 0.0, z_slot + GAP)
    travel = round(p["travel_fraction"] * bd, 4)
    asm = AssemblySpec(f"nightstand-{variant}", "nightstand", ("push", "pull"), body.id, drawer.id, origin,
                       Coupling("rail", (1, 0, 0), (origin[0] + bd / 2 + 2 * hx, 0.0, origin[2] + bh / 2), travel,
                                rail_strength(body)),
                       {"variant": variant, "handle": p["handle"], "niche": niche > 0})
    return [body, drawer], [asm]
