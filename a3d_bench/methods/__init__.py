"""Support methods: one interface, a registry (`@register_method`), one file per method.

    method = make_method("heuristic", seed=0)
    decision = method.act(obs, context)      # -> Decision(action, scores)
"""
from __future__ import annotations

from .base import ContextEntry, Decision, SupportMethod, protocol_action  # noqa: F401
from .registry import list_methods, make_method, register_method  # noqa: F401

from . import a3d, dp3, face, heuristic, heuristic_adaptive, hybrid, llm, none, oracle, oracle_blind, random, side  # noqa: F401,E402  (register the built-in methods)
