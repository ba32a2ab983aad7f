"""Cabinet (push and pull, test): a frame open at the front with a sliding door that runs sideways (y)."""
from __future__ import annotations

from ..spec import AssemblySpec, Coupling, PartSpec, Primitive
from . import Param, register_furniture
from ._shapes import WOOD, open_box, rail_strength

SCHEMA = {
    "width": Param(0.5, 0.3, 0.8, draw=(0.4, 0.65)),
    "depth": Param(0.28, 0.18, 0.45, draw=(0.24, 0.38)),
    "height": Param(0.3, 0.15, 0.5, draw=(0.22, 0.45)),
    "wall": Param(0.018, 0.01, 0.03, draw=(0.015, 0.022)),
    "door_fraction": Param(0.5, 0.35, 0.6, draw=(0.4, 0.5)),
    "handle_height": Param(0.5, 0.2, 0.8, draw=(0.3, 0.7)),
}
VARIANTS = [
    {"name": "low-wide", "width": 0.6, "height": 0.25},
    {"name": "cube", "width": 0.4, "depth": 0.36, "height": 0.4, "handle_height": 0.7},
    {"name": "tall-narrow-door", "width": 0.5, "height": 0.45, "door_fraction": 0.4, "handle_height": 0.3},
]


@register_furniture("cabinet", ("push", "pull"), SCHEMA, VARIANTS)
def generate(variant: str, p: dict):
    w, d, h, t = p["width"], p["depth"], p["height"], p["wall"]
    frame = PartSpec(f"cabinet-{variant}-frame", "cabinet", "base", {"variant": variant, **p},
                     open_box(w, d, h, t, open_side="front"), WOOD, 0.3, (0.4, 0.5, 0.45))
    dw, dh, dt = p["door_fraction"] * w, h - 0.01, 0.012
    panel = Primitive("box", (dt / 2, dw / 2, dh / 2), (0, 0, dh / 2))
    hz = p["handle_height"] * dh
    grip = Primitive("box", (0.012, 0.01, 0.04), (dt / 2 + 0.012, dw / 2 - 0.03, hz))
    door = PartSpec(f"cabinet-{variant}-door", "cabinet", "operated", {"variant": variant},
                    (panel, grip), WOOD, 0.3, (0.8, 0.8, 0.75))
    # closed: the door covers the -y half of the opening, 3 mm in front of the frame
    origin = (d / 2 + dt / 2 + 0.003, -w / 2 + dw / 2, 0.005)
    travel = round(w - dw - 0.02, 4)
    asm = AssemblySpec(f"cabinet-{variant}", "cabinet", ("push", "pull"), frame.id, door.id, origin,
                       Coupling("rail", (0, 1, 0), (origin[0] + dt / 2 + 0.024, origin[1] + dw / 2 - 0.03,
                                                    origin[2] + hz), travel, rail_strength(frame)),
                       {"variant": variant})
    return [frame, door], [asm]
