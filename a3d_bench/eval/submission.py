"""Checking a result submission before it joins the leaderboard (`a3d-bench submit --check DIR`;
CONTRIBUTING.md says how a result gets there).

A submission is a folder of cells as `evaluate` / `benchmark` write them (TASK-SPLIT-METHOD/ with
their manifests) and `submission.json`: the method (its registered name or import path), where it
comes from (package and version), its checkpoint's sha256 and training data card where it has them,
the code commit the cells were made with, and who submits. The check refuses, each with the cell
and the reason: a missing or incomplete submission.json; a cell whose files fail their manifest or
whose summary its rows contradict; a cell of another method; a cell run under another protocol
(episodes, rounds, base seed, a task override, another benchmark version or catalog content); a
test-tier cell without a final run in the submission's ledger; and, where the method can be
imported here, a sample of cells whose first episode does not re-run bit for bit.
"""
from __future__ import annotations

import json
from dataclasses import dataclass, field
from pathlib import Path

SUBMISSION_FILE = "submission.json"
REQUIRED = ("method", "source", "code_commit", "submitted_by")
LEDGER_FILE = "test-ledger.jsonl"


@dataclass(frozen=True)
class Protocol:
    episodes: int = 100
    rounds: int = 3
    seed: int = 0


@dataclass
class SubmissionReport:
    folder: Path
    cells: list[str] = field(default_factory=list)
    problems: list[str] = field(default_factory=list)
    rerun: list[str] = field(default_factory=list)

    @property
    def ok(self) -> bool:
        return not self.problems


def _cell_problems(cell, meta: dict, protocol: Protocol, ledger: list[dict]) -> list[str]:
    from .. import benchmark_version
    from ..parts.catalog import Catalog
    from ..tasks.defaults import TASK_DEFAULTS, departures_from_defaults
    from .locked_tier import LOCKED_SPLIT

    name, cfg = cell.folder.name, cell.config
    ident = cfg.get("identity", cfg)
    ev = ident.get("eval", {})
    out = []
    if ev.get("method") != meta.get("method"):
        out.append(f"{name}: made by {ev.get('method')!r}, the submission is of {meta.get('method')!r}")
    for k in ("episodes", "rounds", "seed"):
        if ev.get(k) != getattr(protocol, k):
            out.append(f"{name}: eval.{k} is {ev.get(k)!r}, the protocol's is {getattr(protocol, k)!r}")
    if ev.get("task_overrides"):
        out.append(f"{name}: task overrides {ev['task_overrides']} (the protocol runs the task's defaults)")
    task = ev.get("task")
    if task in TASK_DEFAULTS:
        differs = sorted(departures_from_defaults(task, ident.get("task_config")))
        if differs:
            out.append(f"{name}: task config differs from {task}'s in {', '.join(differs)}")
        if ident.get("benchmark_version") != benchmark_version(task):
            out.append(f"{name}: benchmark {ident.get('benchmark_version')}, {task} is benchmark "
                       f"{benchmark_version(task)} now")
        here = Catalog.load().task_digest(task)
        if ident.get("catalog_digest") != here:
            out.append(f"{name}: catalog content {ident.get('catalog_digest')} is not this catalog's ({here})")
    if ev.get("split") == LOCKED_SPLIT:
        run = cfg.get("final_run")
        lines = [e for e in ledger if run and e.get("run_id") == run and e.get("method") == ev.get("method")
                 and name in (e.get("cells") or [])]
        if not lines:
            out.append(f"{name}: a test-tier cell needs the line of the final run that made it (run id, method, this "
                       f"cell) in the submission's {LEDGER_FILE} (its final_run: {run!r})")
        elif task and (lines[0].get("checkpoints") or {}).get(task) != (ident.get("method_config") or {}).get(
                "checkpoint_sha256"):
            out.append(f"{name}: its checkpoint is not the one its final run's ledger line names")
    return out


def check_submission(folder: str | Path, protocol: Protocol = Protocol(), rerun: int = 2) -> SubmissionReport:
    """Every check of the module docstring; `rerun` cells (the first, sorted) re-run their first
    episode where the method imports here."""
    from ..methods.registry import UnknownMethod, resolve
    from ..results import stored_files
    from ..results.cell import CellIntegrityError, read_cell
    from .locked_tier import read_ledger
    from .reproduce import reproduce_cell

    d = Path(folder)
    rep = SubmissionReport(d)
    meta_path = d / SUBMISSION_FILE
    if not meta_path.is_file():
        rep.problems.append(f"{d} has no {SUBMISSION_FILE} (method, source, code_commit, submitted_by; "
                            f"CONTRIBUTING.md)")
        return rep
    try:
        meta = json.loads(meta_path.read_text())
    except ValueError as e:
        rep.problems.append(f"{meta_path} is not JSON ({e})")
        return rep
    missing = [k for k in REQUIRED if not meta.get(k)]
    if missing:
        rep.problems.append(f"{meta_path} lacks {', '.join(missing)}")
    ledger = read_ledger(d / LEDGER_FILE) if (d / LEDGER_FILE).exists() else []
    folders = [p.parent for p in stored_files(d, "summary.json")]
    if not folders:
        rep.problems.append(f"{d} holds no cell (a folder with summary.json)")
    cells = []
    for f in folders:
        rep.cells.append(f.name)
        try:
            cells.append(read_cell(f))
        except CellIntegrityError as e:
            rep.problems.append(f"{f.name}: {e}")
    for c in cells:
        rep.problems += _cell_problems(c, meta, protocol, ledger)
    listed = {cell for e in ledger if e.get("method") == meta.get("method") for cell in (e.get("cells") or [])}
    missing_cells = sorted(listed - set(rep.cells))
    if missing_cells:  # a final run is published whole, whatever it showed
        rep.problems.append(f"the ledger's final runs made {', '.join(missing_cells)}, which the submission leaves out")
    if rep.problems:
        return rep
    try:
        resolve(str(meta["method"]))
    except UnknownMethod:
        rep.rerun.append(f"not re-run: {meta['method']!r} does not import here")
        return rep
    for c in sorted(cells, key=lambda c: c.folder.name)[:rerun]:
        r = reproduce_cell(c.folder, episodes=1)
        rep.rerun.append(f"{c.folder.name}: first episode {'re-runs bit for bit' if r['reproduces'] else 'differs'}")
        if not r["reproduces"]:
            rep.problems.append(f"{c.folder.name}: its first episode does not re-run on this install "
                                f"(stored success {r['stored_success']}, re-run {r['rerun_success']})")
    return rep
