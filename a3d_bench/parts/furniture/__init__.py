"""Furniture generators and their registry.

Each furniture type lives in its own module and registers a `FurnitureType` with
`@register_furniture`. A type declares its variant parameter table and a generator that
turns one variant's validated parameters into parts and assemblies.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Callable

from ..spec import AssemblySpec, CatalogError, PartSpec

Generated = tuple[list[PartSpec], list[AssemblySpec]]


@dataclass(frozen=True)
class Param:
    """One generator parameter: a default and either a numeric range or a set of choices."""

    default: Any
    lo: float | None = None
    hi: float | None = None
    choices: tuple[Any, ...] | None = None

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

    def generate_all(self) -> Generated:
        parts: list[PartSpec] = []
        assemblies: list[AssemblySpec] = []
        for v in self.variants:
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


def _load_builtin() -> None:
    from . import (basket, box, bucket, cabinet, cask, chair, desk, drawer, dresser, lamp,  # noqa: F401
                   peg_block, round_table, square_table, stool, wardrobe)
