"""Whether a done benchmark cell is what would run now: the method it would get is built and its
identity compared with the stored one by provenance.CELL's rules over `CELL_STALE` (the report's
check, `stale_folders`, over `CELL_STALE_REPORTED`: a `--set` is its own row there, not stale). A
stale cell is reported with what changed; `benchmark --rerun-stale` replaces it."""
from __future__ import annotations

import json
from pathlib import Path

from .. import benchmark_version
from ..methods.registry import method_revision
from ..provenance import CELL, CELL_STALE, CELL_STALE_REPORTED, flatten
from ..errors import ConfigError
from .benchmark_config import BenchmarkConfig, Cell

def current_identity(cfg: BenchmarkConfig, cell: Cell) -> dict:
    """The CELL_STALE part of the identity `evaluate` would store for this cell now, as they read back
    from config.json. Raises what binding the method raises (a missing checkpoint or endpoint)."""
    from ..methods import make_method
    from ..tasks.defaults import TASK_DEFAULTS

    method = make_method(cell.method, **cfg.method_kwargs.get(cell.method, {}))
    method.bind(cell.task)
    ident = {"task_config": TASK_DEFAULTS[cell.task].config.to_dict(), "method_config": method.identity(cell.task),
             "benchmark_version": benchmark_version(cell.task)}
    return json.loads(json.dumps(ident, default=str))


def stale_reason(cfg: BenchmarkConfig, cell: Cell, identities: dict | None = None,
                 keys: tuple[str, ...] = CELL_STALE) -> str | None:
    """Why the done cell OUT/CELL is not what would run now (None: it is, or it cannot be told).
    Compared by provenance.CELL's rules (a checkpoint's path by its sha256, a missing revision read
    as the first), over the identity's `keys`.
    `identities` caches current_identity per (method, task): both splits share it."""
    try:
        stored = json.loads((Path(cfg.out) / cell.name / "config.json").read_text())["identity"]
    except (OSError, ValueError, KeyError):
        return None
    if "benchmark_version" in keys and stored.get("benchmark_version") not in (None, benchmark_version(cell.task)):
        # told without building the method: a cell of another version of its task is another
        # experiment even where its method cannot run now (a checkpoint of the old version)
        return (f"made with another config: benchmark_version: stored {stored['benchmark_version']}, "
                f"now {benchmark_version(cell.task)}")
    identities = {} if identities is None else identities
    key = (cell.method, cell.task)
    if key not in identities:
        try:
            identities[key] = current_identity(cfg, cell)
        except cant_run_errors():
            identities[key] = None
    now = identities[key]
    if now is None:
        return None  # the method cannot be built here now: nothing to compare the stored cell with
    changed = CELL.differences(stored, now, keys)
    old, new = flatten(CELL.comparable(stored, keys)), flatten(CELL.comparable(now, keys))
    if not changed:
        return None
    shown = "; ".join(f"{k}: stored {str(old.get(k))[:16]}, now {str(new.get(k))[:16]}" for k in changed[:3])
    more = f" (+{len(changed) - 3} more)" if len(changed) > 3 else ""
    return f"made with another config: {shown}{more}"


def stale_folders(root: Path) -> dict[str, str]:
    """{folder: why it is stale} for the benchmark-layout cells directly below `root` (folders
    named TASK-SPLIT-METHOD whose config.json says so), each checked as `benchmark` checks it with
    the method arguments it was run with, on the method's config and the benchmark version: a
    `--set` task override is another experiment (its own row in the report), not a stale one.
    Other folders are not judged."""
    out: dict[str, str] = {}
    caches: dict[str, dict] = {}
    for config in sorted(Path(root).glob("*/config.json")):
        try:
            ev = json.loads(config.read_text())["identity"]["eval"]
            cell = Cell(ev["method"], ev["task"], ev["split"])
            kwargs = dict(ev.get("method_kwargs") or {})
        except (OSError, ValueError, KeyError, TypeError):
            continue
        if cell.name != config.parent.name or method_revision(ev["method"], cell.task) is None:
            continue  # not a benchmark cell, or a method this install cannot load: not judged
        try:
            cfg = BenchmarkConfig(str(root), (cell.method,), (cell.task,), (cell.split,),
                                  method_kwargs={cell.method: kwargs} if kwargs else {})
        except ConfigError:
            continue
        why = stale_reason(cfg, cell, caches.setdefault(json.dumps(kwargs, sort_keys=True, default=str), {}),
                           keys=CELL_STALE_REPORTED)
        if why:
            out[str(config.parent)] = why
    return out


def cant_run_errors() -> tuple[type, ...]:
    """Errors that mean the method cannot run on this machine / benchmark version (the row is
    'not run'), as opposed to a failure."""
    from ..llm.client import LLMConfigError
    from ..models.checkpoint import CheckpointError
    from .runner import EndpointUnreachable

    return LLMConfigError, CheckpointError, EndpointUnreachable
