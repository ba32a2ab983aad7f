"""Crate (pick-up, validation): an open rectangular wooden crate with slatted walls (horizontal
boards with gaps between them, nailed on the outside of four corner posts), a top rail along the
long (+-x) sides, a slatted floor, and a hand-hold bar across a cut-out at the top of each short
(+-y) end.

Unseen against the training baskets: the walls are not plates but boards with gaps between them,
so a grasp must land on the top rail, a slat or a hand-hold bar (the hand-hold bars are thicker
than the boards and have a hole under them); corner posts stand inside the corners; the body is
light for its size (wood, open walls).
"""
from __future__ import annotations

from ..spec import PartSpec, Primitive
from . import Param, register_furniture
from ._shapes import lift_assembly

SCHEMA = {
    "width": Param(0.36, 0.25, 0.5, draw=(0.28, 0.42)),            # along y (the hand-hold ends)
    "depth": Param(0.26, 0.18, 0.4, draw=(0.2, 0.3)),              # along x (the tool grasps +x)
    "height": Param(0.2, 0.1, 0.3, draw=(0.12, 0.24)),
    "board": Param(0.008, 0.005, 0.015, draw=(0.006, 0.01)),       # slat, rail and floor board thickness
    "slat_height": Param(0.045, 0.025, 0.08, draw=(0.03, 0.06)),
    "gap": Param(0.02, 0.008, 0.04, draw=(0.012, 0.03)),           # nominal gap between slats
    "rail": Param(0.028, 0.022, 0.04, draw=(0.022, 0.035)),        # top rail height (the tool's grasp)
    "post": Param(0.024, 0.015, 0.04, draw=(0.018, 0.03)),         # corner post side
    "grip": Param(0.02, 0.012, 0.03, draw=(0.015, 0.025)),         # hand-hold bar thickness (y)
    "grip_height": Param(0.025, 0.018, 0.035, draw=(0.02, 0.03)),
    "hole_width": Param(0.1, 0.06, 0.14, draw=(0.08, 0.11)),       # the cut-out under the bar (x)
    "hole_height": Param(0.035, 0.025, 0.05, draw=(0.03, 0.045)),
    "floor_gap": Param(0.012, 0.0, 0.03, draw=(0.006, 0.02)),      # gap between floor boards
}
VARIANTS = []
DENSITY = 480.0        # kg/m^3, pine / poplar
MIN_GAP = 0.006        # a slat gap narrower than this merges (one slat fewer)
FLOOR_BOARD = 0.07     # nominal floor board width (x)


def slat_layout(span: float, slat: float, gap: float) -> list[tuple[float, float]]:
    """(z0, height) of the boards filling [0, span] from the bottom up: slat, gap, ..., slat, gap,
    the gap stretched so the pattern ends exactly at `span`; one shortened board if none fits."""
    n = max(1, round(span / (slat + gap)))
    while n > 1 and span / n - slat < MIN_GAP:
        n -= 1
    s = min(slat, span / n)
    pitch = span / n
    return [(k * pitch, s) for k in range(n)]


@register_furniture("crate", ("pickup",), SCHEMA, VARIANTS)
def generate(variant: str, p: dict):
    w, d, h, t = p["width"], p["depth"], p["height"], p["board"]
    rh, pw, gt, gh = p["rail"], p["post"], p["grip"], p["grip_height"]
    hw, hh, sh, g = p["hole_width"], p["hole_height"], p["slat_height"], p["gap"]
    prims: list[Primitive] = []
    xs, ys = d / 2 - t / 2, w / 2 - t / 2          # board centre planes of the long / short walls
    inner_x = d / 2 - t                            # the short walls' boards run between the long walls
    # long (+-x) sides: slats over the full width under a top rail
    for z0, s in slat_layout(h - rh, sh, g):
        for sx in (-1, 1):
            prims.append(Primitive("box", (t / 2, w / 2, s / 2), (sx * xs, 0, z0 + s / 2)))
    for sx in (-1, 1):
        prims.append(Primitive("box", (t / 2, w / 2, rh / 2), (sx * xs, 0, h - rh / 2)))
    # short (+-y) ends: slats under the cut-out, two boards beside the hole, the hand-hold bar on top
    z_hole = h - gh - hh
    side = (2 * inner_x - hw) / 2                  # each board beside the hole (x)
    for sy in (-1, 1):
        for z0, s in slat_layout(z_hole, sh, g):
            prims.append(Primitive("box", (inner_x, t / 2, s / 2), (0, sy * ys, z0 + s / 2)))
        for sx in (-1, 1):
            prims.append(Primitive("box", (side / 2, t / 2, hh / 2),
                                   (sx * (hw / 2 + side / 2), sy * ys, z_hole + hh / 2)))
        prims.append(Primitive("box", (inner_x, gt / 2, gh / 2), (0, sy * (w / 2 - gt / 2), h - gh / 2)))
    # slatted floor: boards across the width between the end walls, spread over the depth
    span = 2 * inner_x
    fg = p["floor_gap"]
    n = max(2, round((span + fg) / (FLOOR_BOARD + fg)))
    bw = (span - (n - 1) * fg) / n
    for k in range(n):
        x = -inner_x + bw / 2 + k * (bw + fg)
        prims.append(Primitive("box", (bw / 2, w / 2 - t, t / 2), (x, 0, t / 2)))
    # corner posts inside the corners, standing on the floor, up to the top
    px, py = inner_x - pw / 2, w / 2 - t - pw / 2
    for sx in (-1, 1):
        for sy in (-1, 1):
            prims.append(Primitive("box", (pw / 2, pw / 2, (h - t) / 2), (sx * px, sy * py, t + (h - t) / 2)))
    part = PartSpec(f"crate-{variant}-body", "crate", "base", {"variant": variant, **p}, tuple(prims), DENSITY,
                    0.6, (0.78, 0.62, 0.4))
    return [part], [lift_assembly("crate", variant, part)]
