"""Peg block (pull, test): a stacked block (a plinth slab and a body block) with a blind square hole
in its front face and a peg seated in it; the tool pulls the peg out along the hole (+x).

Unseen against the training drawers: the base is a solid, heavy block with no open body, and the
operated part is a small peg held by a tight hole (the authors' code pulls a leg out of an
assembled desk; this is that extraction on a part the tool arm can reach from the side).
"""
from __future__ import annotations

from ..spec import AssemblySpec, Coupling, PartSpec, Primitive
from . import Param, register_furniture
from ._shapes import WOOD, rail_strength

SCHEMA = {
    "width": Param(0.22, 0.12, 0.4, draw=(0.16, 0.34)),
    "depth": Param(0.18, 0.1, 0.3, draw=(0.14, 0.22)),
    "height": Param(0.14, 0.08, 0.25, draw=(0.1, 0.16)),
    "slab": Param(0.03, 0.0, 0.06, draw=(0.0, 0.05)),       # plinth slab under the block (0: none)
    "hole": Param(0.02, 0.012, 0.03, draw=(0.015, 0.02)),     # half size of the square hole
    "hole_height": Param(0.5, 0.3, 0.7, draw=(0.45, 0.6)),  # hole centre as a fraction of the block height
    "hole_offset": Param(0.0, -0.3, 0.3, draw=(-0.25, 0.25)), # hole centre across the width, fraction of the width
    "insert": Param(0.08, 0.04, 0.15, draw=(0.06, 0.1)),    # hole depth (m)
    "peg_out": Param(0.06, 0.03, 0.1, draw=(0.05, 0.07)),    # peg length outside the hole (m)
}
VARIANTS = [
    {"name": "cube-centre", "width": 0.18, "depth": 0.18, "height": 0.16},
    {"name": "long-low", "width": 0.34, "depth": 0.14, "height": 0.1, "slab": 0.0, "hole": 0.015,
     "hole_height": 0.45, "insert": 0.06},
    {"name": "stacked-offset", "width": 0.26, "depth": 0.22, "height": 0.12, "slab": 0.05,
     "hole_offset": 0.25, "hole_height": 0.6, "insert": 0.1},
]
CLEAR = 0.003  # peg-to-hole clearance


@register_furniture("peg_block", ("pull",), SCHEMA, VARIANTS)
def generate(variant: str, p: dict):
    w, d, h, sl, a, ins = p["width"], p["depth"], p["height"], p["slab"], p["hole"], p["insert"]
    zc, yc = sl + p["hole_height"] * h, p["hole_offset"] * w
    x_back = d / 2 - ins  # the hole's floor
    top, bot = sl + h, sl
    prims = [
        Primitive("box", (d / 2, w / 2, (zc - a - bot) / 2), (0, 0, (bot + zc - a) / 2)),           # below the hole
        Primitive("box", (d / 2, w / 2, (top - zc - a) / 2), (0, 0, (top + zc + a) / 2)),           # above
        Primitive("box", (d / 2, (yc - a + w / 2) / 2, a), (0, (-w / 2 + yc - a) / 2, zc)),         # -y side
        Primitive("box", (d / 2, (w / 2 - yc - a) / 2, a), (0, (w / 2 + yc + a) / 2, zc)),          # +y side
        Primitive("box", ((x_back + d / 2) / 2, a, a), ((x_back - d / 2) / 2, yc, zc)),             # behind
    ]
    if sl > 0:
        prims.append(Primitive("box", (d / 2 + 0.015, w / 2 + 0.015, sl / 2), (0, 0, sl / 2)))
    block = PartSpec(f"peg_block-{variant}-block", "peg_block", "base", {"variant": variant, **p}, tuple(prims),
                     WOOD, 0.3, (0.62, 0.5, 0.38))
    b = a - CLEAR
    length = ins - CLEAR + p["peg_out"]
    peg = PartSpec(f"peg_block-{variant}-peg", "peg_block", "operated", {"variant": variant},
                   (Primitive("box", (length / 2, b, b), (length / 2, 0, 0)),
                    Primitive("box", (0.01, b + 0.008, b + 0.008), (length - 0.01, 0, 0))),  # a knob at the end
                   WOOD, 0.5, (0.9, 0.75, 0.4))
    origin = (x_back + CLEAR, yc, zc)
    travel = round(0.75 * ins, 4)
    asm = AssemblySpec(f"peg_block-{variant}", "peg_block", ("pull",), block.id, peg.id, origin,
                       Coupling("rail", (1, 0, 0), (origin[0] + length - 0.03, yc, zc), travel,
                                rail_strength(block)),
                       {"variant": variant})
    return [block, peg], [asm]
