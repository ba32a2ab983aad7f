"""Does a stored evaluation reproduce on this install? `reproduce_cell` re-runs the first K episodes
of round 0 (the same seeds, method arguments and task overrides) and compares them, episode by
episode, with the stored ones: success and the base's largest translation, to 1e-9 m (an episode
of the same code and packages is bit-identical: tests/sim/test_episode_independence.py). A cell that
does not reproduce was made with other code or packages than the ones installed (its
config.json's `environment`, where recorded). scripts/reproduce_cells.py runs it over a table.
"""
from __future__ import annotations

import tempfile
from pathlib import Path

import numpy as np

from ..results import load
from .runner import EvalConfig, evaluate


def reproduce_cell(cell: Path, episodes: int) -> dict:
    """{cell, episodes, success_equal, max_translation_equal, stored_success, rerun_success,
    stored_environment, reproduces} for the first `episodes` episodes of round 0 of `cell`."""
    stored, _, config = load(cell)
    ev = config["identity"]["eval"]
    first = stored[stored["round"] == 0].sort_values("episode").head(episodes).reset_index(drop=True)
    cfg = EvalConfig(ev["task"], ev["method"], ev["split"], episodes=len(first), rounds=1, seed=ev["seed"],
                     method_kwargs=ev.get("method_kwargs") or {}, task_overrides=ev.get("task_overrides") or {})
    with tempfile.TemporaryDirectory() as tmp:
        now = evaluate(cfg, out=Path(tmp) / "run", progress=False)["episodes"].sort_values("episode")
    now = now.reset_index(drop=True)
    if not (now["seed"].values == first["seed"].values).all():
        raise ValueError(f"{cell}: the stored episodes' seeds are not those of its config (seed {ev['seed']})")
    success = int((now["success"].values == first["success"].values).sum())
    motion = int(np.isclose(now["max_translation"].values, first["max_translation"].values, rtol=0, atol=1e-9).sum())
    return {"cell": Path(cell).name, "episodes": len(first), "success_equal": success, "max_translation_equal": motion,
            "stored_success": float(first["success"].mean()), "rerun_success": float(now["success"].mean()),
            "stored_environment": config.get("environment", "not recorded"),
            "reproduces": success == motion == len(first)}
