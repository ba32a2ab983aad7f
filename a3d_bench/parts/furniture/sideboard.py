"""Sideboard (push and pull, validation): a wide, low carcass on a recessed plinth with a row of 2-3 drawers
side by side between vertical dividers under a front rail, and (when the drawers do not take the
whole height) an open bay under the row behind a shelf. One assembly per drawer slot: that slot's
drawer runs on rails, the other slots are closed fronts with their knobs, fixed to the body.

Unseen against the training drawers: the operated drawer sits off
centre (left or right, or in the centre of three) across a body up to 0.8 m wide, so the rail
force acts far from the base's centre and the base turns (yaws) about its far end unless the
support holds it there; the drawers are narrow for the body, and the face is a row of fronts.
"""
from __future__ import annotations

from ..spec import AssemblySpec, Coupling, PartSpec, Primitive
from . import Param, register_furniture
from ._shapes import WOOD, open_box, rail_strength, shifted

SCHEMA = {
    "width": Param(0.7, 0.55, 0.85, draw=(0.6, 0.8)),
    "depth": Param(0.3, 0.22, 0.4, draw=(0.24, 0.34)),
    "height": Param(0.25, 0.2, 0.32, draw=(0.2, 0.3)),
    "wall": Param(0.012, 0.008, 0.018, draw=(0.01, 0.013)),
    "drawers": Param(3, choices=(2, 3)),
    "rail": Param(0.06, 0.02, 0.07, draw=(0.055, 0.07)),          # front rail under the top plate
    "drawer_fraction": Param(1.0, 0.4, 1.0, draw=(0.45, 1.0)),   # the drawer row's share of the inner height
    "plinth": Param(0.02, 0.0, 0.04, draw=(0.0, 0.03), step=0.01),
    "handle_height": Param(0.5, 0.3, 0.8, draw=(0.35, 0.75)),    # fraction of the drawer height
    "travel_fraction": Param(0.45, 0.25, 0.65, draw=(0.3, 0.6)),
}
VARIANTS = []
GAP = 0.004         # drawer-to-carcass clearance
BAY_MIN = 0.05      # the lowest open bay worth a shelf; below it the drawers take the whole height
BOX_WALL = 0.01
KNOB = (0.012, 0.025, 0.01)  # half sizes (x, y, z)
PLINTH_INSET = 0.03
POSITIONS = {2: ("left", "right"), 3: ("left", "centre", "right")}


@register_furniture("sideboard", ("push", "pull"), SCHEMA, VARIANTS)
def generate(variant: str, p: dict):
    w, d, H, t, n, pl = p["width"], p["depth"], p["height"], p["wall"], int(p["drawers"]), p["plinth"]
    h = H - pl
    rail = p["rail"]
    inner = h - 2 * t - rail                       # between the bottom plate and the front rail
    row = p["drawer_fraction"] * inner
    bay = inner - row - t
    if bay < BAY_MIN:
        row, bay = inner, 0.0
    z_row = pl + h - t - rail - row                # the drawer row's floor
    sw = (w - 2 * t - (n - 1) * t) / n             # slot width
    ys = [-w / 2 + t + sw / 2 + k * (sw + t) for k in range(n)]
    prims = list(shifted(open_box(w, d, h, t, open_side="front"), dz=pl))
    prims.append(Primitive("box", (t / 2, w / 2 - t, rail / 2), (d / 2 - t / 2, 0, pl + h - t - rail / 2)))
    # full-depth vertical dividers between the slots (in front of the back wall, up to the top plate)
    prims += [Primitive("box", (d / 2 - t / 2, t / 2, (row + rail) / 2),
                        (t / 2, y + sw / 2 + t / 2, z_row + (row + rail) / 2)) for y in ys[:-1]]
    if bay > 0:  # the shelf under the drawer row; the bay below it is open at the front
        prims.append(Primitive("box", (d / 2 - t / 2, w / 2 - t, t / 2), (t / 2, 0, z_row - t / 2)))
    if pl > 0:   # a recessed plinth frame
        px, py = d / 2 - PLINTH_INSET, w / 2 - PLINTH_INSET
        prims += [Primitive("box", (t / 2, py, pl / 2), (px - t / 2, 0, pl / 2)),
                  Primitive("box", (t / 2, py, pl / 2), (-d / 2 + t / 2, 0, pl / 2)),
                  Primitive("box", ((px + d / 2) / 2 - t, t / 2, pl / 2), ((px - d / 2) / 2, -py + t / 2, pl / 2)),
                  Primitive("box", ((px + d / 2) / 2 - t, t / 2, pl / 2), ((px - d / 2) / 2, py - t / 2, pl / 2))]
    # one drawer fits every slot: GAP clear of the dividers, the back, the floor and the top
    bw, bd, bh = sw - 2 * GAP, d - t - GAP - 0.002, row - 2 * GAP
    hz = min(max(p["handle_height"] * bh, KNOB[2]), bh - KNOB[2])  # the knob stays on the drawer front
    drawer = PartSpec(f"sideboard-{variant}-drawer", "sideboard", "operated", {"variant": variant},
                      open_box(bw, bd, bh, BOX_WALL, open_side="top")
                      + (Primitive("box", KNOB, (bd / 2 + KNOB[0], 0, hz)),),
                      WOOD, 0.3, (0.74, 0.56, 0.38))
    parts, assemblies = [drawer], []
    for k, y in enumerate(ys):
        fronts = tuple(q for j, yj in enumerate(ys) if j != k for q in (
            Primitive("box", (0.006, sw / 2 - 0.002, row / 2 - 0.002), (d / 2 - 0.006, yj, z_row + row / 2)),
            Primitive("box", KNOB, (d / 2 + KNOB[0], yj, z_row + GAP + hz))))
        body = PartSpec(f"sideboard-{variant}-s{k}-body", "sideboard", "base",
                        {"variant": variant, "slot": k, "position": POSITIONS[n][k], **p},
                        tuple(prims) + fronts, WOOD, 0.3, (0.42, 0.3, 0.22))
        origin = (d / 2 - 0.002 - bd / 2, y, z_row + GAP)
        travel = round(p["travel_fraction"] * bd, 4)
        assemblies.append(AssemblySpec(
            f"sideboard-{variant}-s{k}", "sideboard", ("push", "pull"), body.id, drawer.id, origin,
            Coupling("rail", (1, 0, 0), (origin[0] + bd / 2 + 2 * KNOB[0], y, origin[2] + hz), travel,
                     rail_strength(body)),
            {"variant": variant, "slot": k, "position": POSITIONS[n][k]}))
        parts.append(body)
    return parts, assemblies
