"""`a3d-bench generate`: the versioned HDF5 interaction dataset, sharded over workers, crash-safe.

Episodes are numbered 0, 1, 2, ...; episode i uses env seed `seeds.dataset_seed(seed, i)` = `1e9 + seed * 1_000_003 + i` (the 1e9
offset keeps dataset episodes disjoint from evaluation seeds, which start at 0) and runs the
full multi-attempt protocol with the sampler, so later attempts carry real interaction context.
Worker w of W runs episodes w, w + W, ... and writes each finished episode as its own chunk
file (temp file + fsync + rename), named with its sample and success counts. A killed run
(even kill -9) loses at most the episodes in flight; re-running the same command skips the
chunks that exist. The final file takes episodes in index order until it has exactly `samples`
rows, so it is identical to an uninterrupted run with the same seed, whatever the workers did.

Layout: DIR/NAME/VERSION/{data.h5, manifest.json, README.md, generate-config.json}
"""
from __future__ import annotations

import json
import multiprocessing as mp
import re
import shutil
import time
from dataclasses import asdict, dataclass, field
from pathlib import Path

from tqdm.auto import tqdm

from ..provenance import DATASET
from ..seeds import DATASET_OFFSET, dataset_seed
from ..methods import list_methods, make_method
from ..methods.hybrid import check_weights
from ..methods.registry import UnknownMethod, resolve
from ..methods.random import DEFAULT_MAX_TILT
from ..eval.locked_tier import LOCKED_SPLIT
from ..parts.catalog import SPLIT_NAMES, Catalog
from ..tasks import TASKS
from ..data.chunks import FinishedPrefix, chunk_name, finished_chunks
from ..data.schema import DatasetError

SAMPLERS = ("random", "heuristic", "hybrid", "oracle")
DATASET_SEED_OFFSET = DATASET_OFFSET  # seeds.py: the dataset space, far above the evaluation seeds


@dataclass(frozen=True)
class GenerateConfig:
    task: str
    split: str = "train"
    samples: int = 1000
    sampler: str = "hybrid"
    random_weight: float = 0.5
    workers: int = 1
    seed: int = 0
    name: str = ""
    version: str = "1.0.0"
    out: str = "datasets"
    task_overrides: dict = field(default_factory=dict)
    side_weight: float = 0.0  # hybrid: probability of the side sampler per attempt (last: positional callers)
    random_max_tilt: float = DEFAULT_MAX_TILT  # hybrid: the random source's largest tilt from the normal (deg)
    face_weight: float = 0.0  # hybrid: probability of the face sampler (methods/face.py) per attempt
    face_top_band: float = 0.0  # hybrid: the face sampler's top band behind the loaded edge (push / pull)

    def __post_init__(self):
        if self.task not in TASKS:
            raise DatasetError(f"unknown task {self.task!r}; valid: {', '.join(TASKS)}")
        if self.split not in SPLIT_NAMES:
            raise DatasetError(f"unknown split {self.split!r}; valid: {', '.join(SPLIT_NAMES)}")
        if self.split == LOCKED_SPLIT:  # data from the test furniture would train on it
            raise DatasetError(f"generating a dataset on the {LOCKED_SPLIT} tier is refused: the test tier is locked "
                               f"(docs/protocol.md); datasets come from the train tier")
        if self.samples < 1 or self.workers < 1:
            raise DatasetError(f"samples and workers must be >= 1, got {self.samples} and {self.workers}")
        try:
            resolve(self.method_name)
        except UnknownMethod as e:
            raise DatasetError(f"unknown sampler {self.sampler!r}; valid: {', '.join(SAMPLERS)} or method:NAME "
                               f"with NAME one of {', '.join(list_methods())} or an import path ({e})") from None
        if not re.fullmatch(r"\d+\.\d+\.\d+", self.version):
            raise DatasetError(f"version must look like X.Y.Z, got {self.version!r}")
        try:
            check_weights(self.random_weight, self.side_weight, self.face_weight)
        except ValueError as e:
            raise DatasetError(str(e)) from None
        if self.side_weight and self.method_name != "hybrid":
            raise DatasetError(f"side_weight {self.side_weight} applies to the hybrid sampler only, not {self.sampler!r}")
        if self.face_weight and self.method_name != "hybrid":
            raise DatasetError(f"face_weight {self.face_weight} applies to the hybrid sampler only, not {self.sampler!r}")
        if not 0.0 <= self.face_top_band <= 1.0:
            raise DatasetError(f"face_top_band must be in [0, 1] (a fraction of the base's extent), got "
                               f"{self.face_top_band}")
        if self.face_top_band and not self.face_weight:
            raise DatasetError(f"face_top_band {self.face_top_band} shapes the face sampler: give it a face_weight > 0")
        if self.face_top_band and self.task not in ("push", "pull"):
            raise DatasetError(f"face_top_band applies to push and pull (a band behind the edge the tool drags "
                               f"toward), not {self.task!r}")
        if not 0.0 <= self.random_max_tilt <= 90.0:
            raise DatasetError(f"random_max_tilt must be in [0, 90] deg, got {self.random_max_tilt}")
        if self.random_max_tilt != DEFAULT_MAX_TILT and self.method_name != "hybrid":
            raise DatasetError(f"random_max_tilt {self.random_max_tilt} applies to the hybrid sampler only, not "
                               f"{self.sampler!r} (the random method takes --method-arg max_tilt=...)")
        from ..errors import ConfigError
        from ..tasks.defaults import TASK_DEFAULTS

        try:
            TASK_DEFAULTS[self.task].config.with_(**self.task_overrides)
        except ConfigError as e:
            raise DatasetError(f"bad task override (--set): {e}") from e

    @property
    def method_name(self) -> str:
        return self.sampler.split(":", 1)[1] if self.sampler.startswith("method:") else self.sampler

    @property
    def dataset_name(self) -> str:
        return self.name or f"a3d-{self.task}-{self.split}"

    @property
    def dataset_dir(self) -> Path:
        return Path(self.out) / self.dataset_name / self.version

    @property
    def sampler_kwargs(self) -> dict:
        """The sampler's constructor arguments: `make_method(cfg.method_name, **cfg.sampler_kwargs)`."""
        kwargs = {"seed": self.seed}
        if self.method_name == "hybrid":
            kwargs.update(random_weight=self.random_weight, side_weight=self.side_weight,
                          random_max_tilt=self.random_max_tilt, face_weight=self.face_weight)
            if self.face_top_band:
                kwargs["face_top_band"] = self.face_top_band
        return kwargs

    def episode_seed(self, i: int) -> int:
        return dataset_seed(self.seed, i)

    def identity(self) -> dict:
        """What must match for a re-run to resume (workers and output root may differ). It holds the
        resolved task config, so a change of a task default (v0.2 posed the tool arm) is a new
        dataset, not a resume that mixes two scenes."""
        from ..tasks.defaults import TASK_DEFAULTS

        d = asdict(self)
        d.pop("workers")
        d.pop("out")
        d = DATASET.written(d)  # the settings added after published sets, left out at their defaults
        d["task_config"] = TASK_DEFAULTS[self.task].config.with_(**self.task_overrides).to_dict()
        d["catalog_digest"] = Catalog.load().task_digest(self.task)  # other furniture: another dataset
        return d


def episode_rows(env, method, cfg: GenerateConfig, i: int) -> tuple[list[dict], bool]:
    """Run dataset episode i: (its schema rows, whether it succeeded). The one unit of work of a
    generation, on any backend. An episode whose start scene shows no pixel of a part to any camera
    (e.g. the tool arm in front of a closed drawer's box) has no observation to learn from: it gives
    no rows (a chunk of 0 rows, so a resume knows it is done) and the dataset records its index
    (`skipped_episodes`); the same seed skips it on every install and backend."""
    from ..eval.protocol import run_episode
    from ..data.samples import attempt_row
    from ..tasks.observation import PartNotVisible

    u = env.unwrapped
    try:
        rec = run_episode(env, method, cfg.episode_seed(i))
    except PartNotVisible:
        return [], False
    return [attempt_row(rec, a, i, a.source, u.cfg.points_per_part, u.cfg) for a in rec.attempts], rec.success


def ray_generation_unit(env, method, cfg_dict: dict, i: int):
    """One dataset episode as a Ray actor runs it: its rows encoded as a chunk (the driver writes it)."""
    from ..data.samples import encode_chunk

    cfg = GenerateConfig(**cfg_dict)
    rows, success = episode_rows(env, method, cfg, i)
    return i, (encode_chunk(rows, env.unwrapped.cfg.points_per_part), len(rows), success)


def _worker(cfg_dict: dict, worker: int, n_workers: int, chunk_dir: str) -> None:
    from ..tasks.make import make_env
    from ..faults import unit_written
    from ..scale.worker_setup import init_worker
    from ..data.samples import write_chunk

    init_worker()  # one core; a killed driver leaves no orphan generating on, its chunks resume the next run
    cfg = GenerateConfig(**cfg_dict)
    chunk_dir = Path(chunk_dir)
    env = make_env(cfg.task, cfg.split, cfg.task_overrides)
    u = env.unwrapped
    method = make_method(cfg.method_name, **cfg.sampler_kwargs)
    method.bind(cfg.task)
    prefix = FinishedPrefix(cfg.samples)
    try:
        i = worker
        while True:
            done = finished_chunks(chunk_dir)
            if prefix.enough(done):
                return
            if i not in done:
                rows, success = episode_rows(env, method, cfg, i)
                write_chunk(chunk_dir / chunk_name(i, len(rows), success), rows, u.cfg.points_per_part)
                unit_written(len(finished_chunks(chunk_dir)))
            i += n_workers
    finally:
        env.close()


def generate(cfg: GenerateConfig, progress: bool = True, backend: str = "local", ray_options=None) -> Path:
    """Generate (or resume, or recognise as complete) the dataset; returns its folder. `backend`
    "ray" runs the episodes on Ray actors (`ray_options`: scale.ray_backend.RayOptions; its
    `workers` replaces cfg.workers) and writes their chunks here: the same files and sha256."""
    from ..scale.ray_backend import check_backend
    from ..data.store import finalize, read_manifest

    check_backend(backend)
    if backend == "ray":
        from ..scale.ray_backend import RayOptions, require_ray

        require_ray()  # before anything is written
        ray_options = ray_options or RayOptions(workers=cfg.workers)

    d = cfg.dataset_dir
    d.mkdir(parents=True, exist_ok=True)
    cfg_path = d / "generate-config.json"
    ident = cfg.identity()  # once: it loads the catalog for its digest
    if cfg_path.exists():
        old = json.loads(cfg_path.read_text())
        if old != ident:
            diff = sorted(k for k in set(old) | set(ident) if old.get(k) != ident.get(k))
            raise DatasetError(f"{d} was generated with a different config (differs in {diff}); "
                               f"choose another --name or --version")
    else:
        cfg_path.write_text(json.dumps(ident, indent=1, sort_keys=True))
    if (d / "data.h5").exists() and (d / "manifest.json").exists():
        read_manifest(d)  # validates
        return d
    chunk_dir = d / "chunks"
    chunk_dir.mkdir(exist_ok=True)
    for tmp in chunk_dir.glob("*.tmp"):  # a write that was in flight when the last run died
        tmp.unlink()
    if backend == "ray":
        _generate_on_ray(cfg, chunk_dir, ray_options, progress)
    else:
        _generate_local(cfg, chunk_dir, progress)
    finalize(cfg, chunk_dir)
    shutil.rmtree(chunk_dir)
    return d


def _generate_on_ray(cfg: GenerateConfig, chunk_dir: Path, opts, progress: bool) -> None:
    """Episodes 0, 1, 2, ... not yet in chunk_dir go to the Ray actors, in index order, until the
    finished prefix holds cfg.samples rows. Each actor encodes its episode's chunk; the driver
    only writes the bytes (atomically), so its share of the cores stays small."""
    from ..faults import unit_written
    from ..scale.ray_backend import pool_for
    from ..data.samples import write_chunk_bytes

    done = finished_chunks(chunk_dir)
    prefix = FinishedPrefix(cfg.samples)

    def units():
        i = 0
        while not prefix.enough(done):
            if i not in done:
                yield (ray_generation_unit, cfg.method_name, cfg.sampler_kwargs, asdict(cfg), i)
            i += 1

    bar = tqdm(total=cfg.samples, desc=f"generate {cfg.dataset_name} {cfg.version} (ray)", unit="sample",
               disable=not progress)
    t0, start_n, written = time.time(), None, 0
    try:
        with pool_for(opts, cfg.task, cfg.split, cfg.task_overrides) as pool:
            for i, (data, n_rows, success) in pool.map_unordered(units()):
                path = chunk_dir / chunk_name(i, n_rows, success)
                write_chunk_bytes(path, data)
                done[i] = (n_rows, int(success), path)
                written += 1
                unit_written(written)
                _update(bar, chunk_dir, cfg, t0, start_n, done)
                start_n = bar.n if start_n is None else start_n
    finally:
        bar.close()


def _generate_local(cfg: GenerateConfig, chunk_dir: Path, progress: bool) -> None:
    ctx = mp.get_context("spawn")
    procs = [ctx.Process(target=_worker, args=(asdict(cfg), w, cfg.workers, str(chunk_dir)), daemon=True)
             for w in range(cfg.workers)]
    for p in procs:
        p.start()
    bar = tqdm(total=cfg.samples, desc=f"generate {cfg.dataset_name} {cfg.version}", unit="sample",
               disable=not progress)
    t0, start_n = time.time(), None
    try:
        while any(p.is_alive() for p in procs):
            if any(p.exitcode not in (0, None) for p in procs):
                break  # a worker died: stop the others, report below
            _update(bar, chunk_dir, cfg, t0, start_n)
            start_n = bar.n if start_n is None else start_n
            time.sleep(0.5)
        _update(bar, chunk_dir, cfg, t0, start_n)
    finally:
        for p in procs:
            if p.is_alive():
                p.terminate()
        bar.close()
    bad = [p.exitcode for p in procs if p.exitcode not in (0, None)]
    if bad:
        raise DatasetError(f"a generation worker failed (exit codes {bad}); re-run the same command to resume")


def _update(bar, chunk_dir: Path, cfg: GenerateConfig, t0: float, start_n, done: dict | None = None) -> None:
    done = finished_chunks(chunk_dir) if done is None else done
    n = min(cfg.samples, sum(v[0] for v in done.values()))
    eps = max(1, len(done))
    bar.n = n
    rate = (n - (start_n or 0)) / max(time.time() - t0, 1e-9)
    # solved = the share of episodes that ended in a success (the summary gives it beside the per-sample ratio)
    bar.set_postfix(samples_per_s=f"{rate:.2f}", solved=f"{sum(v[1] for v in done.values()) / eps:.2f}")
    bar.refresh()
