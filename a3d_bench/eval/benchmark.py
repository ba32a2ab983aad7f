"""`a3d-bench benchmark`: the whole results table, cell by cell (method x task x split), each cell
one `evaluate` of rounds x episodes into OUT/TASK-SPLIT-METHOD/, run on a pool of worker
processes (one cell per process at a time, one torch thread each) so that both cores work.

Resumable at two levels: a cell with its summary.json is done and skipped; a cell that was killed
halfway resumes from its stored episodes (the evaluation's own crash-safe store). A done cell made
with another method config (a replaced checkpoint: its sha256 or training dataset), task config or
benchmark version than the one that would run now is "stale" (eval/staleness.py): reported with what changed and left
as it is, or replaced with `rerun_stale` (`--rerun-stale`), which moves the stale results to
OUT/.replaced/CELL-<UTC time>/ (never deleted; `report` and `results` skip hidden folders) and runs
the cell again. A cell whose
method cannot run here (the `llm` method without an endpoint, a learned method without a
checkpoint for this benchmark version) is marked "not run" with the reason in
OUT/CELL/not_run.json; nothing else is written for it and `report --paper` writes "not run".
A cell that fails otherwise is reported with its error and the other cells go on.
"""
from __future__ import annotations

import json
import multiprocessing as mp
import queue as queue_mod
import shutil
import time
from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait
from dataclasses import asdict
from multiprocessing.managers import SyncManager
from pathlib import Path

import pandas as pd
from tqdm.auto import tqdm

from .. import __version__, benchmark_version
from ..provenance import revision_of
from ..repo_paths import shown_path
from ..scale.parent_watch import die_with_parent
from ..scale.worker_setup import init_worker
from .benchmark_config import METHOD_SETS, NOT_RUN_FILE, BenchmarkConfig, Cell, cell_state, parse_methods  # noqa: F401
from .locked_tier import LOCKED_SPLIT, TierAccess, open_final_run
from .results_store import write_atomic
from .staleness import cant_run_errors, current_identity, stale_folders, stale_reason  # noqa: F401

def _evaluate_cell(cfg: BenchmarkConfig, cell: Cell, on_episode, **backend) -> dict:
    """Evaluate one cell into OUT/CELL (resuming what is stored): its row; a method that cannot
    run here leaves only OUT/CELL/not_run.json with the reason."""
    from .runner import EvalConfig, evaluate

    out = Path(cfg.out) / cell.name
    ev = EvalConfig(cell.task, cell.method, cell.split, cfg.episodes, cfg.rounds, cfg.seed,
                    dict(cfg.method_kwargs.get(cell.method, {})))
    t0 = time.time()
    access = TierAccess("final", cfg.final_run, cfg.ledger) if cfg.final_run else None
    try:
        res = evaluate(ev, out=out, progress=False, resume=out.exists(), on_episode=on_episode, tier_access=access,
                       **backend)
    except cant_run_errors() as e:
        out.mkdir(parents=True, exist_ok=True)
        write_atomic(out / NOT_RUN_FILE, json.dumps({**asdict(cell), "reason": str(e)}, indent=1))
        return {**asdict(cell), "state": "not run", "reason": str(e), "seconds": time.time() - t0}
    s = res["summary"]
    return {**asdict(cell), "state": "done", "success_mean": s["success_mean"], "success_std": s["success_std"],
            "seconds": time.time() - t0}


def _run_cell(cfg_dict: dict, cell: Cell, progress_q) -> dict:
    """In a worker process: one cell, reporting each episode to the driver's queue."""
    cfg = BenchmarkConfig(**cfg_dict)

    def report(done, total, successes, stored):
        progress_q.put(("episode", cell.name, done, total, successes, stored))

    progress_q.put(("start", cell.name, cfg.episodes * cfg.rounds))
    return _evaluate_cell(cfg, cell, report)


def run_benchmark(cfg: BenchmarkConfig, progress: bool = True, retry_not_run: bool = False,
                  rerun_stale: bool = False) -> pd.DataFrame:
    """Run every cell not yet done; one row per cell (state done / stale / not run / failed, success,
    the reason). `retry_not_run` tries cells marked "not run" again (an endpoint or checkpoint since
    provided); `rerun_stale` moves each stale cell's results to OUT/.replaced/ and runs it again."""
    out = Path(cfg.out)
    out.mkdir(parents=True, exist_ok=True)
    record = asdict(cfg)
    if record["ledger"]:  # named as published files name paths (repo-relative), never this machine's
        record["ledger"] = shown_path(record["ledger"])
    write_atomic(out / "benchmark.json", json.dumps(record, indent=1))
    cells = cfg.cells()
    rows, todo, identities = [], [], {}
    for c in cells:
        state = cell_state(cfg, c)
        if state == "not run" and retry_not_run:
            (out / c.name / NOT_RUN_FILE).unlink()
            state = cell_state(cfg, c)
        stale = stale_reason(cfg, c, identities) if state == "done" else None
        if stale and rerun_stale:
            set_aside(out, c.name)
            todo.append(c)
        elif stale:
            rows.append({**asdict(c), "state": "stale", "reason": stale, **_stored_success(out / c.name)})
        elif state == "done":
            rows.append({**asdict(c), "state": "done", **_stored_success(out / c.name)})
        elif state == "not run":
            rows.append({**asdict(c), "state": "not run",
                         "reason": json.loads((out / c.name / NOT_RUN_FILE).read_text()).get("reason", "")})
        else:
            todo.append(c)
    if todo:
        rows += _run_on_ray(cfg, todo, progress) if cfg.backend == "ray" else _run_pool(cfg, todo, progress)
    order = {c.name: i for i, c in enumerate(cells)}
    df = pd.DataFrame(rows)
    df = df.iloc[sorted(range(len(df)), key=lambda i: order[Cell(df.method[i], df.task[i], df.split[i]).name])]
    return df.reset_index(drop=True)


def run_final(cfg: BenchmarkConfig, requested_by: str, reason: str, again_because: str | None = None,
              progress: bool = True) -> tuple[pd.DataFrame, str]:
    """A final run of `cfg`'s methods and tasks on the test tier (cfg's splits are ignored), after
    the ledger (cfg.ledger) has recorded it (eval/locked_tier.py); (the cells' rows, the run's id).
    Refused (TestTierLocked) where the ledger does not allow it, before anything runs."""
    from dataclasses import replace

    from ..methods.registry import method_source

    probe = replace(cfg, splits=("train",), final_run=None)  # the test cells' names and states, nothing run
    methods, cells, unfinished = {}, {}, {}
    for m in cfg.methods:
        info = {"source": method_source(m) or {"package": "a3d_bench", "version": __version__}, "revisions": {},
                "checkpoints": {}, "benchmark_versions": {}}
        for t in cfg.tasks:
            try:
                mc = current_identity(probe, Cell(m, t, LOCKED_SPLIT))["method_config"]
            except cant_run_errors() as e:
                info.setdefault("not_run", {})[t] = str(e)[:200]
                continue
            info["revisions"][t] = revision_of(mc)
            info["checkpoints"][t] = mc.get("checkpoint_sha256")
            info["benchmark_versions"][t] = benchmark_version(t)
        methods[m] = info
        cells[m] = [Cell(m, t, LOCKED_SPLIT).name for t in cfg.tasks]
        unfinished[m] = any(cell_state(probe, Cell(m, t, LOCKED_SPLIT)) in ("partial", "todo") for t in cfg.tasks)
    access = open_final_run(methods, cells, Path(cfg.out), requested_by, reason, again_because,
                            Path(cfg.ledger) if cfg.ledger else None, unfinished)
    final = replace(probe, splits=(LOCKED_SPLIT,), final_run=access.run_id)
    return run_benchmark(final, progress=progress), access.run_id


REPLACED_DIR = ".replaced"


def set_aside(out: Path, name: str) -> Path:
    """Move the results folder OUT/NAME to OUT/.replaced/NAME-<UTC time>/ (a fresh name each time),
    so that a re-run replaces a stale cell without losing what it held, even if the re-run is
    interrupted; the folder it moved to."""
    stamp = time.strftime("%Y%m%dT%H%M%SZ", time.gmtime())
    dest = out / REPLACED_DIR / f"{name}-{stamp}"
    n = 1
    while dest.exists():
        n += 1
        dest = out / REPLACED_DIR / f"{name}-{stamp}-{n}"
    dest.parent.mkdir(parents=True, exist_ok=True)
    shutil.move(str(out / name), str(dest))
    return dest


def _stored_success(d: Path) -> dict:
    s = json.loads((d / "summary.json").read_text())
    return {"success_mean": s.get("success_mean"), "success_std": s.get("success_std")}


def _drop_remaining(overall: tqdm, per_cell: int, ran: int) -> None:
    """A cell that ended without all its episodes (not run, failed): the ones it will never run
    leave the overall bar's total, so that the ETA does not wait for them."""
    overall.total -= per_cell - ran
    overall.refresh()


def _run_on_ray(cfg: BenchmarkConfig, todo: list[Cell], progress: bool) -> list[dict]:
    """Cells one after another in this process, each cell's episodes spread over `workers` Ray
    actors (one Ray session for the whole run; the cells of one task and split share their actors)."""
    from ..scale.ray_backend import RayOptions, RayPools, RaySession

    opts = RayOptions(address=cfg.address, workers=cfg.workers)
    overall = tqdm(total=len(todo) * cfg.episodes * cfg.rounds, desc=f"benchmark ({len(todo)} cells, ray)",
                   unit="ep", position=0, disable=not progress)
    rows = []
    try:
        with RaySession(opts), RayPools(opts) as pools:
            for c in todo:
                before = overall.n
                try:
                    rows.append(_evaluate_cell(cfg, c, lambda done, total, s, stored: overall.update(1),
                                               backend="ray", ray_options=opts, ray_pools=pools))
                except Exception as e:  # noqa: BLE001 - one failed cell must not stop the others
                    rows.append({**asdict(c), "state": "failed", "reason": f"{type(e).__name__}: {e}"})
                if rows[-1]["state"] != "done":
                    _drop_remaining(overall, cfg.episodes * cfg.rounds, overall.n - before)
    finally:
        overall.close()
    return rows


def _run_pool(cfg: BenchmarkConfig, todo: list[Cell], progress: bool) -> list[dict]:
    ctx = mp.get_context("spawn")
    manager = SyncManager(ctx=ctx)
    manager.start(die_with_parent)  # the workers and the queue's server end with a killed driver
    q = manager.Queue()
    total = len(todo) * cfg.episodes * cfg.rounds
    overall = tqdm(total=total, desc=f"benchmark ({len(todo)} cells)", unit="ep", position=0, disable=not progress)
    bars: dict[str, tqdm] = {}
    free_positions = list(range(1, cfg.workers + 1))
    rows: list[dict] = []
    try:
        with ProcessPoolExecutor(max_workers=min(cfg.workers, len(todo)), mp_context=ctx,
                                 initializer=init_worker) as pool:
            futures = {pool.submit(_run_cell, asdict(cfg), c, q): c for c in todo}
            pending = set(futures)
            while pending:
                done, pending = wait(pending, timeout=0.5, return_when=FIRST_COMPLETED)
                _drain(q, overall, bars, free_positions, progress)
                for f in done:
                    c = futures[f]
                    try:
                        rows.append(f.result())
                    except Exception as e:  # noqa: BLE001 - one failed cell must not stop the others
                        rows.append({**asdict(c), "state": "failed", "reason": f"{type(e).__name__}: {e}"})
                    if rows[-1]["state"] != "done":
                        _drain(q, overall, bars, free_positions, progress)
                        _drop_remaining(overall, cfg.episodes * cfg.rounds, bars[c.name].n if c.name in bars else 0)
                    bar = bars.pop(c.name, None)
                    if bar is not None:
                        free_positions.append(bar.pos if bar.pos > 0 else 1)
                        bar.close()
            _drain(q, overall, bars, free_positions, progress)
    finally:
        for b in bars.values():
            b.close()
        overall.close()
        manager.shutdown()
    return rows


def _drain(q, overall: tqdm, bars: dict, free_positions: list[int], progress: bool) -> None:
    """Apply the workers' progress messages: one bar per running cell, the whole run's bar (ETA)."""
    while True:
        try:
            msg = q.get_nowait()
        except queue_mod.Empty:
            return
        kind, name = msg[0], msg[1]
        if kind == "start":
            pos = free_positions.pop(0) if free_positions else len(bars) + 1
            bars[name] = tqdm(total=msg[2], desc=name, unit="ep", position=pos, leave=False, disable=not progress)
        elif kind == "episode" and name in bars:
            _, _, done, total, successes, _stored = msg
            bar = bars[name]
            bar.update(done - bar.n)
            bar.set_postfix(success=f"{successes / max(done, 1):.2f}")
            overall.update(1)


def format_cells(df: pd.DataFrame) -> str:
    """One line per cell: state, success, reason."""
    lines = []
    for _, r in df.iterrows():
        name = f"{r['task']}-{r['split']}-{r['method']}"
        if r["state"] == "done":
            lines.append(f"{name:32s} done     {100 * r['success_mean']:5.1f} % +- {100 * r['success_std']:.1f}")
        else:
            lines.append(f"{name:32s} {r['state']:8s} {str(r.get('reason', ''))[:160]}")
    return "\n".join(lines)
