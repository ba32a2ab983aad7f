"""Shared geometry for the generators: outline polygons, hole layouts, screw assemblies."""
from __future__ import annotations

import numpy as np

from ..spec import AssemblySpec, Coupling, PartSpec, Primitive

WOOD = 600.0  # kg/m^3
G = 9.81


def outline(shape: str, width: float, depth: float, n_sides: int = 6) -> np.ndarray:
    """CCW polygon (k, 2) centred on the origin for a named top shape."""
    w, d = width / 2, depth / 2
    if shape == "rectangle":
        return np.array([[-w, -d], [w, -d], [w, d], [-w, d]])
    if shape == "trapezoid":
        return np.array([[-w, -d], [w, -d], [0.55 * w, d], [-0.55 * w, d]])
    if shape == "triangle":
        return np.array([[-w, -d], [w, -d], [0.0, d]])
    if shape == "polygon":
        a = np.linspace(0, 2 * np.pi, n_sides, endpoint=False) + np.pi / n_sides
        return np.stack([w * np.cos(a), d * np.sin(a)], axis=1)
    raise ValueError(shape)


def inset_vertices(poly: np.ndarray, inset: float) -> np.ndarray:
    """Each vertex moved `inset` metres toward the centroid (hole positions near corners)."""
    c = poly.mean(axis=0)
    v = c - poly
    return poly + v * (inset / np.linalg.norm(v, axis=1, keepdims=True))


def circle_points(radius: float, n: int, phase: float = 0.0) -> np.ndarray:
    a = np.linspace(0, 2 * np.pi, n, endpoint=False) + phase
    return np.stack([radius * np.cos(a), radius * np.sin(a)], axis=1)


def leg_part(part_id: str, ftype: str, variant: str, profile: str, radius: float, length: float,
             color=(0.45, 0.3, 0.2)) -> PartSpec:
    if profile == "round":
        prim = Primitive("cylinder", (radius, length / 2), (0, 0, length / 2))
    else:
        prim = Primitive("box", (radius, radius, length / 2), (0, 0, length / 2))
    return PartSpec(part_id, ftype, "operated", {"variant": variant, "profile": profile, "radius": radius,
                                                  "length": length}, (prim,), WOOD, 1.0, color)


def thread_torque(base: PartSpec, hole_xy: np.ndarray, table_friction: float = 0.3) -> float:
    """Thread friction (N m) scaled to the base: 3x the table friction torque about the hole,
    so an unsupported base always spins and every furniture type is about equally hard."""
    lo, hi = base.bounds()
    r_char = 0.5 * np.linalg.norm((hi - lo)[:2]) * 0.5 + np.linalg.norm(hole_xy - (lo + hi)[:2] / 2) * 0.5
    return float(round(3.0 * table_friction * base.mass * G * r_char, 3))


def screw_assemblies(ftype: str, variant: str, base: PartSpec, holes: np.ndarray, legs: list[PartSpec],
                     seat_z: float, angle: float) -> list[AssemblySpec]:
    """One assembly per hole; legs cycle over the holes so every leg part is used."""
    out = []
    for i, (x, y) in enumerate(holes):
        leg = legs[i % len(legs)]
        out.append(AssemblySpec(
            f"{base.id}-h{i}", ftype, ("screw",), base.id, leg.id, (float(x), float(y), seat_z + 0.002),
            Coupling("screw", (0, 0, 1), (float(x), float(y), seat_z), angle,
                     thread_torque(base, np.array([x, y]))),
            {"variant": variant, "hole": i},
        ))
    return out


def ring_segments(r_in: float, r_out: float, z0: float, height: float, n: int = 16) -> tuple[Primitive, ...]:
    """A cylindrical wall as n convex annular-sector prisms (exact enough, all convex)."""
    a = np.linspace(0, 2 * np.pi, n + 1)
    out = []
    for a0, a1 in zip(a[:-1], a[1:]):
        quad = [(r_in * np.cos(a0), r_in * np.sin(a0)), (r_out * np.cos(a0), r_out * np.sin(a0)),
                (r_out * np.cos(a1), r_out * np.sin(a1)), (r_in * np.cos(a1), r_in * np.sin(a1))]
        out.append(Primitive("prism", (height / 2,), (0, 0, z0 + height / 2), tuple(quad)))
    return tuple(out)


def open_box(w: float, d: float, h: float, wall: float, open_side: str = "top") -> tuple[Primitive, ...]:
    """Five plates of a box (x = depth d, y = width w) with one open side: 'top' or 'front' (+x)."""
    t = wall
    plates = [
        Primitive("box", (d / 2, w / 2, t / 2), (0, 0, t / 2)),                       # bottom
        Primitive("box", (d / 2, t / 2, h / 2 - t / 2), (0, -w / 2 + t / 2, h / 2 + t / 2)),  # left
        Primitive("box", (d / 2, t / 2, h / 2 - t / 2), (0, w / 2 - t / 2, h / 2 + t / 2)),   # right
    ]
    inner_w = w / 2 - t
    if open_side == "top":
        plates += [Primitive("box", (t / 2, inner_w, h / 2 - t / 2), (-d / 2 + t / 2, 0, h / 2 + t / 2)),
                   Primitive("box", (t / 2, inner_w, h / 2 - t / 2), (d / 2 - t / 2, 0, h / 2 + t / 2))]
    else:
        plates += [Primitive("box", (t / 2, inner_w, h / 2 - t), (-d / 2 + t / 2, 0, h / 2)),
                   Primitive("box", (d / 2, w / 2, t / 2), (0, 0, h - t / 2))]     # top plate
    return tuple(plates)


def shifted(prims: tuple[Primitive, ...], dx: float = 0.0, dy: float = 0.0, dz: float = 0.0) -> tuple[Primitive, ...]:
    """The same primitives translated by (dx, dy, dz) in the part frame."""
    return tuple(Primitive(p.kind, p.size, (p.pos[0] + dx, p.pos[1] + dy, p.pos[2] + dz), p.polygon) for p in prims)


def rail_strength(base: PartSpec, table_friction: float = 0.3) -> float:
    """Rail friction (N): 3x the base's table friction force, so an unsupported base always slides."""
    return round(3.0 * table_friction * base.mass * G, 3)


def lift_assembly(ftype: str, variant: str, base: PartSpec, lift: float = 0.12) -> AssemblySpec:
    """Pick-up: the tool grasps the +x side at the top of the object and lifts by `lift` metres."""
    lo, hi = base.bounds()
    anchor = (float(hi[0]), 0.0, float(hi[2] - 0.02))
    return AssemblySpec(f"{base.id.rsplit('-', 1)[0]}", ftype, ("pickup",), base.id, None, (0, 0, 0),
                        Coupling("lift", (1, 0, 0), anchor, lift, 0.0), {"variant": variant})
