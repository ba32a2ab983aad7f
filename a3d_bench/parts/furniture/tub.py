"""Tub (pick-up, test): an oval tub, an elliptical wall (convex annular sectors between the outer
ellipse and its inward offset by the wall) on a flat elliptical bottom, with two grip ears (the
wall thickened outward over a short arc at the rim) on the +-y ends. The long axis lies along x
(the tool grasps the end of the long axis, the ears sit on the long sides) or along y (the tool
grasps the middle of a long side, the ears sit at the long ends).

Unseen against the training baskets: an oval body (curved walls whose curvature changes around the
rim, a long and a short axis either way round to the tool's grasp), and ears: short tabs at the rim
where the pinch takes the wall and the ear together.
"""
from __future__ import annotations

import numpy as np

from ..spec import PartSpec, Primitive
from . import Param, register_furniture
from ._shapes import lift_assembly

SCHEMA = {
    "long": Param(0.17, 0.12, 0.25, draw=(0.14, 0.21)),           # long outer semi-axis
    "short": Param(0.11, 0.08, 0.16, draw=(0.08, 0.13)),          # short outer semi-axis
    "long_axis": Param("x", choices=("x", "y")),
    "height": Param(0.12, 0.06, 0.25, draw=(0.08, 0.16)),
    "wall": Param(0.008, 0.005, 0.014, draw=(0.006, 0.009)),
    "segments": Param(32, choices=(24, 32)),                      # multiples of 4: vertices at +-x, +-y
    "ear": Param(0.016, 0.01, 0.025, draw=(0.012, 0.02)),         # how far an ear sticks out
    "ear_width": Param(0.05, 0.03, 0.08, draw=(0.04, 0.06)),      # arc length along the rim
    "ear_thickness": Param(0.014, 0.008, 0.025, draw=(0.01, 0.018)),  # height (z), top at the rim
}
VARIANTS = []
DENSITY = 950.0  # kg/m^3, polypropylene


def _ellipse(ax: float, by: float, th: np.ndarray, offset: float) -> np.ndarray:
    """(k, 2) points of the ellipse (ax, by) at parameters th, moved `offset` along the outward normal."""
    pts = np.stack([ax * np.cos(th), by * np.sin(th)], axis=1)
    nrm = np.stack([np.cos(th) / ax, np.sin(th) / by], axis=1)
    return pts + offset * nrm / np.linalg.norm(nrm, axis=1, keepdims=True)


def _sectors(inner: np.ndarray, outer: np.ndarray, z0: float, height: float, keep) -> tuple[Primitive, ...]:
    """A convex quad prism between consecutive inner and outer points (CCW), for each kept segment."""
    out = []
    for i in range(len(inner)):
        j = (i + 1) % len(inner)
        if keep(i):
            quad = tuple((float(x), float(y)) for x, y in (inner[i], outer[i], outer[j], inner[j]))
            out.append(Primitive("prism", (height / 2,), (0, 0, z0 + height / 2), quad))
    return tuple(out)


@register_furniture("tub", ("pickup",), SCHEMA, VARIANTS)
def generate(variant: str, p: dict):
    h, t, n = p["height"], p["wall"], int(p["segments"])
    ax, by = (p["long"], p["short"]) if p["long_axis"] == "x" else (p["short"], p["long"])
    e, ez = p["ear"], p["ear_thickness"]
    delta = p["ear_width"] / 2 / ax            # the ears' half arc as an ellipse parameter (at +-y)
    step = 2 * np.pi / n
    ears = [c + s * delta for c in (np.pi / 2, 3 * np.pi / 2) for s in (-1, 1)]
    th = [a for a in np.arange(n) * step if min(abs(a - b) for b in ears) > 0.25 * step]
    th = np.array(sorted(th + ears))
    outer = _ellipse(ax, by, th, 0.0)
    inner = _ellipse(ax, by, th, -t)
    mid = (th + np.roll(th, -1) + np.where(np.arange(len(th)) == len(th) - 1, 2 * np.pi, 0.0)) / 2
    in_ear = (np.abs(mid - np.pi / 2) < delta) | (np.abs(mid - 3 * np.pi / 2) < delta)
    prims = (Primitive("prism", (t / 2,), (0, 0, t / 2), tuple((float(x), float(y)) for x, y in outer)),)
    prims += _sectors(inner, outer, t, h - t, lambda i: True)
    prims += _sectors(outer, _ellipse(ax, by, th, e), h - ez, ez, lambda i: bool(in_ear[i]))
    part = PartSpec(f"tub-{variant}-body", "tub", "base", {"variant": variant, **p}, prims, DENSITY, 0.5,
                    (0.35, 0.6, 0.55))
    return [part], [lift_assembly("tub", variant, part)]
