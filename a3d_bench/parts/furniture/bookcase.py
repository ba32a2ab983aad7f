"""Bookcase (push and pull, test): an open-fronted bookcase (no doors) with fixed shelves, a face
rail under the top and a kick board, and one pull-out shelf (a board with a raised front lip, the
handle) on runners at one of two heights; one assembly per pull-out height.

Unseen against the training drawers and the validation types: the body is open at the front, so the
only faces square to the pull are narrow (the rails, the kick board, the shelves' and sides' front
edges), and the pulled part is a thin board, not a box: there is no drawer front to see.
"""
from __future__ import annotations

from ..spec import AssemblySpec, Coupling, PartSpec, Primitive
from . import Param, register_furniture
from ._shapes import WOOD, open_box, rail_strength

SCHEMA = {
    "width": Param(0.4, 0.28, 0.6, draw=(0.32, 0.5)),
    "depth": Param(0.26, 0.18, 0.36, draw=(0.2, 0.3)),
    "height": Param(0.45, 0.3, 0.6, draw=(0.36, 0.54)),
    "wall": Param(0.015, 0.01, 0.02, draw=(0.012, 0.018)),
    "top_rail": Param(0.06, 0.045, 0.08, draw=(0.05, 0.07)),
    "kick": Param(0.05, 0.03, 0.07, draw=(0.04, 0.06)),
    "board": Param(0.016, 0.012, 0.02, draw=(0.014, 0.018)),
    "lip": Param(0.03, 0.02, 0.04, draw=(0.022, 0.035)),          # the pull-out's front lip height
    "travel_fraction": Param(0.5, 0.3, 0.65, draw=(0.35, 0.6)),
}
VARIANTS: list[dict] = []  # catalog 2 draws its variants (parts/editions.py)
GAP = 0.004


def levels(h: float, t: float, rail: float, kick: float) -> tuple[float, float, float]:
    """The open height's bottom, the fixed middle shelf's top, and the open height's top."""
    z0, z1 = kick + t, h - t - rail
    return z0, (z0 + z1) / 2 + t / 2, z1


@register_furniture("bookcase", ("push", "pull"), SCHEMA, VARIANTS)
def generate(variant: str, p: dict):
    w, d, h, t, rail, kick = p["width"], p["depth"], p["height"], p["wall"], p["top_rail"], p["kick"]
    z0, zm, z1 = levels(h, t, rail, kick)
    shell = open_box(w, d, h, t, open_side="front") + (
        Primitive("box", (t / 2, w / 2 - t, rail / 2), (d / 2 - t / 2, 0, h - t - rail / 2)),   # face rail
        Primitive("box", (t / 2, w / 2 - t, kick / 2), (d / 2 - t / 2, 0, t + kick / 2 - t / 2)),  # kick board
        Primitive("box", (d / 2 - t / 2, w / 2 - t, t / 2), (-t / 2, 0, kick + t / 2)),           # bottom shelf
        Primitive("box", ((d - t) / 2 - t / 2, w / 2 - t, t / 2), (0, 0, zm - t / 2)))            # middle shelf
    bt, lip = p["board"], p["lip"]
    bw, bd = w - 2 * t - 2 * GAP, d - 2 * t - GAP - 0.004
    board = PartSpec(f"bookcase-{variant}-shelf", "bookcase", "operated", {"variant": variant},
                     (Primitive("box", (bd / 2, bw / 2, bt / 2), (0, 0, bt / 2)),
                      Primitive("box", (0.006, bw / 2, lip / 2), (bd / 2 + 0.006, 0, lip / 2))),   # the front lip
                     WOOD, 0.3, (0.86, 0.74, 0.56))
    parts, assemblies = [board], []
    # the pull-out in the lower or the upper compartment, on runners 35 % up the compartment
    for k, (lo, hi) in enumerate(((z0, zm - t), (zm, z1))):
        zr = lo + 0.35 * (hi - lo)
        runners = tuple(Primitive("box", (bd / 2, 0.006, 0.004), (-t / 2, sy * (w / 2 - t - 0.006), zr - 0.004))
                        for sy in (-1, 1))
        body = PartSpec(f"bookcase-{variant}-s{k}-case", "bookcase", "base", {"variant": variant, "slot": k, **p},
                        shell + runners, WOOD, 0.3, (0.48, 0.36, 0.26))
        origin = (d / 2 - 0.004 - 0.012 - bd / 2, 0.0, zr + GAP / 2)
        travel = round(p["travel_fraction"] * bd, 4)
        anchor = (origin[0] + bd / 2 + 0.012, 0.0, origin[2] + lip / 2)
        assemblies.append(AssemblySpec(f"bookcase-{variant}-s{k}", "bookcase", ("push", "pull"), body.id, board.id,
                                       origin, Coupling("rail", (1, 0, 0), anchor, travel, rail_strength(body)),
                                       {"variant": variant, "slot": k}))
        parts.append(body)
    return parts, assemblies
