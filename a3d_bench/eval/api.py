"""`a3d_bench.evaluate(...)`: the protocol's evaluation from Python, the library's entry point.

    import a3d_bench
    summary, episodes, attempts = a3d_bench.evaluate("heuristic", task="screw", episodes=2, rounds=1)
    summary, episodes, attempts = a3d_bench.evaluate(MySupport, task="push", out="runs/mine/push-train-mine")

The run is the one `a3d-bench evaluate` makes (eval/runner.py): the same episodes, seeds and
figures; with `out` the same cell on disk (sealed, resumable, read back by a3d_bench.results.load).
"""
from __future__ import annotations

import inspect
from pathlib import Path
from typing import NamedTuple

import pandas as pd

from ..methods.base import SupportMethod
from ..methods.registry import name_of_class
from ..parts.catalog import Catalog
from ..errors import ConfigError
from .runner import EvalConfig, evaluate as run_evaluation


class Evaluation(NamedTuple):
    """What an evaluation returns (unpacks as `summary, episodes, attempts`)."""

    summary: dict            # summary.json's figures: success_mean, success_std, first_attempt_success, ...
    episodes: pd.DataFrame   # one row per episode: round, episode, seed, assembly, furniture_type, success, ...
    attempts: pd.DataFrame   # one row per attempt: outcome, reward, m (12), p_sp, direction, ...


def method_name(method) -> str:
    """The name `method` (a registered name, an entry point, `module:Class`, or a method class) is
    evaluated and recorded under."""
    if isinstance(method, str):
        return method
    if isinstance(method, SupportMethod):
        raise ConfigError(f"give the method's class, not an instance ({type(method).__name__}(...)): "
                          f"a3d_bench.evaluate({type(method).__name__}, ..., method_args={{...}}) builds it, so that "
                          f"the cell records the arguments that a resume or a re-run builds the same method from")
    if inspect.isclass(method):
        return name_of_class(method)
    raise ConfigError(f"method must be a name (a registered method, an entry point, module:Class) or a "
                      f"SupportMethod class, got {method!r}")


def evaluate(method, task: str, split: str = "train", *, episodes: int = 100, rounds: int = 3, seed: int = 0,
             method_args: dict | None = None, task_overrides: dict | None = None, out: str | Path | None = None,
             resume: bool = False, overwrite: bool = False, catalog: str | Path | Catalog | None = None,
             progress: bool = False) -> Evaluation:
    """Evaluate `method` on `task` and `split` at the protocol (defaults: 3 rounds x 100 episodes,
    base seed 0, the published cells' seeds) and return (summary, episodes, attempts).

    `method`: a registered name ("a3d", "heuristic", ...; `a3d-bench methods`), an entry point, an
    import path "package.module:Class", or a SupportMethod subclass (docs/your-method.md). A class
    from an importable module is recorded by its import path, exactly as `--method module:Class`;
    one defined in a script or notebook runs here only. `method_args`: its constructor's arguments
    (checked as `--method-arg` is). `task_overrides`: as `--set key=value`. `out`: also store the
    cell there (refused if it exists, unless `resume` or `overwrite`). `catalog`: a catalog folder
    (default: the package's catalog, or A3D_CATALOG). The test split is locked (docs/protocol.md)."""
    cfg = EvalConfig(task=task, method=method_name(method), split=split, episodes=episodes, rounds=rounds, seed=seed,
                     method_kwargs=dict(method_args or {}), task_overrides=dict(task_overrides or {}))
    if catalog is not None and not isinstance(catalog, Catalog):
        catalog = Catalog.load(catalog)
    result = run_evaluation(cfg, out=None if out is None else Path(out), progress=progress, catalog=catalog,
                            resume=resume, overwrite=overwrite)
    return Evaluation(result["summary"], result["episodes"], result["attempts"])
