"""Lid box (push and pull, validation): a closed box whose top is a sliding lid. The side walls (y) carry a
raised guide rail each, with a lip over the lid's edge, and a back board closes them at -x and rises
above the lid, so the lid runs in two grooves along x, stops against the back board and slides out
over the front wall (+x); a knob block stands on the lid's top near its +x edge.

Unseen against the training drawers: the operated part slides across
the top of the base, in the plane of its top face, rather than out of its front or across it; the
handle stands on the part's top surface (the tool pushes or pulls it horizontally from the +x side
above the box), and the base is a small closed box with no opening in its front: what blocks it
against a pull is the back board's front face, above the sliding lid, across the box from the
handle.
"""
from __future__ import annotations

from ..spec import AssemblySpec, Coupling, PartSpec, Primitive
from . import Param, register_furniture
from ._shapes import WOOD, open_box, rail_strength

SCHEMA = {
    "width": Param(0.3, 0.2, 0.45, draw=(0.22, 0.4)),
    "depth": Param(0.26, 0.18, 0.4, draw=(0.2, 0.35)),
    "height": Param(0.14, 0.08, 0.22, draw=(0.1, 0.2)),
    "wall": Param(0.012, 0.008, 0.02, draw=(0.01, 0.016)),
    "lid": Param(0.018, 0.01, 0.025, draw=(0.016, 0.022)),          # lid plate thickness
    "lip": Param(0.016, 0.008, 0.03, draw=(0.012, 0.02)),          # how far the guide lips reach in
    "lip_thickness": Param(0.008, 0.005, 0.015, draw=(0.006, 0.01)),
    "back_board": Param(0.07, 0.015, 0.12, draw=(0.06, 0.09)),     # the back board's rise above the lid's top
    "knob_height": Param(0.024, 0.015, 0.04, draw=(0.018, 0.03)),  # above the lid's top
    "knob_inset": Param(0.03, 0.015, 0.08, draw=(0.018, 0.05)),    # knob centre from the lid's +x edge
    "knob_offset": Param(0.0, -0.8, 0.8, draw=(-0.6, 0.6)),        # across the free width between the lips
    "travel_fraction": Param(0.55, 0.3, 0.75, draw=(0.4, 0.7)),
}
VARIANTS = []
GAP = 0.004                 # lid-to-body clearance (wall tops, guide rails, lips)
KNOB = (0.012, 0.02)        # knob half sizes (x, y); its height is a parameter


@register_furniture("lid_box", ("push", "pull"), SCHEMA, VARIANTS)
def generate(variant: str, p: dict):
    w, d, h, t, lt = p["width"], p["depth"], p["height"], p["wall"], p["lid"]
    lip, lip_t, kh = p["lip"], p["lip_thickness"], p["knob_height"]
    groove = lt + 2 * GAP  # the groove's height between the wall top and the lip
    prims = list(open_box(w, d, h, t, open_side="top"))
    for s in (-1, 1):
        # a guide rail on the side wall's top, and the lip over the lid's edge, the full depth
        prims.append(Primitive("box", (d / 2, t / 2, groove / 2), (0, s * (w / 2 - t / 2), h + groove / 2)))
        prims.append(Primitive("box", (d / 2, (t + lip) / 2, lip_t / 2),
                               (0, s * (w / 2 - (t + lip) / 2), h + groove + lip_t / 2)))
    # the back board: it closes the grooves at -x (the lid's stop) and rises above the lid
    board = max(GAP + lt + p["back_board"], groove + lip_t)
    prims.append(Primitive("box", (t / 2, w / 2, board / 2), (-d / 2 + t / 2, 0, h + board / 2)))
    body = PartSpec(f"lid_box-{variant}-box", "lid_box", "base", {"variant": variant, **p}, tuple(prims),
                    WOOD, 0.3, (0.6, 0.46, 0.32))
    # the lid: GAP clear of the guide rails (y), the back board (-x), the wall tops (below) and the lips
    # (above); closed, its front edge is flush with the front wall
    ld, lw = d - t - GAP, w / 2 - t - GAP
    free = w / 2 - t - lip - GAP - KNOB[1]  # the knob's centre stays this far from the middle
    ky = p["knob_offset"] * free
    kx = ld / 2 - p["knob_inset"]
    knob = Primitive("box", (KNOB[0], KNOB[1], kh / 2), (kx, ky, lt + kh / 2))
    lid = PartSpec(f"lid_box-{variant}-lid", "lid_box", "operated", {"variant": variant},
                   (Primitive("box", (ld / 2, lw, lt / 2), (0, 0, lt / 2)), knob), WOOD, 0.3, (0.82, 0.68, 0.5))
    origin = (d / 2 - ld / 2, 0.0, h + GAP)
    travel = round(p["travel_fraction"] * ld, 4)
    asm = AssemblySpec(f"lid_box-{variant}", "lid_box", ("push", "pull"), body.id, lid.id, origin,
                       Coupling("rail", (1, 0, 0), (origin[0] + kx + KNOB[0], ky, origin[2] + lt + kh / 2), travel,
                                rail_strength(body)),
                       {"variant": variant})
    return [body, lid], [asm]
