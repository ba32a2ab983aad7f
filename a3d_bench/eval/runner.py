"""`evaluate`: rounds x episodes of one method on one task and split; results, config and summary on disk.

Output folder (crash-safe and resumable: eval/results_store.py):
    config.json     the full evaluation config, task config, method config, versions, seeds
    episodes/       one file per finished episode, written as it ends
    episodes.csv    one row per episode (seed, assembly, success, attempts, ...)
    attempts.csv    one row per attempt (outcome, m (12), reward, p_sp, direction, ...)
    *.parquet       the same two tables with real list columns (a3d_bench.results.load)
    summary.json    success mean +- std over rounds, first-attempt success, attempts, displacement
    cell-manifest.json  the sha256 of each file above, written last (results/cell.py)
"""
from __future__ import annotations

import json
import os
import signal
import threading
from dataclasses import asdict, dataclass, field
from pathlib import Path

import pandas as pd
from tqdm.auto import tqdm

from ..tasks.make import make_env  # noqa: F401  (re-exported: callers import it from here too)
from .. import __version__, benchmark_version
from ..package_versions import package_versions
from ..faults import unit_written
from ..results import write_tables
from ..results.cell import MANIFEST, cell_summary, seal
from ..methods import make_method
from ..methods.registry import UnknownMethod, check_method_args, method_source, resolve
from ..parts.catalog import SPLIT_NAMES, Catalog
from ..tasks import TASKS
from ..errors import ConfigError
from .locked_tier import TierAccess, check_access
from .protocol import episode_seed, run_episode
from .results_store import ResultsError, ResultsStore, to_plain, write_atomic

RECORDING_FILE = "recording.json"  # in a results folder: where its Rerun recording was written


def recording_of(run: Path) -> Path:
    """The .rrd of a run: `run` itself when it is a recording, else the one its results folder
    names (evaluate --rerun), else the folder's only .rrd; a clear error otherwise."""
    run = Path(run)
    if run.is_file():
        if run.suffix != ".rrd":
            raise ResultsError(f"{run} is not a Rerun recording (.rrd)")
        return run
    if not run.is_dir():
        raise ResultsError(f"{run} does not exist: give a results folder (evaluate --out) or an .rrd file")
    named = run / RECORDING_FILE
    if named.exists():
        path = Path(json.loads(named.read_text())["path"])
        if path.is_file():
            return path
        raise ResultsError(f"{run} was recorded to {path}, which no longer exists")
    found = sorted(run.glob("*.rrd"))
    if len(found) == 1:
        return found[0]
    raise ResultsError(f"{run} has no Rerun recording: run `a3d-bench evaluate ... --out {run} --rerun FILE.rrd`"
                       if not found else f"{run} holds several recordings ({', '.join(p.name for p in found)}): "
                       f"name one")


@dataclass(frozen=True)
class EvalConfig:
    task: str
    method: str
    split: str = "train"
    episodes: int = 100
    rounds: int = 3
    seed: int = 0
    method_kwargs: dict = field(default_factory=dict)
    task_overrides: dict = field(default_factory=dict)

    def __post_init__(self):
        if self.task not in TASKS:
            raise ConfigError(f"unknown task {self.task!r}; valid: {', '.join(TASKS)}")
        try:
            resolve(self.method)  # a registered name, an entry point or module:Class (imported here)
        except UnknownMethod as e:
            raise ConfigError(str(e)) from None
        if self.split not in SPLIT_NAMES:
            raise ConfigError(f"unknown split {self.split!r}; valid: {', '.join(SPLIT_NAMES)}")
        check_method_args(self.method, self.method_kwargs)
        if self.episodes < 1 or self.rounds < 1:
            raise ConfigError(f"episodes and rounds must be >= 1, got {self.episodes} and {self.rounds}")
        if self.seed < 0:  # the env's and the methods' generators take non-negative seeds only
            raise ConfigError(f"seed must be >= 0, got {self.seed}")


class EvaluationInterrupted(RuntimeError):
    """Ctrl-C during an evaluation; the message says what is stored and how to resume."""


class EndpointUnreachable(ResultsError):
    """Every attempt of a run failed for transport reasons (SupportMethod.transport_reasons): no
    success rate is written, and the stored episodes (transport failures only) are removed so that a
    resume once the endpoint answers runs them for real."""


class _GracefulInterrupt:
    """Ctrl-C stops the evaluation after the episode in flight (a KeyboardInterrupt raised inside a
    SAPIEN call can surface as a misleading TypeError from its bindings, measured); a second Ctrl-C
    stops at once. Installed only in the main thread and only where SIGINT is not ignored (a
    shell's background job keeps ignoring it)."""

    def __init__(self):
        self.requested = False
        self._previous = None
        if threading.current_thread() is threading.main_thread() and \
                signal.getsignal(signal.SIGINT) is not signal.SIG_IGN:
            self._previous = signal.signal(signal.SIGINT, self._on_sigint)

    def _on_sigint(self, signum, frame):
        if self.requested:
            raise KeyboardInterrupt
        self.requested = True

    def restore(self) -> None:
        if self._previous is not None:
            signal.signal(signal.SIGINT, self._previous)
            self._previous = None


def _check_recording_target(rerun: Path, resume: bool, overwrite: bool) -> None:
    """An existing recording is appended to (resume) or replaced (overwrite), never silently
    replaced; the folder it goes to must be writable."""
    if rerun.exists() and not (resume or overwrite):
        raise ResultsError(f"the Rerun recording {rerun} exists: pass --resume to add this run's episodes to it, "
                           f"--overwrite to replace it, or choose another --rerun file")
    if rerun.exists() and rerun.is_dir():
        raise ResultsError(f"--rerun {rerun} is a folder: give a file name ending in .rrd")
    parent = rerun.parent
    while not parent.exists() and parent != parent.parent:
        parent = parent.parent
    if not parent.is_dir() or not os.access(parent, os.W_OK):
        raise ResultsError(f"cannot write the Rerun recording {rerun}: {parent} is not writable")


def evaluate(cfg: EvalConfig, out: Path | None = None, rerun: Path | None = None, progress: bool = True,
             catalog: Catalog | None = None, resume: bool = False, overwrite: bool = False,
             on_episode=None, backend: str = "local", ray_options=None, ray_pools=None,
             tier_access: TierAccess | None = None, video: Path | None = None) -> dict:
    """Run the evaluation. With `out`, every finished episode is stored as it ends
    (eval/results_store.py): `resume=True` continues a killed or interrupted run and ends with the
    tables of an uninterrupted one; an existing folder is refused unless resumed or `overwrite`.
    `on_episode(done, total, successes, stored)` is called after each episode (stored: read back
    from an earlier run rather than run now), e.g. to report progress from another process.
    `backend` "ray" runs the episodes on Ray actors (`ray_options`: scale.ray_backend.RayOptions)
    and stores them here as they return: the same tables as the local backend; `ray_pools`
    (scale.ray_backend.RayPools) lends the actors of an enclosing run instead of starting new ones.
    The test tier is refused without `tier_access` (eval/locked_tier.py: a final run's leave, or the
    re-run of a stored cell with its own method), before anything is built or written.
    `video` (a folder): every episode run now is filmed by ManiSkill's RecordEpisode at the control
    rate (approach, operation, back-off of each attempt), one VIDEO/N.mp4 per episode in the order
    they run; the physics and the results are the same as without it."""
    from ..scale.ray_backend import check_backend

    check_access(cfg.split, cfg.method, tier_access)
    check_backend(backend)
    if backend == "ray":
        from ..scale.ray_backend import RayOptions, require_ray

        require_ray()
        ray_options = ray_options or RayOptions()
        if rerun is not None or video is not None:
            raise ConfigError("--rerun and --video record on the driver's own env: use --backend local to record")
    env = _make_env(cfg, catalog, video)
    u = env.unwrapped
    try:
        method = make_method(cfg.method, **cfg.method_kwargs)
        method.bind(cfg.task)
        identity = cell_identity(cfg, u, method)
        if rerun is not None:  # before the results folder is made: a refused recording leaves nothing behind
            _check_recording_target(Path(rerun), resume, overwrite)
        store = None
        if out is not None:
            store = ResultsStore(Path(out), _stored_config(cfg, u, identity, tier_access), identity, resume=resume,
                                 overwrite=overwrite)
        recorder = _open_recorder(rerun, resume, store)
    except BaseException:
        env.close()
        raise
    stored = store.done() if store is not None else {}
    total = cfg.rounds * cfg.episodes
    bar = tqdm(total=total, desc=f"{cfg.method} on {cfg.task}/{cfg.split}", disable=not progress, unit="ep")
    interrupts = _GracefulInterrupt()  # a first Ctrl-C finishes the episode in flight
    try:
        remote = {}
        if backend == "ray":  # run what is missing on the actors first; the loop then reads it back
            remote = _run_on_ray(cfg, ray_options, stored, store, bar, on_episode, len(stored), ray_pools)
        ep_rows, at_rows = _episode_loop(cfg, env, method, store, {**stored, **remote}, set(stored), recorder, bar,
                                         on_episode, backend, interrupts)
    except KeyboardInterrupt:
        where = (f"{len(store.done())} of {total} episodes are stored in {out}; resume with the same command "
                 f"and --resume") if store is not None else "nothing was stored (no --out)"
        raise EvaluationInterrupted(f"interrupted: {where}") from None
    finally:
        interrupts.restore()
        bar.close()
        env.close()
        if recorder is not None:
            from ..viz.rerun_log import RecordingError

            try:
                recorder.close()
            except RecordingError as e:  # the results are stored; the recording's parts are kept and named
                raise ResultsError(str(e)) from None
    return _finish(method, cfg, ep_rows, at_rows, identity, store)


def _make_env(cfg: EvalConfig, catalog, video: Path | None):
    """The task's env; with `video`, wrapped in ManiSkill's RecordEpisode at the control rate."""
    env = make_env(cfg.task, cfg.split, cfg.task_overrides, catalog,
                   **({"render_mode": "rgb_array"} if video is not None else {}))
    if video is not None:
        from mani_skill.utils.wrappers import RecordEpisode

        env = RecordEpisode(env, str(video), save_video=True, save_trajectory=False, render_substeps=True,
                            video_fps=env.unwrapped.cfg.control_freq, info_on_video=False)
    return env


def cell_identity(cfg: EvalConfig, u, method) -> dict:
    """The identity a cell stores (config.json `identity`), as it reads back from the file: the one
    place it is written; provenance.CELL declares how readers compare it."""
    identity = {"eval": asdict(cfg), "task_config": u.cfg.to_dict(), "method_config": method.identity(cfg.task),
                "catalog_version": u.catalog.catalog_version,
                "catalog_digest": u.catalog.task_digest(cfg.task), "a3d_bench_version": __version__,
                "benchmark_version": benchmark_version(cfg.task)}
    source = method_source(cfg.method)
    if source:  # a method from outside the package: its import path, distribution and version
        identity["method_source"] = source
    return json.loads(json.dumps(identity, default=str))


def _stored_config(cfg: EvalConfig, u, identity: dict, tier_access: TierAccess | None) -> dict:
    """config.json: the identity, and beside it what is recorded but never compared (the packages,
    the seeds, a final run's id, a drawn catalog's variant seed)."""
    seeds = [episode_seed(cfg.seed, r, i) for r in range(cfg.rounds) for i in range(cfg.episodes)]
    final = {"final_run": tier_access.run_id} if tier_access is not None and tier_access.kind == "final" else {}
    # a catalog of drawn variants also names its seed (the digest already pins its content)
    drawn = {} if u.catalog.variant_seed is None else {"catalog_variant_seed": u.catalog.variant_seed}
    return {**identity, "environment": package_versions(), "seeds": seeds, **final, **drawn}


def _open_recorder(rerun: Path | None, resume: bool, store):
    """The Rerun recorder of `--rerun FILE` (None without it), named in the results folder for `view`."""
    if rerun is None:
        return None
    from ..viz.rerun_log import EpisodeRecorder

    try:
        recorder = EpisodeRecorder(rerun, append=resume)
    except Exception as e:  # noqa: BLE001 - any failure to open the recording, before any episode
        raise ResultsError(f"cannot write the Rerun recording {rerun}: {e}") from e
    if store is not None:  # `a3d-bench view OUT` finds it here
        write_atomic(store.out / RECORDING_FILE, json.dumps({"path": str(Path(rerun).resolve())}))
    return recorder


def _episode_loop(cfg: EvalConfig, env, method, store, ready: dict, stored: set, recorder, bar, on_episode,
                  backend: str, interrupts) -> tuple[list, list]:
    """Every episode in order: read back where `ready` holds it (stored earlier, or run on Ray), else
    run now and stored as it ends; stops (KeyboardInterrupt) after the episode in flight when
    `interrupts` (_GracefulInterrupt) has seen a Ctrl-C."""
    ep_rows, at_rows = [], []
    total = cfg.rounds * cfg.episodes
    successes, done, written = 0, 0, 0
    for r in range(cfg.rounds):
        for i in range(cfg.episodes):
            if (r, i) in ready:
                entry = ready[(r, i)]
            else:
                entry, rec = episode_entry(env, method, cfg.seed, r, i)
                if store is not None:
                    store.write_episode(r, i, entry["episode"], entry["attempts"])
                    written += 1
                    unit_written(len(stored) + written)
                if recorder is not None:
                    for a in rec.attempts:
                        recorder.attempt(r * cfg.episodes + i, a, rec.assembly)
            ep_rows.append(entry["episode"])
            at_rows.extend(entry["attempts"])
            successes += entry["episode"]["success"]
            done += 1
            if backend == "local":
                bar.update(1)
                if on_episode is not None:
                    on_episode(done, total, successes, (r, i) in stored)
            bar.set_postfix(success=f"{successes / done:.2f}")
            if interrupts.requested:
                raise KeyboardInterrupt
    return ep_rows, at_rows


def _finish(method, cfg: EvalConfig, ep_rows: list, at_rows: list, identity: dict, store) -> dict:
    """The tables and the summary from the rows; stored and sealed when there is a results folder."""
    _check_reached(method, cfg, at_rows, store)
    episodes, attempts = pd.DataFrame(ep_rows), pd.DataFrame(at_rows)
    summary = cell_summary(episodes, attempts, identity)
    if store is not None:  # the manifest goes first and comes back last: a cell is sealed only when whole
        (store.out / MANIFEST).unlink(missing_ok=True)
        write_tables(store.out, episodes, attempts)
        write_atomic(store.out / "summary.json", json.dumps(summary, indent=1))
        seal(store.out)
    return {"summary": summary, "episodes": episodes, "attempts": attempts}


def _run_on_ray(cfg: EvalConfig, opts, stored: dict, store, bar, on_episode, n_stored: int, pools=None) -> dict:
    """The episodes not in `stored`, run on Ray actors (those of `pools` when given, else a pool of
    this call's own); each stored (if `store`) as it returns."""
    from ..scale.ray_backend import pool_for

    todo = [(ray_evaluation_unit, cfg.method, dict(cfg.method_kwargs), cfg.seed, r, i)
            for r in range(cfg.rounds) for i in range(cfg.episodes) if (r, i) not in stored]
    got: dict = {}
    bar.update(n_stored)
    successes = sum(e["episode"]["success"] for e in stored.values())
    if not todo:
        return got
    with pool_for(opts, cfg.task, cfg.split, cfg.task_overrides, pools) as pool:
        for (r, i), entry in pool.map_unordered(todo):
            if store is not None:
                store.write_episode(r, i, entry["episode"], entry["attempts"])
                unit_written(len(got) + 1)
            got[(r, i)] = entry
            successes += entry["episode"]["success"]
            n = n_stored + len(got)
            bar.update(1)
            bar.set_postfix(success=f"{successes / n:.2f}")
            if on_episode is not None:
                on_episode(n, cfg.rounds * cfg.episodes, successes, False)
    return got


def _check_reached(method, cfg: EvalConfig, attempt_rows: list[dict], store) -> None:
    """Raise EndpointUnreachable when every attempt failed for one of the method's transport reasons."""
    reasons = method.transport_reasons
    if not reasons or not attempt_rows or any(a.get("reason") not in reasons for a in attempt_rows):
        return
    seen = sorted({a["reason"] for a in attempt_rows})
    removed = ""
    if store is not None:
        store.discard_episodes()
        removed = f"; the {len(attempt_rows)} failed attempts were not kept as results"
    raise EndpointUnreachable(f"every attempt of {cfg.method} on {cfg.task}/{cfg.split} failed to reach "
                              f"{method.transport_target() or 'its endpoint'} ({', '.join(seen)}): this is no success "
                              f"rate{removed}. Check the endpoint (docs/methods.md) and run again")


def ray_evaluation_unit(env, method, base_seed: int, r: int, i: int):
    """One evaluation episode as a Ray actor runs it (scale/ray_backend.EpisodeRunner.run_unit)."""
    entry, _ = episode_entry(env, method, base_seed, r, i)
    return (r, i), entry


def episode_entry(env, method, base_seed: int, r: int, i: int):
    """Run episode i of round r; (its stored form: episode row + attempt rows as plain JSON data,
    the EpisodeRecord). The one unit of work of an evaluation, on any backend."""
    rec = run_episode(env, method, episode_seed(base_seed, r, i))
    a_rows = [{"round": r, "episode": i, "assembly": rec.assembly, "furniture_type": rec.furniture_type, **a.row()}
              for a in rec.attempts]
    entry = json.loads(json.dumps({"episode": {"round": r, "episode": i, **rec.row()}, "attempts": a_rows},
                                  default=to_plain))
    return entry, rec


def format_summary(s: dict) -> str:
    return (f"{s['method']} on {s['task']}/{s['split']}: success {100 * s['success_mean']:.1f} % "
            f"+- {100 * s['success_std']:.1f} over {s['rounds']} round(s) x {s['episodes'] // s['rounds']} episodes; "
            f"first attempt {100 * s['first_attempt_success']:.1f} %; mean attempts {s['mean_attempts']:.2f}; "
            f"median base motion {s['median_max_translation_cm']:.2f} cm / {s['median_max_rotation_deg']:.2f} deg")
