"""The method registry: names -> factories (as ManiSkill's register_env, LeRobot's policy factory)."""
from __future__ import annotations

import inspect
import math
import numbers
import types
import typing
from typing import Any, Callable

from .base import FIRST_REVISION, SupportMethod

_METHODS: dict[str, Callable[..., SupportMethod]] = {}


class UnknownMethod(KeyError):
    def __str__(self):
        return self.args[0]


class MethodArgumentError(ValueError):
    """A method argument that the method does not declare, or of the wrong type."""


def _accepts(kind, v) -> tuple[bool, str]:
    """Whether `v` fits the annotation `kind` (int, float, bool, str or X | None), and what fits."""
    args = typing.get_args(kind)
    if typing.get_origin(kind) in (typing.Union, types.UnionType):
        if v is None and type(None) in args:
            return True, ""
        inner = [a for a in args if a is not type(None)]
        ok, want = _accepts(inner[0], v) if len(inner) == 1 else (True, "")
        return ok, want + (" or null" if type(None) in args else "")
    if kind is bool:
        return isinstance(v, bool), "true or false"
    if kind is int:
        return isinstance(v, numbers.Integral) and not isinstance(v, bool), "a whole number"
    if kind is float:
        return (isinstance(v, numbers.Real) and not isinstance(v, bool) and math.isfinite(v)), "a finite number"
    if kind is str:
        return isinstance(v, str), "a string"
    return True, ""


def check_method_args(name: str, kwargs: dict) -> None:
    """Check `kwargs` against the arguments method `name` declares (its constructor's typed
    signature, and the class's `arg_ranges` = {argument: (low, high)}, inclusive, None = open):
    unknown names, wrong types and values out of range are errors naming the argument, the value
    and what is accepted, before anything runs."""
    if name not in _METHODS:
        raise UnknownMethod(f"unknown method {name!r}; valid: {', '.join(list_methods())}")
    factory = _METHODS[name]
    target = factory.__init__ if inspect.isclass(factory) else factory
    params = {k: p for k, p in inspect.signature(target).parameters.items()
              if k != "self" and p.kind in (p.POSITIONAL_OR_KEYWORD, p.KEYWORD_ONLY)}
    hints = typing.get_type_hints(target)
    for k, v in kwargs.items():
        if k not in params:
            accepted = ", ".join(f"{p}={params[p].default!r}" for p in params) or "none"
            raise MethodArgumentError(f"method {name!r} has no argument {k!r}; accepted (with defaults): {accepted}")
        ok, want = _accepts(hints.get(k, Any), v)
        if not ok:
            raise MethodArgumentError(f"method {name!r} argument {k!r} must be {want}, got {v!r}")
        lo, hi = getattr(factory, "arg_ranges", {}).get(k, (None, None))
        if v is not None and ((lo is not None and v < lo) or (hi is not None and v > hi)):
            bounds = f"[{'-inf' if lo is None else lo}, {'inf' if hi is None else hi}]"
            raise MethodArgumentError(f"method {name!r} argument {k!r} must be in {bounds}, got {v!r}")


def register_method(name: str):
    def wrap(factory):
        if name in _METHODS:
            raise ValueError(f"method {name!r} registered twice")
        _METHODS[name] = factory
        factory.method_name = name
        return factory

    return wrap


def list_methods() -> list[str]:
    return sorted(_METHODS)


def method_revision(name: str, task: str) -> int | None:
    """The revision `name` runs at on `task` now (SupportMethod.revisions), None for an unknown method."""
    factory = _METHODS.get(name)
    if factory is None:
        return None
    return factory.revision_on(task) if hasattr(factory, "revision_on") else FIRST_REVISION


def make_method(name: str, **kwargs: Any) -> SupportMethod:
    check_method_args(name, kwargs)
    return _METHODS[name](**kwargs)
