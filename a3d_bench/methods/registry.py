"""The method registry: names -> factories (as ManiSkill's register_env, LeRobot's policy factory)."""
from __future__ import annotations

from typing import Any, Callable

from .base import SupportMethod

_METHODS: dict[str, Callable[..., SupportMethod]] = {}


class UnknownMethod(KeyError):
    def __str__(self):
        return self.args[0]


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


def make_method(name: str, **kwargs: Any) -> SupportMethod:
    if name not in _METHODS:
        raise UnknownMethod(f"unknown method {name!r}; valid: {', '.join(list_methods())}")
    return _METHODS[name](**kwargs)
