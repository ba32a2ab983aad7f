"""Does a stored evaluation reproduce on this install? `reproduce_cell` re-runs the first K episodes
of round 0 (the same seeds, method arguments and task overrides) and compares them, episode by
episode, with the stored ones: success and the base's largest translation, to 1e-9 m (an episode
of the same code and packages is bit-identical: tests/sim/test_episode_independence.py). A cell that
does not reproduce was made with other code or packages than the ones installed (its
config.json's `environment`, where recorded). scripts/reproduce_cells.py runs it over a table.

`adopt_cell` files a stored cell under another method that makes the same episodes (a renamed
checkpoint, an ablation row whose model is the shipped one): only when that method re-runs the
cell's first episodes (every attempt's support exactly, the motion to 1e-9) under the same task
config, catalog and benchmark version; the copy records where it came from (config.json `adopted`).
"""
from __future__ import annotations

import json
import shutil
import tempfile
from pathlib import Path

import numpy as np

from ..errors import ConfigError
from ..provenance import CELL, CELL_SAME_METHOD, CELL_SAME_WORLD
from ..results import load
from ..results.cell import seal
from .locked_tier import LOCKED_SPLIT, TierAccess, refuse_test_tier
from .results_store import write_atomic
from .runner import EvalConfig, evaluate

# adoption: the method's settings must equal the cell's (CELL_SAME_METHOD; where its checkpoint lies is
# not among them, its sha256 is): a sample of equal episodes alone cannot tell two methods apart that
# differ only in their retries (A3D and A3D w/o Adaptation make the same first attempt); the re-run's
# world must equal the cell's (CELL_SAME_WORLD)
_SUPPORT = ("p_sp", "direction", "rotation_matrix")  # an attempt's action, compared exactly
_MOTION = ("max_translation", "max_rotation")  # the base's motion, compared to 1e-9 (m, deg)


def _rerun_first(cell: Path, episodes: int, method: str | None = None, method_kwargs: dict | None = None,
                 loaded: tuple | None = None):
    """(stored episodes, stored attempts, config, re-run episodes, re-run attempts, re-run identity)
    of the first `episodes` episodes of round 0, re-run with the cell's method or `method`.
    `loaded`: the cell's `load(cell)` when the caller has read it already."""
    stored, attempts, config = loaded if loaded is not None else load(cell)
    ev = config["identity"]["eval"]
    first = stored[stored["round"] == 0].sort_values("episode").head(episodes).reset_index(drop=True)
    kwargs = (ev.get("method_kwargs") or {}) if method is None else (method_kwargs or {})
    cfg = EvalConfig(ev["task"], method or ev["method"], ev["split"], episodes=len(first), rounds=1, seed=ev["seed"],
                     method_kwargs=kwargs, task_overrides=ev.get("task_overrides") or {})
    if method is not None:  # another method's (or other settings') episodes: a new measurement
        refuse_test_tier(ev["split"], f"adopting a cell for {method}")
    check_same_benchmark(cell, config)
    access = None
    if method is None:  # the cell's own method and settings: on the test tier, only the same model
        if ev["split"] == LOCKED_SPLIT:
            _check_same_model(cfg, config["identity"].get("method_config") or {})
        access = TierAccess("reproduce")
    with tempfile.TemporaryDirectory() as tmp:
        run = evaluate(cfg, out=Path(tmp) / "run", progress=False, tier_access=access)
        identity = json.loads((Path(tmp) / "run" / "config.json").read_text())["identity"]
    now = run["episodes"].sort_values("episode").reset_index(drop=True)
    return first, attempts, config, now, run["attempts"], identity


ARCHIVE_TAGS = {"0.3": "benchmark-0.4", "0.4": "benchmark-0.4"}  # where each earlier version's cells re-run


def check_same_benchmark(cell: Path, config: dict) -> None:
    """Refuse re-running a cell of another benchmark version than its task's now: its episodes are of
    other physics, furniture or rules, so a re-run would measure something else; say where it re-runs."""
    from .. import benchmark_version

    ev = config["identity"]["eval"]
    stored, now = config["identity"].get("benchmark_version"), benchmark_version(ev["task"])
    if stored != now:
        tag = ARCHIVE_TAGS.get(str(stored))
        raise ValueError(f"{cell}: a cell of benchmark {stored or 'unknown'} ({ev['task']}), and {ev['task']} is "
                         f"benchmark {now} in this install: it re-runs only where it was made"
                         + (f" (git tag {tag})" if tag else ""))


def _check_same_model(cfg: EvalConfig, stored: dict) -> None:
    """Refuse re-running a test cell with a model other than the one it stored (a checkpoint
    retrained at the same path would make a new test measurement without a final run)."""
    from ..methods import make_method
    from .locked_tier import TestTierLocked

    method = make_method(cfg.method, **cfg.method_kwargs)
    method.bind(cfg.task)
    differs = CELL.differences({"method_config": stored}, {"method_config": method.identity(cfg.task)},
                               CELL_SAME_METHOD)
    if differs:
        raise TestTierLocked(f"re-running this test cell would run another model than it stored (differs in "
                             f"{', '.join(differs)}): a new measurement on the locked tier needs a final run")


def reproduce_cell(cell: Path, episodes: int) -> dict:
    """{cell, episodes, success_equal, max_translation_equal, stored_success, rerun_success,
    stored_environment, reproduces} for the first `episodes` episodes of round 0 of `cell`."""
    first, _, config, now, _, _ = _rerun_first(cell, episodes)
    ev = config["identity"]["eval"]
    if not (now["seed"].values == first["seed"].values).all():
        raise ValueError(f"{cell}: the stored episodes' seeds are not those of its config (seed {ev['seed']})")
    success = int((now["success"].values == first["success"].values).sum())
    motion = int(np.isclose(now["max_translation"].values, first["max_translation"].values, rtol=0, atol=1e-9).sum())
    return {"cell": Path(cell).name, "episodes": len(first), "success_equal": success, "max_translation_equal": motion,
            "stored_success": float(first["success"].mean()), "rerun_success": float(now["success"].mean()),
            "stored_environment": config.get("environment", "not recorded"),
            "reproduces": success == motion == len(first)}


def _same_supports(stored: "pd.DataFrame", rerun: "pd.DataFrame", seeds) -> bool:
    """Every attempt of the episodes `seeds`: the same action and outcome exactly, the same motion to 1e-9."""
    cols = ["episode_seed", "attempt", "success", "max_translation", "max_rotation", *_SUPPORT]
    a = stored[stored["episode_seed"].isin(seeds)].sort_values(["episode_seed", "attempt"])[cols]
    b = rerun.sort_values(["episode_seed", "attempt"])[cols]
    if len(a) != len(b):
        return False
    for c in cols:
        x, y = list(a[c]), list(b[c])
        if c in _SUPPORT:
            if any((u is None) != (v is None) or (u is not None and not np.array_equal(np.asarray(u), np.asarray(v)))
                   for u, v in zip(x, y)):
                return False
        elif c in _MOTION:  # to 1e-9, as reproduce_cell: a stored rotation can differ in its last bit
            if not np.allclose(np.asarray(x, float), np.asarray(y, float), rtol=0, atol=1e-9):
                return False
        elif x != y:
            return False
    return True


def adopt_cell(cell: Path, method: str, out_root: Path, episodes: int = 10, method_kwargs: dict | None = None,
               overwrite: bool = False) -> dict:
    """File the stored `cell` as `method`'s cell, out_root/TASK-SPLIT-METHOD, if `method` makes the
    same episodes: its re-run of the cell's first `episodes` episodes of round 0 matches every
    attempt (support and outcome exactly, the base's motion to 1e-9), under the same task config, catalog and benchmark
    version, and with the cell's method settings but for its checkpoint's path (provenance.CELL_SAME_METHOD).
    Returns {cell, method, episodes, reproduces, adopted, folder, why}; nothing is
    written when it does not reproduce, and an existing folder is kept unless `overwrite`."""
    cell = Path(cell)
    loaded = load(cell)
    config = loaded[2]
    ev = dict(config["identity"]["eval"])
    refuse_test_tier(ev["split"], f"adopting a cell for {method}")  # another method's measurement
    target = Path(out_root) / f"{ev['task']}-{ev['split']}-{method}"
    result = {"cell": cell.name, "method": method, "episodes": 0, "reproduces": False, "adopted": False,
              "folder": str(target), "why": ""}
    from ..methods import make_method

    candidate = make_method(method, **(method_kwargs or {}))
    candidate.bind(ev["task"])
    differs = CELL.differences(config["identity"], {"method_config": candidate.identity(ev["task"])},
                               CELL_SAME_METHOD)
    if differs:  # told before any episode runs
        result["why"] = f"{method} runs with another {', '.join(differs)} than the cell"
        return result
    first, attempts, config, now, now_attempts, identity = _rerun_first(cell, episodes, method, method_kwargs, loaded)
    result["episodes"] = len(first)
    differs = CELL.differences(config["identity"], identity, CELL_SAME_WORLD)
    if differs:
        result["why"] = f"{method} runs with another {', '.join(differs)} than the cell"
        return result
    same = (list(now["seed"]) == list(first["seed"]) and list(now["success"]) == list(first["success"])
            and list(now["attempts"]) == list(first["attempts"])
            and _same_supports(attempts, now_attempts, list(first["seed"])))
    result["reproduces"] = bool(same)
    if not same:
        result["why"] = f"{method} does not re-run the first {len(first)} episodes (support, outcome, motion)"
        return result
    if target.exists() and not overwrite:
        raise ConfigError(f"{target} exists: pass overwrite=True (--overwrite) to replace it")
    if target.resolve() == cell.resolve():
        raise ConfigError(f"{cell} is already {method}'s cell")
    new_identity = {**identity, "eval": {**ev, "method": method, "method_kwargs": method_kwargs or {}}}
    stored_config = json.loads((cell / "config.json").read_text())
    new_config = {**stored_config, **new_identity, "identity": new_identity,
                  "adopted": {"from": cell.name, "method": ev["method"],
                              "method_config": config["identity"].get("method_config"),
                              "episodes_rerun": len(first)}}
    summary = json.loads((cell / "summary.json").read_text())
    tmp = target.with_name(target.name + ".adopting")
    if tmp.exists():
        shutil.rmtree(tmp)
    tmp.mkdir(parents=True)
    for name in ("episodes.parquet", "attempts.parquet", "episodes.csv", "attempts.csv"):
        if (cell / name).exists():
            shutil.copy2(cell / name, tmp / name)
    write_atomic(tmp / "config.json", json.dumps(new_config, indent=1, default=str))
    write_atomic(tmp / "summary.json", json.dumps({**summary, "method": method}, indent=1))
    seal(tmp)
    if target.exists():
        shutil.rmtree(target)
    tmp.rename(target)
    result["adopted"] = True
    return result
