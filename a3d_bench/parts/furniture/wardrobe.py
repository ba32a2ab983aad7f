"""Wardrobe (push and pull, test): a tall frame on a plinth with a bypass door pair: a fixed door
across the +y half of the opening and a sliding door that runs sideways (y) in a guide channel in
front of it, held by top and bottom guide lips.

Unseen against the training drawers: the operated part moves across the body, not out of it, the
base's front face is a large door panel, and the body is tall and shallow.
"""
from __future__ import annotations

from ..spec import AssemblySpec, Coupling, PartSpec, Primitive
from . import Param, register_furniture
from ._shapes import WOOD, open_box, rail_strength, shifted

SCHEMA = {
    "width": Param(0.6, 0.4, 0.8, draw=(0.5, 0.76)),
    "depth": Param(0.24, 0.16, 0.35, draw=(0.2, 0.3)),
    "height": Param(0.45, 0.3, 0.6, draw=(0.34, 0.55)),
    "wall": Param(0.016, 0.01, 0.025, draw=(0.012, 0.02)),
    "plinth": Param(0.03, 0.0, 0.08, draw=(0.0, 0.05), step=0.01),
    "handle_height": Param(0.5, 0.3, 0.7, draw=(0.4, 0.6)),  # fraction of the door height
}
VARIANTS = [
    {"name": "two-door", "width": 0.6, "height": 0.42},
    {"name": "tall", "width": 0.5, "depth": 0.22, "height": 0.55, "plinth": 0.05, "handle_height": 0.4},
    {"name": "wide-low", "width": 0.76, "depth": 0.28, "height": 0.34, "plinth": 0.0, "handle_height": 0.6},
]
GAP = 0.003      # clearance between the door, the frame and the guide lips
DOOR_T = 0.012   # door thickness
LIP = (0.004, 0.015)  # guide lip half thickness (x) and height (z)


@register_furniture("wardrobe", ("push", "pull"), SCHEMA, VARIANTS)
def generate(variant: str, p: dict):
    w, d, h, t, pl = p["width"], p["depth"], p["height"], p["wall"], p["plinth"]
    frame = shifted(open_box(w, d, h, t, open_side="front"), dz=pl)
    plinth = (Primitive("box", (d / 2 - 0.01, w / 2 - 0.01, pl / 2), (0, 0, pl / 2)),) if pl > 0 else ()
    fixed_door = Primitive("box", (DOOR_T / 2, w / 4 - t / 2, (h - 2 * t) / 2 - 0.002),
                           (d / 2 - DOOR_T / 2, w / 4, pl + h / 2))
    lip_x = d / 2 + GAP + DOOR_T + GAP + LIP[0]
    lips = tuple(Primitive("box", (LIP[0], w / 2, LIP[1] / 2), (lip_x, 0, z))
                 for z in (pl + LIP[1] / 2, pl + h - LIP[1] / 2))
    # the channel floor and roof tie the lips to the frame
    ties = tuple(Primitive("box", ((lip_x - d / 2) / 2, w / 2, 0.003), (d / 2 + (lip_x - d / 2) / 2, 0, z))
                 for z in (pl + 0.003, pl + h - 0.003))
    body = PartSpec(f"wardrobe-{variant}-frame", "wardrobe", "base", {"variant": variant, **p},
                    frame + plinth + (fixed_door,) + lips + ties, WOOD, 0.3, (0.5, 0.42, 0.36))
    dw, dh = w / 2, h - 0.024  # 6 mm clear of the channel floor and roof
    hz = p["handle_height"] * dh
    door = PartSpec(f"wardrobe-{variant}-door", "wardrobe", "operated", {"variant": variant},
                    (Primitive("box", (DOOR_T / 2, dw / 2 - 0.005, dh / 2), (0, 0, dh / 2)),
                     # a pull block near the door's leading edge, 12 mm proud of the panel
                     Primitive("box", (0.006, 0.012, 0.04), (DOOR_T / 2 + 0.006, dw / 2 - 0.04, hz))),
                    WOOD, 0.3, (0.85, 0.83, 0.78))
    # closed: the door covers the -y half of the opening, in the channel in front of the frame
    origin = (d / 2 + GAP + DOOR_T / 2, -w / 4, pl + 0.006 + 0.006)
    travel = round(w / 2 - 0.04, 4)
    asm = AssemblySpec(f"wardrobe-{variant}", "wardrobe", ("push", "pull"), body.id, door.id, origin,
                       Coupling("rail", (0, 1, 0), (origin[0] + DOOR_T / 2 + 0.006, origin[1] + dw / 2 - 0.04,
                                                    origin[2] + hz), travel, rail_strength(body)),
                       {"variant": variant})
    return [body, door], [asm]
