"""Typed, frozen descriptions of parts, their collision primitives and furniture assemblies.

A part is a rigid body made of primitive shapes (boxes, z-aligned cylinders, spheres and
convex polygon prisms): primitives are exact and cheap as collision geometry, and the
same list generates the visual mesh. An assembly is a base part, an operated part (none
for pick-up) and the coupling the task needs.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

ROLES = ("base", "operated")
PRIMITIVE_KINDS = ("box", "cylinder", "sphere", "prism")
COUPLING_KINDS = ("screw", "rail", "lift")
TASK_CATEGORIES = ("screw", "push", "pull", "pickup")


class CatalogError(ValueError):
    """Bad catalog input: names the bad value and the accepted ones."""


def _vec(name: str, v, n: int) -> tuple[float, ...]:
    arr = np.asarray(v, dtype=float).reshape(-1)
    if arr.shape != (n,) or not np.all(np.isfinite(arr)):
        raise CatalogError(f"{name} must be {n} finite numbers, got {v!r}")
    return tuple(float(x) for x in arr)


@dataclass(frozen=True)
class Primitive:
    """One collision/visual primitive in the part frame.

    box: size = half extents (x, y, z); cylinder: size = (radius, half_height), axis = local z;
    sphere: size = (radius,); prism: a convex polygon (CCW, xy) extruded by size = (half_height,).
    """

    kind: str
    size: tuple[float, ...]
    pos: tuple[float, float, float] = (0.0, 0.0, 0.0)
    polygon: tuple[tuple[float, float], ...] = ()

    def __post_init__(self):
        if self.kind not in PRIMITIVE_KINDS:
            raise CatalogError(f"unknown primitive kind {self.kind!r}; valid: {', '.join(PRIMITIVE_KINDS)}")
        want = {"box": 3, "cylinder": 2, "sphere": 1, "prism": 1}[self.kind]
        object.__setattr__(self, "size", _vec(f"{self.kind} size", self.size, want))
        object.__setattr__(self, "pos", _vec("primitive pos", self.pos, 3))
        if min(self.size) <= 0:
            raise CatalogError(f"{self.kind} size must be positive, got {self.size}")
        if self.kind == "prism":
            poly = np.asarray(self.polygon, dtype=float)
            if poly.ndim != 2 or poly.shape[1] != 2 or len(poly) < 3:
                raise CatalogError(f"prism polygon must be >= 3 (x, y) vertices, got {self.polygon!r}")
            object.__setattr__(self, "polygon", tuple((float(x), float(y)) for x, y in poly))

    def volume(self) -> float:
        s = self.size
        if self.kind == "box":
            return 8 * s[0] * s[1] * s[2]
        if self.kind == "cylinder":
            return np.pi * s[0] ** 2 * 2 * s[1]
        if self.kind == "sphere":
            return 4 / 3 * np.pi * s[0] ** 3
        x, y = np.asarray(self.polygon).T
        area = 0.5 * abs(np.dot(x, np.roll(y, -1)) - np.dot(y, np.roll(x, -1)))
        return area * 2 * s[0]

    def to_json(self) -> dict[str, Any]:
        d: dict[str, Any] = {"kind": self.kind, "size": list(self.size), "pos": list(self.pos)}
        if self.polygon:
            d["polygon"] = [list(p) for p in self.polygon]
        return d

    @classmethod
    def from_json(cls, d: dict[str, Any]) -> "Primitive":
        return cls(d["kind"], tuple(d["size"]), tuple(d["pos"]), tuple(tuple(p) for p in d.get("polygon", ())))


@dataclass(frozen=True)
class PartSpec:
    """A rigid part: identity, role, generator parameters, geometry and material."""

    id: str
    furniture_type: str
    role: str
    params: dict[str, Any]
    primitives: tuple[Primitive, ...]
    density: float  # kg / m^3
    friction: float
    color: tuple[float, float, float] = (0.7, 0.6, 0.5)

    def __post_init__(self):
        if self.role not in ROLES:
            raise CatalogError(f"part {self.id}: unknown role {self.role!r}; valid: {', '.join(ROLES)}")
        if not self.primitives:
            raise CatalogError(f"part {self.id}: no primitives")
        if not (self.density > 0 and self.friction >= 0):
            raise CatalogError(f"part {self.id}: density must be > 0 and friction >= 0")

    @property
    def mass(self) -> float:
        return self.density * sum(p.volume() for p in self.primitives)

    def bounds(self) -> np.ndarray:
        """(2, 3) axis-aligned bounds in the part frame."""
        lo, hi = [], []
        for p in self.primitives:
            c = np.asarray(p.pos)
            if p.kind == "box":
                h = np.asarray(p.size)
            elif p.kind == "cylinder":
                h = np.array([p.size[0], p.size[0], p.size[1]])
            elif p.kind == "sphere":
                h = np.full(3, p.size[0])
            else:
                poly = np.asarray(p.polygon)
                lo.append(np.r_[poly.min(0), -p.size[0]] + c)
                hi.append(np.r_[poly.max(0), p.size[0]] + c)
                continue
            lo.append(c - h)
            hi.append(c + h)
        return np.stack([np.min(lo, axis=0), np.max(hi, axis=0)])


@dataclass(frozen=True)
class Coupling:
    """How the operation acts on the assembly, in the base part frame.

    screw: the operated part twists about `axis` through `anchor` by `amount` degrees;
    rail: the operated part slides along `axis` by `amount` metres (positive = out);
    lift: the tool grasps the base at `anchor` (approach normal `axis`) and lifts `amount` m.
    `strength` is the coupling's friction: thread torque limit (N m) or rail force limit (N).
    """

    kind: str
    axis: tuple[float, float, float]
    anchor: tuple[float, float, float]
    amount: float
    strength: float = 0.0

    def __post_init__(self):
        if self.kind not in COUPLING_KINDS:
            raise CatalogError(f"unknown coupling kind {self.kind!r}; valid: {', '.join(COUPLING_KINDS)}")
        axis = np.asarray(_vec("coupling axis", self.axis, 3))
        if np.linalg.norm(axis) < 1e-9:
            raise CatalogError("coupling axis must be non-zero")
        object.__setattr__(self, "axis", tuple(float(x) for x in axis / np.linalg.norm(axis)))
        object.__setattr__(self, "anchor", _vec("coupling anchor", self.anchor, 3))
        if not self.amount > 0:
            raise CatalogError(f"coupling amount must be > 0, got {self.amount}")


@dataclass(frozen=True)
class AssemblySpec:
    """A furniture instance: base part, operated part (None for pick-up) and coupling."""

    id: str
    furniture_type: str
    tasks: tuple[str, ...]
    base_part: str
    operated_part: str | None
    operated_pos: tuple[float, float, float]  # operated part origin in the base frame (closed/seated)
    coupling: Coupling
    params: dict[str, Any] = field(default_factory=dict)

    def __post_init__(self):
        for t in self.tasks:
            if t not in TASK_CATEGORIES:
                raise CatalogError(f"assembly {self.id}: unknown task {t!r}; valid: {', '.join(TASK_CATEGORIES)}")
        object.__setattr__(self, "operated_pos", _vec("operated_pos", self.operated_pos, 3))

    def to_json(self) -> dict[str, Any]:
        c = self.coupling
        return {
            "id": self.id, "furniture_type": self.furniture_type, "tasks": list(self.tasks),
            "base_part": self.base_part, "operated_part": self.operated_part,
            "operated_pos": list(self.operated_pos),
            "coupling": {"kind": c.kind, "axis": list(c.axis), "anchor": list(c.anchor),
                         "amount": c.amount, "strength": c.strength},
            "params": self.params,
        }

    @classmethod
    def from_json(cls, d: dict[str, Any]) -> "AssemblySpec":
        c = d["coupling"]
        return cls(d["id"], d["furniture_type"], tuple(d["tasks"]), d["base_part"], d["operated_part"],
                   tuple(d["operated_pos"]),
                   Coupling(c["kind"], tuple(c["axis"]), tuple(c["anchor"]), c["amount"], c["strength"]),
                   d.get("params", {}))
