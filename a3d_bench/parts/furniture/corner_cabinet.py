"""Corner cabinet (push and pull, test): a square carcass whose front corner is cut at 45 degrees,
with one drawer that runs out of the cut face diagonally, below a rail of the cut face.

Unseen against the training drawers and the validation types (a new mechanism): the drawer's rail
runs at 45 degrees to every face of the body, so the pull or push drags the base diagonally and
turns it about whatever holds it; no single face of the box is square to the operation, and the
face it comes out of is narrow. Every other type's rail is square to a face (x or y).
"""
from __future__ import annotations

import numpy as np

from ..spec import AssemblySpec, Coupling, PartSpec, Primitive
from . import Param, register_furniture
from ._shapes import WOOD, rail_strength

SCHEMA = {
    "size": Param(0.4, 0.3, 0.5, draw=(0.34, 0.46)),               # the square plan's side
    "height": Param(0.26, 0.18, 0.36, draw=(0.2, 0.32)),
    "wall": Param(0.012, 0.008, 0.018, draw=(0.01, 0.014)),
    "cut": Param(0.18, 0.12, 0.24, draw=(0.15, 0.2)),              # the cut corner's leg along each side
    "opening": Param(0.7, 0.5, 0.8, draw=(0.6, 0.75)),             # opening width / cut face width
    "rail": Param(0.055, 0.045, 0.08, draw=(0.05, 0.065)),         # the cut face above the opening
    "handle": Param("knob", choices=("knob", "bar")),
    "travel_fraction": Param(0.45, 0.3, 0.6, draw=(0.35, 0.55)),
}
VARIANTS: list[dict] = []  # catalog 2 draws its variants (parts/editions.py)
GAP = 0.004
BOX_WALL = 0.01
U = np.array([1.0, 1.0]) / np.sqrt(2)   # the rail axis (out of the cut face)
V = np.array([1.0, -1.0]) / np.sqrt(2)  # along the cut face


def quad(centre: np.ndarray, a: float, b: float) -> tuple[tuple[float, float], ...]:
    """A rectangle rotated to the (U, V) axes: centre (xy), half extents a along U and b along V (CCW)."""
    pts = [centre - a * U - b * V, centre + a * U - b * V, centre + a * U + b * V, centre - a * U + b * V]
    e1, e2 = pts[1] - pts[0], pts[2] - pts[1]
    if e1[0] * e2[1] - e1[1] * e2[0] < 0:
        pts = pts[::-1]
    return tuple((float(x), float(y)) for x, y in pts)


def plate(centre_uv: tuple[float, float], a: float, b: float, z0: float, z1: float,
          origin: np.ndarray = np.zeros(2)) -> Primitive:
    cu, cv = centre_uv
    return Primitive("prism", ((z1 - z0) / 2,), (0, 0, (z0 + z1) / 2), quad(origin + cu * U + cv * V, a, b))


@register_furniture("corner_cabinet", ("push", "pull"), SCHEMA, VARIANTS)
def generate(variant: str, p: dict):
    s, h, t, c, rail = p["size"], p["height"], p["wall"], p["cut"], p["rail"]
    half = s / 2
    plan = ((-half, -half), (half, -half), (half, half - c), (half - c, half), (-half, half))
    mid = np.array([half - c / 2, half - c / 2])          # the cut face's centre (outer surface)
    face = c * np.sqrt(2)                                   # the cut face's width
    ow = p["opening"] * face
    z_top = h - t - rail                                    # the opening's top
    prims = [Primitive("prism", (t / 2,), (0, 0, t / 2), plan),                  # bottom
             Primitive("prism", (t / 2,), (0, 0, h - t / 2), plan),              # top
             Primitive("box", (t / 2, half, (h - 2 * t) / 2), (-half + t / 2, 0, h / 2)),                 # back (-x)
             Primitive("box", ((s - t) / 2, t / 2, (h - 2 * t) / 2), (t / 2, -half + t / 2, h / 2)),       # -y side
             Primitive("box", (t / 2, (s - t - c) / 2, (h - 2 * t) / 2), (half - t / 2, (t - c) / 2, h / 2)),  # +x
             Primitive("box", ((s - t - c) / 2, t / 2, (h - 2 * t) / 2), ((t - c) / 2, half - t / 2, h / 2))]  # +y
    # the cut face: a rail above the opening and a jamb either side of it, t thick, inward of the face
    side = (face - ow) / 2
    prims.append(plate((-t / 2, 0.0), t / 2, face / 2, z_top, h - t, mid))
    for sgn in (-1, 1):
        prims.append(plate((-t / 2, sgn * (ow / 2 + side / 2)), t / 2, side / 2, t, z_top, mid))
    body = PartSpec(f"corner_cabinet-{variant}-body", "corner_cabinet", "base", {"variant": variant, **p},
                    tuple(prims), WOOD, 0.3, (0.58, 0.46, 0.34))
    # the drawer, in its own frame (origin on the cut face's centre line at the floor), flush when closed
    bw, bh = ow - 2 * GAP, z_top - t - 2 * GAP
    # as deep as the carcass allows: its back corners stay GAP + wall inside the -x and -y walls
    reach = float(U @ (mid - np.array([-half + t + GAP, -half + t + GAP])))  # face to the back corner, along U
    depth = round(min(reach - bw / 2 - 0.01, 0.9 * reach), 4)
    w2 = BOX_WALL / 2
    parts_ = [plate((-depth / 2, 0.0), depth / 2, bw / 2, 0, BOX_WALL),                       # floor
              plate((-depth / 2, -bw / 2 + w2), depth / 2, w2, BOX_WALL, bh),                 # sides
              plate((-depth / 2, bw / 2 - w2), depth / 2, w2, BOX_WALL, bh),
              plate((-depth + w2, 0.0), w2, bw / 2 - BOX_WALL, BOX_WALL, bh),                 # back
              plate((-w2 - 0.002, 0.0), w2, bw / 2 - BOX_WALL, BOX_WALL, bh)]                 # front
    hb = 0.02 if p["handle"] == "knob" else 0.05
    parts_.append(plate((0.011, 0.0), 0.013, hb, bh / 2 - 0.01, bh / 2 + 0.01))               # handle, 24 mm proud
    drawer = PartSpec(f"corner_cabinet-{variant}-drawer", "corner_cabinet", "operated",
                      {"variant": variant, "handle": p["handle"]}, tuple(parts_), WOOD, 0.3, (0.8, 0.66, 0.48))
    origin = (float(mid[0]), float(mid[1]), t + GAP)
    anchor = (float(mid[0] + 0.024 * U[0]), float(mid[1] + 0.024 * U[1]), origin[2] + bh / 2)
    travel = round(p["travel_fraction"] * depth, 4)
    asm = AssemblySpec(f"corner_cabinet-{variant}", "corner_cabinet", ("push", "pull"), body.id, drawer.id, origin,
                       Coupling("rail", (float(U[0]), float(U[1]), 0.0), anchor, travel, rail_strength(body)),
                       {"variant": variant, "handle": p["handle"]})
    return [body, drawer], [asm]
