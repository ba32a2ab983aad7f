"""Lamp (screw, test): a heavy disc or square foot with a socket post (centred or offset); the bulb screws in."""
from __future__ import annotations

import numpy as np

from ..spec import AssemblySpec, Coupling, PartSpec, Primitive
from . import Param, register_furniture
from ._shapes import thread_torque

SCHEMA = {
    "foot": Param("disc", choices=("disc", "square")),
    "foot_size": Param(0.1, 0.06, 0.2, draw=(0.08, 0.14)),
    "foot_height": Param(0.02, 0.01, 0.04, draw=(0.015, 0.03)),
    "post_radius": Param(0.02, 0.01, 0.04, draw=(0.015, 0.025)),
    "post_height": Param(0.08, 0.03, 0.2, draw=(0.05, 0.12)),
    "post_offset": Param(0.0, 0.0, 0.12, draw=(0.0, 0.05)),
    "bulb_radius": Param(0.035, 0.02, 0.06, draw=(0.03, 0.045)),
}
VARIANTS = [
    {"name": "disc-centre", "foot": "disc", "foot_size": 0.1},
    {"name": "disc-offset", "foot": "disc", "foot_size": 0.13, "post_offset": 0.07, "post_height": 0.12},
    {"name": "square-short", "foot": "square", "foot_size": 0.09, "post_height": 0.05, "bulb_radius": 0.045},
]


@register_furniture("lamp", ("screw",), SCHEMA, VARIANTS)
def generate(variant: str, p: dict):
    s, fh, ph, off = p["foot_size"], p["foot_height"], p["post_height"], p["post_offset"]
    foot = (Primitive("cylinder", (s, fh / 2), (0, 0, fh / 2)) if p["foot"] == "disc"
            else Primitive("box", (s, s, fh / 2), (0, 0, fh / 2)))
    post = Primitive("cylinder", (p["post_radius"], ph / 2), (off, 0, fh + ph / 2))
    base = PartSpec(f"lamp-{variant}-base", "lamp", "base", {"variant": variant, **p}, (foot, post), 1500.0, 0.3,
                    (0.3, 0.3, 0.35))
    r = p["bulb_radius"]
    neck = Primitive("cylinder", (0.6 * p["post_radius"], 0.01), (0, 0, 0.01))
    glass = Primitive("sphere", (r,), (0, 0, 0.02 + r))
    bulb = PartSpec(f"lamp-{variant}-bulb", "lamp", "operated", {"variant": variant, "radius": r}, (neck, glass),
                    300.0, 0.5, (0.95, 0.92, 0.7))
    top = fh + ph
    asm = AssemblySpec(f"lamp-{variant}", "lamp", ("screw",), base.id, bulb.id, (off, 0, top + 0.002),
                       Coupling("screw", (0, 0, 1), (off, 0, top), 277.5, thread_torque(base, np.array([off, 0.0]))),
                       {"variant": variant})
    return [base, bulb], [asm]
