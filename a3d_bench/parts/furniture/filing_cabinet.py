"""Filing cabinet (push and pull, validation): a tall, narrow, deep carcass on a recessed plinth with 3-4
stacked deep drawers between front rails (a deep one above the top drawer). One assembly per drawer
slot: that slot's drawer runs on rails, the other slots are closed fronts with their bar pulls,
fixed to the body.

Unseen against the training drawers: the drawers are deep (most of the
body's depth) and run out a long way (half to 70 % of their depth, up to ~0.33 m), the operated
slot can sit at the top of a body up to 0.6 m tall (a high handle and a long lever over a narrow
footprint), and the body is taller than it is wide.
"""
from __future__ import annotations

from ..spec import AssemblySpec, Coupling, PartSpec, Primitive
from . import Param, register_furniture
from ._shapes import WOOD, open_box, rail_strength, shifted

SCHEMA = {
    "width": Param(0.34, 0.25, 0.45, draw=(0.28, 0.38)),
    "depth": Param(0.42, 0.3, 0.55, draw=(0.36, 0.48)),
    "height": Param(0.5, 0.35, 0.65, draw=(0.4, 0.6)),
    "wall": Param(0.01, 0.008, 0.016, draw=(0.008, 0.012)),
    "drawers": Param(3, choices=(3, 4)),
    "plinth": Param(0.03, 0.0, 0.05, draw=(0.0, 0.04), step=0.01),
    "top_rail": Param(0.06, 0.02, 0.08, draw=(0.055, 0.07)),      # front rail above the top drawer
    "handle": Param("top", choices=("centre", "top")),   # the bar pull's height on each front
    "travel_fraction": Param(0.6, 0.4, 0.75, draw=(0.5, 0.7)),
}
VARIANTS = []
GAP = 0.004           # drawer-to-carcass clearance
RAIL_DEPTH = 0.04     # the front rails between the slots
BOX_WALL = 0.01
PULL = (0.012, 0.045, 0.008)  # bar pull half sizes (x, y, z)
PLINTH_INSET = 0.025  # the plinth sits back from the front and the sides


def slot_bounds(z0: float, h: float, t: float, n: int, top_rail: float) -> list[tuple[float, float]]:
    """(z bottom, height) of each of n drawer openings of a carcass from z0, h tall, under a top rail."""
    s = (h - 2 * t - top_rail - (n - 1) * t) / n
    return [(z0 + t + k * (s + t), s) for k in range(n)]


def pull_height(kind: str, height: float) -> float:
    return 0.5 * height if kind == "centre" else 0.75 * height


@register_furniture("filing_cabinet", ("push", "pull"), SCHEMA, VARIANTS)
def generate(variant: str, p: dict):
    w, d, H, t, n, pl = p["width"], p["depth"], p["height"], p["wall"], int(p["drawers"]), p["plinth"]
    h, tr = H - pl, p["top_rail"]
    slots = slot_bounds(pl, h, t, n, tr)
    rails = tuple(Primitive("box", (RAIL_DEPTH / 2, w / 2 - t, t / 2), (d / 2 - RAIL_DEPTH / 2, 0, z - t / 2))
                  for z, _ in slots[1:])
    rails += (Primitive("box", (RAIL_DEPTH / 2, w / 2 - t, tr / 2), (d / 2 - RAIL_DEPTH / 2, 0, pl + h - t - tr / 2)),)
    plinth = ()
    if pl > 0:  # a recessed frame of four boards under the carcass
        px, py = d / 2 - PLINTH_INSET, w / 2 - PLINTH_INSET
        plinth = (Primitive("box", (t / 2, py, pl / 2), (px - t / 2, 0, pl / 2)),
                  Primitive("box", (t / 2, py, pl / 2), (-d / 2 + t / 2, 0, pl / 2)),
                  Primitive("box", ((px + d / 2) / 2 - t, t / 2, pl / 2), ((px - d / 2) / 2, -py + t / 2, pl / 2)),
                  Primitive("box", ((px + d / 2) / 2 - t, t / 2, pl / 2), ((px - d / 2) / 2, py - t / 2, pl / 2)))
    body_prims = shifted(open_box(w, d, h, t, open_side="front"), dz=pl) + rails + plinth
    # every slot has the same height, so one deep drawer fits them all
    bw, bd, bh = w - 2 * t - 2 * GAP, d - t - GAP - 0.002, slots[0][1] - 2 * GAP
    hz = pull_height(p["handle"], bh)
    drawer = PartSpec(f"filing_cabinet-{variant}-drawer", "filing_cabinet", "operated",
                      {"variant": variant, "handle": p["handle"]},
                      open_box(bw, bd, bh, BOX_WALL, open_side="top")
                      + (Primitive("box", PULL, (bd / 2 + PULL[0], 0, hz)),),
                      WOOD, 0.3, (0.72, 0.74, 0.76))
    parts, assemblies = [drawer], []
    for k, (z, _) in enumerate(slots):
        fronts = tuple(q for j, (zj, sj) in enumerate(slots) if j != k for q in (
            Primitive("box", (0.006, w / 2 - t - 0.002, sj / 2 - 0.002), (d / 2 - 0.006, 0, zj + sj / 2)),
            Primitive("box", PULL, (d / 2 + PULL[0], 0, zj + GAP + pull_height(p["handle"], sj - 2 * GAP)))))
        body = PartSpec(f"filing_cabinet-{variant}-s{k}-body", "filing_cabinet", "base",
                        {"variant": variant, "slot": k, **p}, body_prims + fronts, WOOD, 0.3, (0.45, 0.48, 0.5))
        origin = (d / 2 - 0.002 - bd / 2, 0.0, z + GAP)
        travel = round(p["travel_fraction"] * bd, 4)
        assemblies.append(AssemblySpec(
            f"filing_cabinet-{variant}-s{k}", "filing_cabinet", ("push", "pull"), body.id, drawer.id, origin,
            Coupling("rail", (1, 0, 0), (origin[0] + bd / 2 + 2 * PULL[0], 0.0, origin[2] + hz), travel,
                     rail_strength(body)),
            {"variant": variant, "slot": k, "handle": p["handle"]}))
        parts.append(body)
    return parts, assemblies
