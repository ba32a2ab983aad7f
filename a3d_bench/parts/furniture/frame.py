"""Frame (screw, test): an open rectangular frame (a bed or table apron) lying upside down: four rails
joined by corner blocks, with a leg hole in each corner block.

Unseen against the training desks and the validation tables: there is no top surface, only rails a
few centimetres wide around an empty middle, so a support must land on a rail or a block (a point
in the middle of the outline is empty space), and the base rests on its four corner blocks.
"""
from __future__ import annotations

import numpy as np

from ..spec import PartSpec, Primitive
from . import Param, register_furniture
from ._shapes import WOOD, leg_part, screw_assemblies

SCHEMA = {
    "width": Param(0.55, 0.35, 0.8, draw=(0.45, 0.7)),
    "depth": Param(0.4, 0.25, 0.6, draw=(0.3, 0.48)),
    "rail_width": Param(0.05, 0.03, 0.08, draw=(0.035, 0.065)),
    "rail_height": Param(0.03, 0.015, 0.05, draw=(0.02, 0.04)),
    "block": Param(0.08, 0.05, 0.12, draw=(0.07, 0.1)),
    "block_extra": Param(0.015, 0.005, 0.03, draw=(0.008, 0.02)),  # corner blocks stand this much above the rails
    "leg_profile": Param("round", choices=("round", "square")),
    "leg_radius": Param(0.02, 0.012, 0.03, draw=(0.016, 0.024)),
    "leg_length": Param(0.3, 0.15, 0.4, draw=(0.22, 0.34)),
}
VARIANTS: list[dict] = []  # catalog 2 draws its variants (parts/editions.py)


@register_furniture("frame", ("screw",), SCHEMA, VARIANTS)
def generate(variant: str, p: dict):
    w, d, rw, rh, b = p["width"], p["depth"], p["rail_width"], p["rail_height"], p["block"]
    bh = rh + p["block_extra"]
    # rails between the blocks (the blocks sit in the corners, flush with the outline)
    rails = (
        Primitive("box", (w / 2 - b, rw / 2, rh / 2), (0, -d / 2 + rw / 2, rh / 2)),
        Primitive("box", (w / 2 - b, rw / 2, rh / 2), (0, d / 2 - rw / 2, rh / 2)),
        Primitive("box", (rw / 2, d / 2 - b, rh / 2), (-w / 2 + rw / 2, 0, rh / 2)),
        Primitive("box", (rw / 2, d / 2 - b, rh / 2), (w / 2 - rw / 2, 0, rh / 2)),
    )
    centres = np.array([[sx * (w / 2 - b / 2), sy * (d / 2 - b / 2)] for sx in (-1, 1) for sy in (-1, 1)])
    blocks = tuple(Primitive("box", (b / 2, b / 2, bh / 2), (float(x), float(y), bh / 2)) for x, y in centres)
    base = PartSpec(f"frame-{variant}-frame", "frame", "base", {"variant": variant, **p}, rails + blocks, WOOD, 0.3,
                    (0.5, 0.38, 0.28))
    leg = leg_part(f"frame-{variant}-leg", "frame", variant, p["leg_profile"], p["leg_radius"], p["leg_length"])
    return [base, leg], screw_assemblies("frame", variant, base, centres, [leg], bh, 370.0)
