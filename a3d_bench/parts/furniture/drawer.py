"""Drawer (push and pull, train): a body open at the front (+x) with a face-frame rail, and a box on rails
whose handle position varies (centre, left, right, high, low)."""
from __future__ import annotations

from ..spec import AssemblySpec, Coupling, PartSpec, Primitive
from . import Param, register_furniture
from ._shapes import WOOD, open_box, rail_strength

SCHEMA = {
    "width": Param(0.36, 0.2, 0.6, draw=(0.24, 0.56)),
    "depth": Param(0.32, 0.2, 0.5, draw=(0.24, 0.45)),
    "height": Param(0.2, 0.1, 0.35, draw=(0.14, 0.3)),
    "wall": Param(0.015, 0.008, 0.03, draw=(0.01, 0.02)),
    "rail": Param(0.04, 0.02, 0.08, draw=(0.025, 0.05)),
    "handle": Param("centre", choices=("centre", "left", "right", "high", "low")),
    "travel_fraction": Param(0.45, 0.2, 0.7, draw=(0.25, 0.65)),
}
VARIANTS = [
    {"name": "std-centre"},
    {"name": "std-left", "handle": "left"},
    {"name": "wide-right", "width": 0.5, "depth": 0.34, "handle": "right"},
    {"name": "tall-high", "height": 0.28, "handle": "high", "rail": 0.05},
    {"name": "shallow-low", "depth": 0.24, "height": 0.15, "handle": "low", "travel_fraction": 0.55},
    {"name": "narrow-centre", "width": 0.24, "depth": 0.3, "height": 0.16},
    {"name": "narrow-high", "width": 0.26, "depth": 0.28, "height": 0.24, "handle": "high", "rail": 0.03},
    {"name": "deep-left", "width": 0.4, "depth": 0.45, "handle": "left", "travel_fraction": 0.35},
    {"name": "deep-right", "width": 0.32, "depth": 0.42, "height": 0.22, "handle": "right"},
    {"name": "wide-low", "width": 0.56, "depth": 0.3, "height": 0.22, "handle": "low"},
    {"name": "thick-centre", "width": 0.38, "wall": 0.025, "rail": 0.06, "height": 0.26},
    {"name": "thin-left", "width": 0.3, "wall": 0.01, "rail": 0.025, "height": 0.13, "handle": "left"},
    {"name": "square-high", "width": 0.34, "depth": 0.34, "height": 0.3, "handle": "high", "rail": 0.045},
    {"name": "long-travel", "depth": 0.36, "height": 0.18, "travel_fraction": 0.65},
    {"name": "short-right", "width": 0.44, "depth": 0.26, "handle": "right", "travel_fraction": 0.25},
    {"name": "low-wide-centre", "width": 0.5, "depth": 0.28, "height": 0.12, "rail": 0.03},
]


def handle_offset(kind: str, w: float, h: float) -> tuple[float, float]:
    return {"centre": (0.0, 0.0), "left": (-0.3 * w, 0.0), "right": (0.3 * w, 0.0),
            "high": (0.0, 0.25 * h), "low": (0.0, -0.25 * h)}[kind]


@register_furniture("drawer", ("push", "pull"), SCHEMA, VARIANTS)
def generate(variant: str, p: dict):
    w, d, h, t, rail = p["width"], p["depth"], p["height"], p["wall"], p["rail"]
    plates = open_box(w, d, h, t, open_side="front")
    frame = Primitive("box", (t / 2, w / 2 - t, rail / 2), (d / 2 - t / 2, 0, h - t - rail / 2))
    body = PartSpec(f"drawer-{variant}-body", "drawer", "base", {"variant": variant, **p}, plates + (frame,),
                    WOOD, 0.3, (0.7, 0.7, 0.66))
    # the box fits the opening below the face-frame rail with 4 mm clearance all round
    bw, bd, bh = w - 2 * t - 0.008, d - t - 0.004, h - 2 * t - rail - 0.008
    box_plates = open_box(bw, bd, bh, 0.01, open_side="top")
    hy, hz = handle_offset(p["handle"], bw, bh)
    knob = Primitive("box", (0.015, 0.04, 0.01), (bd / 2 + 0.015, hy, bh / 2 + hz))
    box = PartSpec(f"drawer-{variant}-box", "drawer", "operated", {"variant": variant, "handle": p["handle"]},
                   box_plates + (knob,), WOOD, 0.3, (0.85, 0.75, 0.55))
    origin = (t / 2 + 0.002 - 0.002, 0.0, t + 0.004)
    travel = round(p["travel_fraction"] * bd, 4)
    asm = AssemblySpec(f"drawer-{variant}", "drawer", ("push", "pull"), body.id, box.id, origin,
                       Coupling("rail", (1, 0, 0), (origin[0] + bd / 2 + 0.03, hy, origin[2] + bh / 2 + hz), travel,
                                rail_strength(body)),
                       {"variant": variant, "handle": p["handle"]})
    return [body, box], [asm]
