"""The Ray backend: the episodes of a generation or an evaluation run on Ray actors, on one
machine or a cluster; the driver writes what comes back with the local backend's writers.

The unit of work is one episode, named by its index (and round), from which its seed follows,
so where and in which order units run changes nothing in the result. Each actor builds its env
(and method) once and runs many units. Actors are created with unlimited restarts and task
retries: a worker process that dies (killed, OOM, a lost node) is restarted by Ray and its
units are run again, with the same seeds, so the result is identical. The driver writes every
result as it arrives (episode files; dataset chunks, encoded by the actor: crash-safe), so a
killed driver is resumed by the same command, on either backend.

Every actor checks, before it runs anything, that its a3d-bench version, benchmark version and
the task's catalog digest are the driver's; a node with another install is refused with both
named (docs/scale-out.md).
"""
from __future__ import annotations

import json
import os
import re
import socket
from contextlib import contextmanager
from dataclasses import dataclass
from typing import Iterable, Iterator

BACKENDS = ("local", "ray")
EXTRA_HINT = "pip install 'a3d-bench[ray]' (from a checkout: pip install -e '.[ray]'; `make test` installs it)"


class BackendError(RuntimeError):
    """The Ray backend cannot run as asked (extra missing, cluster unreachable, mismatched worker)."""


@dataclass(frozen=True)
class RayOptions:
    address: str | None = None    # an existing cluster ("auto", "ray://host:10001", "host:6379"); None: start one here
    workers: int = 2              # actors (each one env)
    cpus_per_worker: float = 1.0  # Ray CPUs each actor reserves
    torch_threads: int = 1        # torch threads inside each actor
    in_flight: int = 2            # units queued per actor (hides the round trip)

    def __post_init__(self):
        if self.workers < 1 or self.cpus_per_worker <= 0 or self.torch_threads < 1 or self.in_flight < 1:
            raise BackendError(f"ray options need workers >= 1, cpus_per_worker > 0, torch_threads >= 1 and "
                               f"in_flight >= 1, got {self.workers}, {self.cpus_per_worker}, {self.torch_threads}, "
                               f"{self.in_flight}")


def check_backend(backend: str) -> None:
    if backend not in BACKENDS:
        raise BackendError(f"unknown backend {backend!r}; valid: {', '.join(BACKENDS)}")


def require_ray():
    try:
        import ray
    except ImportError:
        raise BackendError(f"--backend ray needs Ray, an optional extra: {EXTRA_HINT}") from None
    return ray


def install_identity(task: str) -> dict:
    """What a worker must share with the driver to produce the same results."""
    from .. import BENCHMARK_VERSION, __version__
    from ..parts.catalog import Catalog

    return {"a3d_bench": __version__, "benchmark": BENCHMARK_VERSION,
            "catalog_digest": Catalog.load().task_digest(task)}


class RaySession:
    """ray.init for the duration of a run (a local instance with `workers x cpus_per_worker` CPUs,
    or a connection to `address`); nested sessions reuse the outer one."""

    def __init__(self, opts: RayOptions):
        self.opts = opts
        self._owns = False

    def __enter__(self) -> "RaySession":
        ray = require_ray()
        if not ray.is_initialized():
            kw = dict(include_dashboard=False, log_to_driver=False, configure_logging=False)
            if self.opts.address is None:
                kw["num_cpus"] = max(1, int(round(self.opts.workers * self.opts.cpus_per_worker)))
                # every actor starts its own worker process: the idle ones Ray prestarts (one per CPU)
                # only import Ray and wait, ~2 s of CPU each that the actors lose on a small machine
                kw["_system_config"] = {"prestart_worker_first_driver": False, "enable_worker_prestart": False}
            try:
                ray.init(address=self.opts.address, **kw)
            except Exception as e:  # noqa: BLE001 - any failure to reach or start a cluster
                raise BackendError(f"cannot start or reach Ray (address {self.opts.address or 'a new local one'}): "
                                   f"{type(e).__name__}: {e}") from e
            self._owns = True
        return self

    def __exit__(self, *exc) -> None:
        if self._owns:
            require_ray().shutdown()


class EpisodeRunner:
    """The body of a Ray actor: one env of (task, split, overrides), methods built on first use."""

    def __init__(self, task: str, split: str, overrides: dict, expect: dict, torch_threads: int):
        from .worker_setup import init_worker

        init_worker(torch_threads, with_parent=False)
        mine = install_identity(task)
        if mine != expect:
            diff = {k: (mine.get(k), expect.get(k)) for k in expect if mine.get(k) != expect.get(k)}
            raise BackendError(f"worker on {socket.gethostname()} (pid {os.getpid()}) differs from the driver: "
                               + "; ".join(f"{k} {a} here vs {b} on the driver" for k, (a, b) in diff.items())
                               + ": install the same a3d-bench and catalog on every node (docs/scale-out.md)")
        from ..tasks.make import make_env

        self.task = task
        self.env = make_env(task, split, overrides)
        self.methods: dict[str, object] = {}

    def _method(self, name: str, kwargs: dict):
        from ..methods import make_method

        key = json.dumps([name, kwargs], sort_keys=True, default=str)
        if key not in self.methods:
            m = make_method(name, **kwargs)
            m.bind(self.task)
            self.methods[key] = m
        return self.methods[key]

    def run_unit(self, fn, method: str, kwargs: dict, *args):
        """One unit of work: `fn(env, method, *args)`, with this actor's env and its cached method.
        `fn` is the caller's unit function (eval/runner.ray_evaluation_unit, workflows/generate.
        ray_generation_unit), sent by reference and imported here, so this backend depends on
        neither the evaluation nor the generation code."""
        return fn(self.env, self._method(method, kwargs), *args)

    def pid(self) -> int:
        return os.getpid()


class RayPool:
    """`workers` EpisodeRunner actors of one (task, split, overrides) inside a RaySession."""

    def __init__(self, opts: RayOptions, task: str, split: str, overrides: dict | None = None):
        self.opts, self.task, self.split, self.overrides = opts, task, split, dict(overrides or {})
        self.actors: list = []

    def __enter__(self) -> "RayPool":
        ray = require_ray()
        cls = ray.remote(max_restarts=-1, max_task_retries=-1)(EpisodeRunner)
        expect = install_identity(self.task)
        self.actors = [cls.options(num_cpus=self.opts.cpus_per_worker).remote(
            self.task, self.split, self.overrides, expect, self.opts.torch_threads) for _ in range(self.opts.workers)]
        try:
            ray.get([a.pid.remote() for a in self.actors])  # construction errors surface here
        except Exception as e:  # noqa: BLE001 - a worker that could not start: its own message, named
            self.__exit__()
            raise BackendError(f"a Ray worker could not start: {_cause(e)}") from None
        return self

    def __exit__(self, *exc) -> None:
        ray = require_ray()
        for a in self.actors:
            try:
                ray.kill(a)
            except Exception:  # noqa: BLE001 - already gone
                pass
        self.actors = []

    def pids(self) -> list[int]:
        ray = require_ray()
        return ray.get([a.pid.remote() for a in self.actors])

    def map_unordered(self, units: Iterable[tuple]) -> Iterator[tuple]:
        """Run every unit (fn, method, method_kwargs, *args) of `units` (consumed lazily, so it may
        stop early) on the actors' `run_unit`, `in_flight` per actor; yields each fn's result as
        units finish."""
        ray = require_ray()
        it = iter(units)
        pending: dict = {}

        def feed(actor) -> None:
            args = next(it, None)
            if args is not None:
                pending[actor.run_unit.remote(*args)] = actor

        for _ in range(self.opts.in_flight):
            for a in self.actors:
                feed(a)
        while pending:
            ready, _ = ray.wait(list(pending), num_returns=1)
            actor = pending.pop(ready[0])
            try:
                result = ray.get(ready[0])
            except Exception as e:  # noqa: BLE001 - a unit that failed for good (not a lost worker: retried)
                raise BackendError(f"a unit of work failed on a Ray worker: {_cause(e)}") from None
            yield result
            feed(actor)


class RayPools:
    """The pools of one run keyed by (task, split, overrides), each started on first use and reused
    by every later call (the table runner's cells of one task and split share their actors, whose
    envs are built once; methods are cached in the actor). Inside a RaySession."""

    def __init__(self, opts: RayOptions):
        self.opts = opts
        self._pools: dict[str, RayPool] = {}

    def get(self, task: str, split: str, overrides: dict | None = None) -> RayPool:
        key = json.dumps([task, split, dict(overrides or {})], sort_keys=True, default=str)
        if key not in self._pools:
            self._pools[key] = RayPool(self.opts, task, split, overrides).__enter__()
        return self._pools[key]

    def __enter__(self) -> "RayPools":
        return self

    def __exit__(self, *exc) -> None:
        for pool in self._pools.values():
            pool.__exit__()
        self._pools = {}


@contextmanager
def pool_for(opts: RayOptions, task: str, split: str, overrides: dict | None = None,
             pools: RayPools | None = None) -> Iterator[RayPool]:
    """The actors for one run of (task, split, overrides): borrowed from `pools` (left running for
    the next call), or without `pools` a pool of its own inside its own session, stopped after."""
    if pools is not None:
        yield pools.get(task, split, overrides)
        return
    with RaySession(opts), RayPool(opts, task, split, overrides) as pool:
        yield pool


def _cause(e: Exception) -> str:
    """The error raised inside the worker, as `Type: message`, without Ray's wrapping and the
    remote traceback (Ray puts the original exception's last line at the end of its message)."""
    cause = getattr(e, "cause", None)
    if isinstance(cause, Exception) and not type(cause).__module__.startswith("ray"):
        return f"{type(cause).__name__}: {cause}"
    lines = [re.sub(r"\x1b\[[0-9;]*m", "", ln).strip() for ln in str(e).splitlines() if ln.strip()]
    for ln in reversed(lines):
        m = re.match(r"^(?:[\w.]+\.)?(\w+(?:Error|Exception)): (.*)$", ln)
        if m:
            return f"{m.group(1)}: {m.group(2)}"
    return f"{type(e).__name__}: {lines[-1] if lines else e}"
