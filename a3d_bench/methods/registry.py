"""The method registry: names -> factories (as ManiSkill's register_env, LeRobot's policy factory).

A name is a registered method (`@register_method("name")`), or a method from outside the package:
an import path `package.module:Class` or the name of an entry point in the `a3d_bench.methods`
group of an installed distribution (docs/your-method.md). Either is imported on first use and
registered under the name it was asked by, in every process that asks (evaluation and benchmark
workers, data generation, Ray actors), so a method living in its user's own repository reaches
every executor the same way; `method_source(name)` says where it came from (import path, the
distribution and its version) for the results.
"""
from __future__ import annotations

import importlib
import inspect
import math
import numbers
import re
import types
import typing
from importlib import metadata
from typing import Any, Callable

from .base import FIRST_REVISION, SupportMethod

_METHODS: dict[str, Callable[..., SupportMethod]] = {}
_PRIVILEGED: set[str] = set()  # methods registered as privileged: only they are handed the simulator itself


# the results table's rows, in order: the references, the baselines, A3D's ablations and A3D, the oracles
METHOD_ORDER = ["none", "random", "heuristic", "heuristic-adaptive", "dp3", "llm", "a3d-no-topk", "a3d-no-adapt", "a3d",
                "oracle-blind", "oracle"]
PAPER_ROWS = ["random", "heuristic", "dp3", "llm", "a3d-no-topk", "a3d-no-adapt", "a3d"]  # the paper's Table 1
ENTRY_POINT_GROUP = "a3d_bench.methods"
IMPORT_PATH = re.compile(r"[A-Za-z_][\w]*(\.[A-Za-z_][\w]*)*:[A-Za-z_][\w]*")
_SOURCES: dict[str, dict] = {}  # external method name -> where it was imported from
_LOCAL: set[str] = set()  # classes registered by name_of_class that no other process can import


class UnknownMethod(KeyError):
    def __str__(self):
        return self.args[0]


class MethodImportError(UnknownMethod):
    """A method from outside the package that could not be loaded (import failed, not a method class)."""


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
    factory = resolve(name)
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


def register_method(name: str, privileged: bool = False):
    """Register a method under `name`. `privileged=True` (the oracles, a reference, never a
    benchmark entry) hands it the simulator with its hidden state; any other method that declares
    `needs_env` gets a view that refuses the privileged API (methods/env_access.py)."""
    def wrap(factory):
        if name in _METHODS:
            raise ValueError(f"method {name!r} registered twice")
        _METHODS[name] = factory
        if privileged:
            _PRIVILEGED.add(name)
        factory.method_name = name
        return factory

    return wrap


def is_privileged(name: str) -> bool:
    """Whether `name` was registered as privileged (a class attribute cannot claim it)."""
    return name in _PRIVILEGED


def holds_privilege(method) -> bool:
    """Whether `method` is an instance of exactly a class registered as privileged: a subclass, or a
    class that names itself after an oracle (`method_name = "oracle"`), is not."""
    return any(type(method) is _METHODS.get(name) for name in _PRIVILEGED)


def list_methods() -> list[str]:
    """The registered names (built-in, and any external method loaded so far in this process)."""
    return sorted(_METHODS)


def entry_point_methods() -> list[str]:
    """Names that installed distributions offer in the `a3d_bench.methods` entry-point group."""
    return sorted({ep.name for ep in metadata.entry_points(group=ENTRY_POINT_GROUP)})


def resolve(name: str) -> Callable[..., SupportMethod]:
    """The factory of method `name`: registered, an entry point, or `module:Class`; raises
    UnknownMethod (listing the valid names) or MethodImportError (naming what failed)."""
    if name in _METHODS:
        return _METHODS[name]
    if ":" in name:
        factory, source = _import_path(name)
    else:
        eps = [ep for ep in metadata.entry_points(group=ENTRY_POINT_GROUP) if ep.name == name]
        if not eps:
            extra = entry_point_methods()
            raise UnknownMethod(f"unknown method {name!r}; valid: {', '.join(list_methods() + extra)}, or a method "
                                f"from your own package as module:Class (docs/your-method.md)")
        ep = eps[0]
        try:
            factory = ep.load()
        except Exception as e:  # noqa: BLE001 - whatever the user's import raises, name it
            raise MethodImportError(f"method {name!r}: entry point {ep.value!r} of group {ENTRY_POINT_GROUP!r} failed to "
                                    f"load: {type(e).__name__}: {e}") from None
        source = {"entry_point": name, "import_path": ep.value, **_distribution_of(ep.value.split(":")[0])}
    if not (inspect.isclass(factory) and issubclass(factory, SupportMethod)):
        raise MethodImportError(f"method {name!r}: {factory!r} is not a method class (a subclass of "
                                f"a3d_bench.methods.SupportMethod with an act(obs, context, env=None) -> Decision)")
    _METHODS[name] = factory  # never privileged: that is a registration inside the package
    if "method_name" not in vars(factory):  # a class registered by its own module keeps that name
        factory.method_name = name
    _SOURCES[name] = source
    return factory


def name_of_class(factory: type) -> str:
    """The name a method class is evaluated under when it is given as a class (a3d_bench.evaluate):
    the name it is registered by (a built-in, or a class resolved before); else its import path
    `module:Class` when importing that gives this very class back (recorded as `--method
    module:Class` records it); else (a class defined in a script, a notebook or an exec'd string)
    `module:Class` registered for this process only, its source saying it does not import: the
    processes that import a method by its name (benchmark's workers, Ray actors, the re-run of
    `submit --check`) cannot run it. Defining such a class again (a notebook cell re-run) replaces
    the earlier one under the same name."""
    if not (inspect.isclass(factory) and issubclass(factory, SupportMethod)):
        raise MethodImportError(f"{factory!r} is not a method class (a subclass of a3d_bench.methods.SupportMethod "
                                f"with an act(obs, context, env=None) -> Decision)")
    own = getattr(factory, "method_name", None)  # may be inherited: only this class's own registration counts
    if own and _METHODS.get(own) is factory:
        return own
    module_name, qualname = factory.__module__, factory.__qualname__
    path = f"{module_name}:{qualname}"
    if module_name != "__main__" and IMPORT_PATH.fullmatch(path):
        try:
            module = importlib.import_module(module_name)
        except Exception:  # noqa: BLE001 - a module that does not import again: the class is local
            module = None
        if module is not None and getattr(module, qualname, None) is factory:
            resolve(path)
            return path
    if path in _METHODS and path not in _LOCAL:
        raise MethodImportError(f"method class {path!r}: that name is taken by another method; rename the class")
    _METHODS[path] = factory
    _LOCAL.add(path)
    if "method_name" not in vars(factory):
        factory.method_name = path
    _SOURCES[path] = {"defined_in": module_name, "class": qualname, "importable": False}
    return path


def _import_path(name: str) -> tuple[Callable[..., SupportMethod], dict]:
    if not IMPORT_PATH.fullmatch(name):
        raise UnknownMethod(f"method {name!r} is neither a registered name nor an import path package.module:Class; "
                            f"valid names: {', '.join(list_methods())}")
    module_name, attr = name.split(":")
    try:
        module = importlib.import_module(module_name)
    except Exception as e:  # noqa: BLE001
        raise MethodImportError(f"method {name!r}: cannot import module {module_name!r} ({type(e).__name__}: {e}); "
                                f"install your package (pip install -e PATH) or put it on PYTHONPATH") from None
    if not hasattr(module, attr):
        raise MethodImportError(f"method {name!r}: module {module_name!r} ({getattr(module, '__file__', '?')}) has no "
                                f"attribute {attr!r}")
    return getattr(module, attr), {"import_path": name, **_distribution_of(module_name)}


def _distribution_of(module_name: str) -> dict:
    """{"package": distribution, "version": its version} of the distribution that provides the
    module's top-level package, or {} for a module on the path that no distribution installed."""
    top = module_name.split(".")[0]
    for dist in metadata.packages_distributions().get(top, []):
        try:
            return {"package": dist, "version": metadata.version(dist)}
        except metadata.PackageNotFoundError:
            continue
    return {}


def method_source(name: str) -> dict | None:
    """Where an external method came from ({"import_path", "package", "version"}), None for a built-in."""
    if name not in _METHODS:
        resolve(name)
    return _SOURCES.get(name)


def method_revision(name: str, task: str) -> int | None:
    """The revision `name` runs at on `task` now (SupportMethod.revision_on), None for an unknown method."""
    try:
        factory = resolve(name)
    except UnknownMethod:
        return None
    return factory.revision_on(task) if hasattr(factory, "revision_on") else FIRST_REVISION


def make_method(name: str, **kwargs: Any) -> SupportMethod:
    check_method_args(name, kwargs)
    try:
        method = _METHODS[name](**kwargs)
    except MethodArgumentError:
        raise
    except Exception as e:  # noqa: BLE001 - a constructor that raises: name the method and the error
        if name in _SOURCES:
            raise MethodImportError(f"method {name!r}: its constructor raised {type(e).__name__}: {e}") from e
        raise
    if not isinstance(method, SupportMethod):
        raise MethodImportError(f"method {name!r}: its factory returned {type(method).__name__}, not a SupportMethod")
    return method
