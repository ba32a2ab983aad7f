"""`a3d-bench generate` and `a3d-bench dataset ...`: the versioned HDF5 interaction dataset."""
from __future__ import annotations

import json
from pathlib import Path
from typing import Optional

import typer

from .common import address_opt, backend_opt, cpus_opt, fail, parse_pairs, ray_options, threads_opt


def generate(
    task: str = typer.Option(..., "--task", "-t", help="screw | push | pull | pickup"),
    split: str = typer.Option("train", "--split", "-s", help="the tier the data comes from: train (training data "
                              "comes from train; test is refused)"),
    samples: int = typer.Option(1000, help="support attempts (rows) in the dataset"),
    sampler: str = typer.Option("hybrid", help="random | heuristic | hybrid | oracle | method:NAME"),
    random_weight: float = typer.Option(0.5, help="hybrid: probability of the random sampler per attempt"),
    side_weight: float = typer.Option(0.0, help="hybrid: probability of the side sampler (blocks from the side) per "
                                                "attempt; the heuristic gets the rest"),
    random_max_tilt: Optional[float] = typer.Option(None, help="hybrid: the random source's largest angle (deg) "
                                                    "between a support's direction and the surface normal "
                                                    "(default: the random baseline's max_tilt)"),
    face_weight: float = typer.Option(0.0, help="hybrid: probability of the face sampler (anywhere on the face the "
                                                "operation loads) per attempt; the heuristic gets the rest"),
    face_top_band: float = typer.Option(0.0, help="hybrid, push / pull: the face sampler also covers the top's band "
                                                  "behind the loaded edge, this fraction of the base's extent deep "
                                                  "(0: the face alone, as datasets <= 4.0.0)"),
    workers: int = typer.Option(1, help="worker processes, each with its own env"),
    seed: int = typer.Option(0, help="dataset seed (episode i uses env seed 1e9+seed*1000003+i, disjoint from evaluation seeds)"),
    out: Path = typer.Option(Path("datasets"), help="datasets root: OUT/NAME/VERSION/"),
    name: str = typer.Option("", help="dataset name (default a3d-TASK-SPLIT)"),
    version: str = typer.Option("1.0.0", help="dataset version X.Y.Z"),
    set_: list[str] = typer.Option([], "--set", help="task config override key=value (repeatable)"),
    backend: str = backend_opt(),
    address: Optional[str] = address_opt(),
    cpus_per_worker: float = cpus_opt(),
    torch_threads: int = threads_opt(),
    quiet: bool = typer.Option(False, help="no progress bar"),
) -> None:
    """Generate (or resume) the versioned HDF5 interaction dataset with the multi-attempt protocol."""
    from ..workflows.generate import GenerateConfig, generate as run_generate
    from ..data.schema import DatasetError
    from ..scale.ray_backend import BackendError

    opts = ray_options(backend, address, workers, cpus_per_worker, torch_threads)
    try:
        cfg = GenerateConfig(task, split, samples, sampler, random_weight, workers, seed, name, version, str(out),
                             parse_pairs(set_, "--set"), side_weight,
                             **({} if random_max_tilt is None else {"random_max_tilt": random_max_tilt}),
                             face_weight=face_weight, face_top_band=face_top_band)
        d = run_generate(cfg, progress=not quiet, backend=backend, ray_options=opts)
        man = json.loads((d / "manifest.json").read_text())
    except (DatasetError, BackendError) as e:
        fail(str(e))
    typer.echo(f"{d}: {man['samples']} samples in {man['episodes']} episodes; {man['successes']} successful "
               f"attempts: {man['success_ratio']:.2f} of the samples, {man['successes'] / max(1, man['episodes']):.2f} "
               f"of the episodes solved (the progress bar's `solved`); {man['bytes_per_sample'] / 1e3:.1f} kB/sample")


def dataset_list(root: Path = typer.Option(Path("datasets"), help="datasets root")) -> None:
    """List datasets (name, version, task, split, samples) under ROOT."""
    from ..data.store import list_datasets

    rows = list_datasets(root)
    if not rows:
        typer.echo(f"no datasets under {root}")
    for r in rows:
        where = r["path"] if r["has_data"] else (f"{r['path']}  [card only: no data.h5; rebuild with the command "
                                                 f"in {r['path']}/README.md]")
        typer.echo(f"{r['name']:28s} {r['version']:8s} {r['task']:7s} {r['split']:5s} {r['samples']:7d} samples  "
                   f"success {r['success_ratio']:.2f}  schema {r['schema_version']}  {where}")


def dataset_info(path: Path) -> None:
    """Print a dataset's manifest; exit 1 with a warning when the data file differs from it."""
    from ..data.schema import DatasetError
    from ..data.store import read_manifest, resolve
    from ..digest import sha256_file

    try:
        man = read_manifest(path)
        typer.echo(json.dumps(man, indent=1, sort_keys=True))
        digest = sha256_file(resolve(path) / "data.h5")
    except DatasetError as e:
        fail(str(e))
    if digest != man["sha256"]:
        typer.secho(f"warning: data.h5 has sha256 {digest[:12]}, the manifest says {man['sha256'][:12]}: the file "
                    f"is damaged or was changed; run `a3d-bench dataset validate {path}`", fg="yellow", err=True)
        raise typer.Exit(1)


def dataset_check_rebuild(path: Path = typer.Argument(..., help="a dataset's folder (its manifest.json suffices)"),
                          episodes: int = typer.Option(5, help="how many of its first episodes to rebuild"),
                          workers: int = typer.Option(1, help="worker processes")) -> None:
    """Rebuild a dataset's first episodes on this install and compare them, episode by episode, with
    the digests its manifest lists (exit 1 on a difference, naming the first episodes that differ)."""
    from ..data.schema import DatasetError
    from ..workflows.rebuild_check import check_rebuild, format_check

    try:
        result = check_rebuild(path, episodes, workers)
    except DatasetError as e:
        fail(str(e))
    typer.echo(format_check(result))
    if not result["matches"]:
        raise typer.Exit(1)


def dataset_validate(path: Path) -> None:
    """Check schema, shapes, dtypes, NaNs, the file hash and the context references."""
    from ..data.schema import DatasetError
    from ..data.store import validate

    try:
        problems = validate(path)
    except DatasetError as e:
        fail(str(e))
    for p in problems:
        typer.secho(f"INVALID {p}", fg="red", err=True)
    if problems:
        raise typer.Exit(1)
    typer.echo(f"ok: {path} is a valid dataset")
