"""Furniture generators and their registry.

Each furniture type lives in its own module and registers a `FurnitureType` with
`@register_furniture`. A type declares its variant parameter table and a generator that
turns one variant's validated parameters into parts and assemblies.

Two ways to get a type's variants: the listed `variants` (catalog 1.1.0 is made of them) and
`draw_variants(seed, n)`, which draws n variants from the declared ranges (`Param.draw`, or the
accepted range, and the choices) with a seeded generator of its own per type, so that a type's draws
do not depend on which other types are built (catalog 2.0.0 and every `--variant-seed` build).
"""
from __future__ import annotations

from dataclasses import dataclass
import zlib
from typing import Any, Callable

import numpy as np

from ..spec import AssemblySpec, CatalogError, PartSpec

Generated = tuple[list[PartSpec], list[AssemblySpec]]


@dataclass(frozen=True)
class Param:
    """One generator parameter: a default and either a numeric range or a set of choices.

    `draw` narrows the range that `FurnitureType.draw_variants` draws from (the accepted range
    [lo, hi] stays what a listed variant may use); `step` is the grid a draw is rounded to (1 for
    counts; 1 mm by default)."""

    default: Any
    lo: float | None = None
    hi: float | None = None
    choices: tuple[Any, ...] | None = None
    draw: tuple[float, float] | None = None
    step: float = 0.001

    def __post_init__(self):
        if self.draw is not None:
            a, b = self.draw
            if not (a <= b) or (self.lo is not None and a < self.lo) or (self.hi is not None and b > self.hi):
                raise CatalogError(f"draw range {self.draw} must lie inside the accepted [{self.lo}, {self.hi}]")
        if self.choices is None and self.draw is None and (self.lo is None or self.hi is None):
            raise CatalogError("a numeric parameter needs an accepted range [lo, hi]")

    def sample(self, rng: np.random.Generator) -> Any:
        """One value drawn uniformly from the choices or the draw range, on the step grid."""
        if self.choices is not None:
            return self.choices[int(rng.integers(len(self.choices)))]
        a, b = self.draw if self.draw is not None else (self.lo, self.hi)
        v = round(round(float(rng.uniform(a, b)) / self.step) * self.step, 6)
        v = min(max(v, a), b)
        return int(v) if self.step >= 1 else v

    def check(self, where: str, name: str, value: Any) -> Any:
        if self.choices is not None:
            if value not in self.choices:
                raise CatalogError(f"{where}: {name}={value!r} is not one of {list(self.choices)}")
            return value
        try:
            v = float(value)
        except (TypeError, ValueError):
            raise CatalogError(f"{where}: {name}={value!r} must be a number in [{self.lo}, {self.hi}]") from None
        if (self.lo is not None and v < self.lo) or (self.hi is not None and v > self.hi):
            raise CatalogError(f"{where}: {name}={v} is outside the accepted range [{self.lo}, {self.hi}]")
        return v


@dataclass(frozen=True)
class FurnitureType:
    name: str
    tasks: tuple[str, ...]
    schema: dict[str, Param]
    variants: tuple[dict[str, Any], ...]
    generator: Callable[[str, dict[str, Any]], Generated]

    def validate(self, variant: str, params: dict[str, Any]) -> dict[str, Any]:
        where = f"{self.name} variant {variant!r}"
        unknown = sorted(set(params) - set(self.schema))
        if unknown:
            raise CatalogError(f"{where}: unknown parameter(s) {unknown}; valid: {sorted(self.schema)}")
        return {k: p.check(where, k, params.get(k, p.default)) for k, p in self.schema.items()}

    def generate(self, variant: str, params: dict[str, Any]) -> Generated:
        return self.generator(variant, self.validate(variant, params))

    def draw_variants(self, seed: int, n: int) -> tuple[dict[str, Any], ...]:
        """n variants named v00, v01, ... drawn from the declared ranges. The generator is seeded
        by (seed, crc32 of the type's name): the same seed always gives the same variants."""
        if n < 1:
            raise CatalogError(f"{self.name}: the number of drawn variants must be >= 1, got {n}")
        rng = np.random.default_rng([int(seed), zlib.crc32(self.name.encode())])
        return tuple({"name": f"v{i:02d}", **{k: p.sample(rng) for k, p in self.schema.items()}}
                     for i in range(n))

    def generate_all(self, variants: tuple[dict[str, Any], ...] | None = None) -> Generated:
        """Parts and assemblies of `variants` (default: the listed ones)."""
        parts: list[PartSpec] = []
        assemblies: list[AssemblySpec] = []
        for v in (self.variants if variants is None else variants):
            v = dict(v)
            name = v.pop("name")
            p, a = self.generate(name, v)
            parts += p
            assemblies += a
        return parts, assemblies


_REGISTRY: dict[str, FurnitureType] = {}


def register_furniture(name: str, tasks: tuple[str, ...], schema: dict[str, Param], variants: list[dict[str, Any]]):
    """Decorator registering a generator `fn(variant_name, params) -> (parts, assemblies)`."""

    def wrap(fn):
        if name in _REGISTRY:
            raise CatalogError(f"furniture type {name!r} registered twice")
        _REGISTRY[name] = FurnitureType(name, tasks, schema, tuple(variants), fn)
        return fn

    return wrap


def get_furniture_type(name: str) -> FurnitureType:
    _load_builtin()
    if name not in _REGISTRY:
        raise CatalogError(f"unknown furniture type {name!r}; valid: {', '.join(sorted(_REGISTRY))}")
    return _REGISTRY[name]


def furniture_types() -> list[str]:
    _load_builtin()
    return sorted(_REGISTRY)


BUILTIN = ("basket", "bench", "bookcase", "box", "bucket", "cabinet", "cask", "chair", "corner_cabinet", "crate",
           "cross_foot", "desk", "drawer", "dresser", "filing_cabinet", "frame", "lamp", "lid_box", "nightstand", "pan",
           "pantry_pullout", "peg_block", "planter", "round_table", "sideboard", "square_table", "stool", "tub",
           "wardrobe")


def _load_builtin() -> None:
    """Import every built-in type's module (importing registers it)."""
    import importlib

    for name in BUILTIN:
        importlib.import_module(f"{__name__}.{name}")
