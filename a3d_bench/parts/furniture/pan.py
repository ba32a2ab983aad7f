"""Pan (pick-up, test): a shallow round dish (a disc bottom and a low wall of convex sectors) with
one long straight handle bar sticking out radially on the -x side at rim height, ending in a
hang-hole loop: a rectangular frame whose end bar, across the handle's axis, is where a hand
pinches the handle (one finger in the hang hole, one beyond the tip). The tool grasps the +x rim.

Unseen against the training baskets: a handle to grasp instead of a wall (the end bar, pinched
along the handle's axis, i.e. along the radial from the dish), and a strongly asymmetric body:
most of the mass in the dish, the handle reaching far out on the side opposite the tool's grasp;
the dish is round, low and thin-walled (metal).
"""
from __future__ import annotations

from ..spec import PartSpec, Primitive
from . import Param, register_furniture
from ._shapes import lift_assembly, ring_segments

SCHEMA = {
    "radius": Param(0.13, 0.09, 0.17, draw=(0.1, 0.15)),                # dish outer radius
    "height": Param(0.065, 0.04, 0.09, draw=(0.05, 0.08)),              # dish (and handle top) height
    "wall": Param(0.005, 0.004, 0.01, draw=(0.004, 0.006)),
    "bottom": Param(0.004, 0.003, 0.01, draw=(0.003, 0.005)),
    "segments": Param(20, choices=(16, 20, 24)),                        # multiples of 4: a vertex at +-x
    "handle_length": Param(0.16, 0.12, 0.22, draw=(0.12, 0.2)),         # from the dish wall to the tip
    "handle_width": Param(0.02, 0.012, 0.028, draw=(0.015, 0.025)),     # bar width; the end bar's pinch
    "handle_thickness": Param(0.015, 0.01, 0.025, draw=(0.012, 0.018)),  # bar height (z), top at the rim
    "hole_length": Param(0.06, 0.05, 0.07, draw=(0.055, 0.065)),        # hang hole along the handle
    "hole_width": Param(0.04, 0.03, 0.05, draw=(0.036, 0.046)),         # hang hole across it
    "loop_bar": Param(0.01, 0.006, 0.014, draw=(0.008, 0.012)),         # the loop's side and inner bars
}
VARIANTS = []
DENSITY = 2600.0  # kg/m^3, cast aluminium


@register_furniture("pan", ("pickup",), SCHEMA, VARIANTS)
def generate(variant: str, p: dict):
    r, h, t, tb = p["radius"], p["height"], p["wall"], p["bottom"]
    L, bw, bz = p["handle_length"], p["handle_width"], p["handle_thickness"]
    hl, hwid, lb = p["hole_length"], p["hole_width"], p["loop_bar"]
    prims = (Primitive("cylinder", (r, tb / 2), (0, 0, tb / 2)),) + ring_segments(r - t, r, tb, h - tb,
                                                                                 int(p["segments"]))
    zc = h - bz / 2
    tip = -r - L                       # the handle's far end (x)
    half_loop = hwid / 2 + lb          # the loop frame's half width (y)
    x_end = tip + bw                   # inner face of the end bar = outer end of the hang hole
    x_yoke = x_end + hl                # inner end of the hang hole = outer face of the yoke bar
    x_root = -(r - t / 2)              # the neck starts inside the dish wall
    x_neck = x_yoke + lb               # the neck runs from the yoke to the wall
    prims += (
        Primitive("box", (bw / 2, half_loop, bz / 2), (tip + bw / 2, 0, zc)),                   # end bar
        Primitive("box", (hl / 2, lb / 2, bz / 2), (x_end + hl / 2, hwid / 2 + lb / 2, zc)),    # loop sides
        Primitive("box", (hl / 2, lb / 2, bz / 2), (x_end + hl / 2, -hwid / 2 - lb / 2, zc)),
        Primitive("box", (lb / 2, half_loop, bz / 2), (x_yoke + lb / 2, 0, zc)),                # yoke bar
        Primitive("box", ((x_root - x_neck) / 2, bw / 2, bz / 2), ((x_root + x_neck) / 2, 0, zc)),  # neck
    )
    part = PartSpec(f"pan-{variant}-body", "pan", "base", {"variant": variant, **p}, prims, DENSITY, 0.5,
                    (0.45, 0.47, 0.5))
    return [part], [lift_assembly("pan", variant, part)]
