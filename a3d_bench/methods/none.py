"""`none`: never supports. The sanity floor: every task must fail without support."""
from __future__ import annotations

from .base import Decision, SupportMethod
from .registry import register_method


@register_method("none")
class NoSupport(SupportMethod):
    role = "reference"
    name = "none"

    def __init__(self, seed: int = 0):
        pass

    def act(self, obs, context, env=None) -> Decision:
        return Decision(None)
