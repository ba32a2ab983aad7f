"""What a method is handed besides the observation: nothing, a blind view of the env, or the env.

The rule (docs/protocol.md, "Observation"): only methods *registered* as privileged
(`register_method(name, privileged=True)`: the oracles) may read the hidden state or simulate
what-ifs. A method that declares `needs_env` without that registration (the LLM baseline renders
its own camera views) gets `BlindEnv`, which forwards everything else and refuses the privileged
API with `PrivilegedAccess`; a method without `needs_env` gets None. The registry decides, not the
method's own attributes: the env goes to an instance of exactly the registered class, so a heuristic
cannot make itself an oracle by setting `needs_env`, by naming itself `oracle` or by subclassing one.
"""
from __future__ import annotations

from .registry import holds_privilege

# the simulator's privileged API: the hidden draw, the operation's true direction, and what-if
# simulation (snapshots let a method try an action and rewind)
PRIVILEGED_API = frozenset({"privileged", "hidden", "hidden_prior", "set_hidden", "operation_direction",
                            "snapshot", "restore", "run_attempt", "step", "reset"})


class PrivilegedAccess(PermissionError):
    """A method not registered as privileged reached for the simulator's hidden state."""


class BlindEnv:
    """The env as a non-privileged method may see it (attribute reads forwarded, PRIVILEGED_API refused)."""

    __slots__ = ("_BlindEnv__env", "_BlindEnv__method")

    def __init__(self, env, method_name: str):
        object.__setattr__(self, "_BlindEnv__env", env)
        object.__setattr__(self, "_BlindEnv__method", method_name)

    def __getattr__(self, name: str):
        if name in PRIVILEGED_API:
            raise PrivilegedAccess(f"method {self.__method!r} is not registered as privileged and may not use the "
                                   f"simulator's {name!r}; register it with register_method(..., privileged=True) "
                                   f"if it is a reference (oracle), never a benchmark entry")
        return getattr(self.__env, name)

    def __setattr__(self, name: str, value) -> None:
        raise PrivilegedAccess(f"method {self.__method!r} may not change the env ({name!r})")


def env_for(method, env):
    """What `method` (a SupportMethod) is handed as `env` by the protocol: the env itself (an
    instance of a class registered as privileged), BlindEnv (`needs_env`), or None."""
    if holds_privilege(method):
        return env
    if method.needs_env:
        return BlindEnv(env, getattr(method, "method_name", type(method).__name__))
    return None
