"""The `a3d-bench` command line: a thin Typer layer over the library functions."""
from __future__ import annotations

import dataclasses
import json
from pathlib import Path
from typing import Optional

import typer

from .parts.spec import CatalogError

app = typer.Typer(help="a3d-bench: dual-arm assembly with adaptive support (A3D) — tasks, data, methods, reports.",
                  no_args_is_help=True, add_completion=False)
dataset_app = typer.Typer(help="List, inspect and validate generated HDF5 datasets.", no_args_is_help=True)
assets_app = typer.Typer(help="Build, verify, list, show and render the procedural part catalog.",
                         no_args_is_help=True)
app.add_typer(assets_app, name="assets")
app.add_typer(dataset_app, name="dataset")

ROOT_OPT = typer.Option(None, "--root", help="assets folder (default: the repository's assets/)")


def _backend_opt():
    return typer.Option("local", "--backend", help="local (worker processes here) | ray (Ray actors, this machine or "
                        "a cluster; the optional extra a3d-bench[ray])")


def _address_opt():
    return typer.Option(None, "--address", help="ray: an existing cluster's address (e.g. auto, host:6379, "
                        "ray://host:10001); default: start a local one")


def _cpus_opt():
    return typer.Option(1.0, "--cpus-per-worker", help="ray: Ray CPUs each worker reserves")


def _threads_opt():
    return typer.Option(1, "--torch-threads", help="ray: torch threads inside each worker")


def _ray_options(backend: str, address, workers: int, cpus: float, threads: int):
    """RayOptions for --backend ray (None for local); a bad backend or option exits 2 with its name."""
    from .scale.ray_backend import BackendError, RayOptions, check_backend

    try:
        check_backend(backend)
        if backend != "ray":
            if address is not None:
                _fail("--address is for --backend ray")
            return None
        return RayOptions(address=address, workers=workers, cpus_per_worker=cpus, torch_threads=threads)
    except BackendError as e:
        _fail(str(e))


def _fail(msg: str) -> None:
    typer.secho(f"error: {msg}", fg="red", err=True)
    raise typer.Exit(2)


def _catalog(root: Optional[Path]):
    from .parts.catalog import DEFAULT_ROOT, Catalog

    try:
        return Catalog.load(root or DEFAULT_ROOT)
    except CatalogError as e:
        _fail(str(e))


@app.command()
def doctor() -> None:
    """Check versions, the render device, the catalog and a tiny ManiSkill scene."""
    from .doctor import run_checks

    checks = run_checks()
    for c in checks:
        mark = typer.style("PASS", fg="green") if c.ok else typer.style("FAIL", fg="red")
        typer.echo(f"[{mark}] {c.name}: {c.detail}")
        if not c.ok and c.fix:
            typer.echo(f"       fix: {c.fix}")
    if not all(c.ok for c in checks):
        raise typer.Exit(1)


@assets_app.command("build")
def assets_build(root: Optional[Path] = ROOT_OPT) -> None:
    """Generate every part's meshes and catalog.json (deterministic: same code, same bytes)."""
    from .parts.catalog import DEFAULT_ROOT, build_catalog

    path = build_catalog(root or DEFAULT_ROOT)
    cat = _catalog(path.parent)
    typer.echo(f"wrote {path}: {len(cat.parts)} parts, {len(cat.assemblies)} assemblies, "
               f"{len(cat.furniture_types())} furniture types")


@assets_app.command("verify")
def assets_verify(root: Optional[Path] = ROOT_OPT) -> None:
    """Recompute every file's sha256 and name any that differ from the catalog."""
    cat = _catalog(root)
    problems = cat.verify()
    for p in problems:
        typer.secho(f"MISMATCH {p}", fg="red", err=True)
    if problems:
        raise typer.Exit(1)
    typer.echo(f"ok: {sum(len(f) for f in cat.files.values())} files match catalog {cat.catalog_version}")


@assets_app.command("list")
def assets_list(furniture_type: Optional[str] = typer.Option(None, "--type", help="only this furniture type"),
                root: Optional[Path] = ROOT_OPT) -> None:
    """List parts (id, furniture type, role, mass, dimensions)."""
    cat = _catalog(root)
    if furniture_type is not None and furniture_type not in cat.furniture_types():
        _fail(f"unknown furniture type {furniture_type!r}; valid: {', '.join(cat.furniture_types())}")
    for pid, p in sorted(cat.parts.items()):
        if furniture_type and p.furniture_type != furniture_type:
            continue
        dims = " x ".join(f"{d:.3f}" for d in (p.bounds()[1] - p.bounds()[0]))
        typer.echo(f"{pid:36s} {p.furniture_type:13s} {p.role:9s} {p.mass:7.3f} kg  {dims} m")


@assets_app.command("show")
def assets_show(part_id: str, root: Optional[Path] = ROOT_OPT) -> None:
    """Show one part's catalog entry (or an assembly's) as JSON."""
    cat = _catalog(root)
    doc = json.loads((cat.root / "catalog.json").read_text())
    entries = {e["id"]: e for e in doc["parts"]} | {a["id"]: a for a in doc["assemblies"]}
    if part_id not in entries:
        try:
            cat.part(part_id)
        except CatalogError as e:
            _fail(str(e))
    typer.echo(json.dumps(entries[part_id], indent=2, sort_keys=True))


@assets_app.command("render")
def assets_render(out: Path = typer.Option(Path("docs/catalog-contact-sheet.png"), help="PNG to write"),
                  size: int = typer.Option(160, help="pixels per part"), root: Optional[Path] = ROOT_OPT) -> None:
    """Render every part into one labelled contact sheet (PNG)."""
    from .envs.contact_sheet import contact_sheet

    typer.echo(f"wrote {contact_sheet(_catalog(root), out, size=size)}")


def _parse_pairs(pairs: list[str], what: str) -> dict:
    out = {}
    for p in pairs:
        if "=" not in p:
            _fail(f"{what} {p!r} must look like key=value")
        k, v = p.split("=", 1)
        try:
            out[k] = json.loads(v)
        except json.JSONDecodeError:
            out[k] = v
    return out


@app.command()
def evaluate(
    method: str = typer.Option(..., "--method", "-m", help="registered method (see `a3d-bench methods`)"),
    task: str = typer.Option("screw", "--task", "-t", help="screw | push | pull | pickup"),
    split: str = typer.Option("train", "--split", "-s", help="train | test (unseen furniture types)"),
    episodes: int = typer.Option(100, help="episodes per round"),
    rounds: int = typer.Option(3, help="rounds (success is reported as mean +- std over rounds)"),
    seed: int = typer.Option(0, help="base seed; episode seeds are derived from it and stored"),
    out: Optional[Path] = typer.Option(None, help="results folder (default runs/eval/TASK-SPLIT-METHOD)"),
    rerun: Optional[Path] = typer.Option(None, "--rerun", help="write a Rerun recording (.rrd) here"),
    set_: list[str] = typer.Option([], "--set", help="task config override key=value (repeatable)"),
    method_arg: list[str] = typer.Option([], "--method-arg", help="method option key=value (repeatable)"),
    resume: bool = typer.Option(False, "--resume", help="continue the run stored in --out (same config)"),
    overwrite: bool = typer.Option(False, "--overwrite", help="replace the results stored in --out"),
    backend: str = _backend_opt(),
    address: Optional[str] = _address_opt(),
    workers: int = typer.Option(2, help="ray: workers (actors, one env each); local runs in this process"),
    cpus_per_worker: float = _cpus_opt(),
    torch_threads: int = _threads_opt(),
    quiet: bool = typer.Option(False, help="no progress bar"),
) -> None:
    """Run the protocol for one method on one task and split; store results as each episode ends
    (crash-safe; --resume continues a killed run); print the summary."""
    from .eval.results_store import ResultsError
    from .eval.runner import EvalConfig, EvaluationInterrupted, evaluate as run_eval, format_summary
    from .methods.registry import MethodArgumentError, UnknownMethod
    from .scale.ray_backend import BackendError
    from .models.checkpoint import CheckpointError
    from .tasks.config import ConfigError

    opts = _ray_options(backend, address, workers, cpus_per_worker, torch_threads)
    try:
        cfg = EvalConfig(task, method, split, episodes, rounds, seed, _parse_pairs(method_arg, "--method-arg"),
                         _parse_pairs(set_, "--set"))
        out = out or Path("runs/eval") / f"{task}-{split}-{method}"
        res = run_eval(cfg, out=out, rerun=rerun, progress=not quiet, resume=resume, overwrite=overwrite,
                       backend=backend, ray_options=opts)
    except EvaluationInterrupted as e:
        typer.secho(str(e), fg="yellow", err=True)
        raise typer.Exit(130)
    except (ConfigError, CatalogError, UnknownMethod, MethodArgumentError, ResultsError, TypeError,
            CheckpointError, BackendError) as e:
        _fail(str(e))
    typer.echo(format_summary(res["summary"]))
    typer.echo(f"results: {out}")
    if rerun is not None:
        typer.echo(f"rerun recording: {rerun}  (open with `rerun {rerun}`)")


@app.command()
def view(run: Path = typer.Argument(..., help="a results folder (evaluate --out ... --rerun ...) or an .rrd file"),
         web: bool = typer.Option(False, "--web", help="serve the web viewer (http://localhost:9090) instead of "
                                  "opening the native one (for a machine without a display)"),
         bind: str = typer.Option("127.0.0.1", help="--web: the address the viewer listens on (default this "
                                  "machine only; 0.0.0.0 or :: serves every network interface)"),
         dry_run: bool = typer.Option(False, "--dry-run", help="print the viewer command instead of running it"),
         ) -> None:
    """Open a run's Rerun recording in the viewer (its default blueprint: scene with the affordance,
    before/after comparison, base displacement, status)."""
    import shutil
    import subprocess
    import sys

    from .eval.runner import recording_of
    from .eval.results_store import ResultsError

    try:
        rrd = recording_of(run)
    except ResultsError as e:
        _fail(str(e))
    viewer = Path(sys.executable).with_name("rerun")
    exe = str(viewer) if viewer.exists() else shutil.which("rerun")
    if exe is None:
        _fail("the Rerun viewer (`rerun`, installed with rerun-sdk) is not on PATH")
    import os

    if not web and not dry_run and not (os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY")):
        _fail(f"no display here for the native viewer (neither DISPLAY nor WAYLAND_DISPLAY is set): serve the web "
              f"viewer instead with `a3d-bench view {run} --web` and open http://localhost:9090 (over ssh: "
              f"forward port 9090, e.g. ssh -L 9090:localhost:9090 HOST)")
    cmd = [exe, *(["--serve-web", "--bind", bind] if web else []), str(rrd)]
    if dry_run:
        typer.echo(" ".join(cmd))
        return
    raise typer.Exit(subprocess.call(cmd))


@app.command()
def benchmark(
    out: Path = typer.Option(Path("runs/benchmark"), help="results root: one folder per cell, OUT/TASK-SPLIT-METHOD"),
    methods: str = typer.Option("paper", help="paper (the paper's seven rows) | all (every registered method) | "
                                "a comma list"),
    tasks: str = typer.Option("screw,push,pull,pickup", help="comma list of tasks"),
    splits: str = typer.Option("train,test", help="comma list of splits"),
    episodes: int = typer.Option(100, help="episodes per round and cell"),
    rounds: int = typer.Option(3, help="rounds per cell"),
    seed: int = typer.Option(0, help="base seed (the episode seeds of every cell derive from it)"),
    workers: int = typer.Option(2, help="cells run at once, one process and one core each"),
    method_arg: list[str] = typer.Option([], "--method-arg", help="METHOD:key=value for one method "
                                         "(repeatable), e.g. a3d:checkpoint=runs/a3d/model.pt"),
    retry_not_run: bool = typer.Option(False, "--retry-not-run", help="try cells marked 'not run' again"),
    rerun_stale: bool = typer.Option(False, "--rerun-stale", help="replace the results of stale cells (made with "
                                     "another checkpoint or config than would run now) by a fresh run; the old "
                                     "results move to OUT/.replaced/"),
    backend: str = typer.Option("local", "--backend", help="local (cells on --workers processes) | ray (each "
                                "cell's episodes on --workers Ray actors; the extra a3d-bench[ray])"),
    address: Optional[str] = _address_opt(),
    quiet: bool = typer.Option(False, help="no progress bars"),
) -> None:
    """Run the whole results table (methods x tasks x splits x rounds), resumable cell by cell, on
    `--workers` processes; then `a3d-bench report --runs OUT --paper` fills the paper's table."""
    from .eval.benchmark import BenchmarkConfig, format_cells, parse_methods, run_benchmark
    from .tasks.config import ConfigError

    kwargs: dict[str, dict] = {}
    for item in method_arg:
        if ":" not in item.split("=", 1)[0]:
            _fail(f"--method-arg {item!r} must look like METHOD:key=value (e.g. a3d:checkpoint=PATH)")
        m, pair = item.split(":", 1)
        kwargs.setdefault(m.strip(), {}).update(_parse_pairs([pair], "--method-arg"))
    split_list = lambda s: tuple(v.strip() for v in s.split(",") if v.strip())  # noqa: E731
    try:
        cfg = BenchmarkConfig(str(out), parse_methods(methods), split_list(tasks), split_list(splits), episodes,
                              rounds, seed, workers, kwargs, backend, address)
    except ConfigError as e:
        _fail(str(e))
    if backend == "ray":
        from .scale.ray_backend import BackendError, require_ray

        try:
            require_ray()
        except BackendError as e:
            _fail(str(e))
    df = run_benchmark(cfg, progress=not quiet, retry_not_run=retry_not_run, rerun_stale=rerun_stale)
    typer.echo(format_cells(df))
    if (df["state"] == "stale").any():
        typer.echo("stale cells were left as they are: --rerun-stale replaces them with a run of what is configured now")
    typer.echo(f"results: {out}; table: a3d-bench report --runs {out} --paper")
    if (df["state"] == "failed").any():
        raise typer.Exit(1)


@app.command()
def train(
    dataset: Path = typer.Option(..., "--dataset", "-d", help="dataset folder (datasets/NAME/VERSION)"),
    out: Path = typer.Option(..., "--out", "-o", help="run folder: last.pt, model.pt, curves.png, training.rrd"),
    method: str = typer.Option("a3d", "--method", help="the learned method to train: a3d | dp3"),
    steps: Optional[str] = typer.Option(None, help="a3d: updates per stage scoring,proposal,affordance (default "
                                        "1500,1500,1500); dp3: updates (default 3000)"),
    batch_size: int = typer.Option(64, help="batch size"),
    lr: Optional[float] = typer.Option(None, help="learning rate (default a3d: Adam 1e-3; dp3: AdamW 1e-4)"),
    seed: int = typer.Option(0, help="batch sampling and validation split seed"),
    threads: int = typer.Option(0, help="torch CPU threads (0 = torch's default)"),
    device: str = typer.Option("auto", help="where the networks train: auto (a GPU if torch sees one, else "
                               "the CPU) | cpu | cuda | cuda:N"),
    val_fraction: float = typer.Option(0.1, help="a3d: share of the dataset's episodes held out for validation "
                                       "(0 = train without validation, for a tiny dataset)"),
    augment_yaw: float = typer.Option(0.0, help="a3d: turn each training row about gravity by up to this many "
                                      "deg (0 = off; 180 = any yaw; docs/design.md 'Yaw augmentation')"),
    set_: list[str] = typer.Option([], "--set", help="A3D model config override key=value (repeatable)"),
    config: Optional[Path] = typer.Option(None, "--config", help="JSON file of A3D model config keys"),
    quiet: bool = typer.Option(False, help="no progress bar"),
) -> None:
    """Train A3D in the paper's order (scoring, proposal, affordance); resumes from OUT/last.pt."""
    from .data.schema import DatasetError
    from .models.config import A3DConfig, ConfigError, parse_overrides
    from .models.checkpoint import CheckpointError
    from .data.store import dataset_identity
    from .torch_device import check_device_name
    from .training.train import TrainConfig, train as run_train

    if bad_device := check_device_name(device):
        _fail(bad_device)
    if method == "dp3":
        if augment_yaw:
            _fail(f"--augment-yaw {augment_yaw} is an A3D training option; DP3 trains without it (pass 0 or leave it out)")
        if val_fraction != 0.1:
            _fail(f"--val-fraction {val_fraction} is an A3D training option; DP3 trains on every example (leave it out)")
        return _train_dp3(dataset, out, steps, batch_size, lr, seed, threads, device, set_, config, quiet)
    if method not in ("a3d", "a3d-no-topk", "a3d-no-adapt"):
        _fail(f"method {method!r} is not trainable here; valid: a3d (its ablations use the same checkpoint), dp3")
    defaults = {f.name: f.default for f in dataclasses.fields(TrainConfig)}  # one place for the recipe
    steps = steps or ",".join(str(s) for s in defaults["steps"])
    lr = defaults["lr"] if lr is None else lr
    try:
        ident = dataset_identity(dataset)
        keys = {"task": ident["task"]}
        if config is not None:
            keys.update(json.loads(config.read_text()))
        keys.update(parse_overrides(set_))
        mcfg = A3DConfig.from_dict(keys)
        tcfg = TrainConfig(str(dataset), str(out), tuple(int(s) for s in steps.split(",")), batch_size, lr,
                           seed=seed, threads=threads, augment_yaw=augment_yaw, device=device,
                           val_fraction=val_fraction)
        path = run_train(mcfg, tcfg, progress=not quiet)
    except (ConfigError, DatasetError, CheckpointError, ValueError) as e:
        _fail(str(e))
    metrics = json.loads((out / "metrics.json").read_text())
    for stage, v in metrics["val"].items():
        typer.echo(f"{stage:10s} validation " + ", ".join(f"{k} {x:.4f}" for k, x in v.items()))
    typer.echo(f"model: {path}\ncurves: {out / 'curves.png'}  (and {out / 'training.rrd'})")


def _train_dp3(dataset, out, steps, batch_size, lr, seed, threads, device, set_, config, quiet) -> None:
    from .data.schema import DatasetError
    from .models.config import parse_overrides
    from .models.dp3 import DP3Config, DP3ConfigError
    from .models.checkpoint import CheckpointError
    from .training.dp3_train import DP3TrainConfig, train_dp3
    from .data.store import dataset_identity

    try:
        keys = {"task": dataset_identity(dataset)["task"]}
        if config is not None:
            keys.update(json.loads(config.read_text()))
        keys.update(parse_overrides(set_))
        mcfg = DP3Config.from_dict(keys)
        if steps is not None and not steps.strip().isdigit():
            raise ValueError(f"--steps for dp3 is one number of updates, got {steps!r}")
        defaults = {f.name: f.default for f in dataclasses.fields(DP3TrainConfig)}
        tcfg = DP3TrainConfig(str(dataset), str(out), int(steps) if steps else defaults["steps"], batch_size,
                              defaults["lr"] if lr is None else lr, seed=seed, threads=threads, device=device)
        path = train_dp3(mcfg, tcfg, progress=not quiet)
    except (DP3ConfigError, DatasetError, CheckpointError, ValueError) as e:
        _fail(str(e))
    metrics = json.loads((out / "metrics.json").read_text())
    typer.echo(f"dp3 on {metrics['examples']} successful attempts; mean loss of the last 100 steps "
               f"{metrics['final_loss_mean_last_100']:.4f}")
    typer.echo(f"model: {path}\ncurves: {out / 'curves.png'}")


@app.command()
def adapt(
    checkpoint: Path = typer.Option(..., "--checkpoint", "-c", help="trained model.pt"),
    dataset: Path = typer.Option(..., "--dataset", "-d", help="the offline dataset it was trained on"),
    out: Path = typer.Option(..., "--out", "-o", help="run folder (resumes from OUT/last.pt)"),
    rounds: int = typer.Option(10, help="collect-then-update rounds"),
    episodes: int = typer.Option(4, help="protocol episodes collected per round"),
    updates: int = typer.Option(3, help="updates per network per round"),
    fresh_batch: int = typer.Option(32, help="fresh rows per mixed batch"),
    offline_batch: int = typer.Option(32, help="offline rows per mixed batch"),
    lr: float = typer.Option(1e-4, help="fine-tuning learning rate"),
    seed: int = typer.Option(0, help="adaptation seed (episode seeds are disjoint from evaluation and data)"),
    rebuilt_data: bool = typer.Option(False, "--rebuilt-data", help="accept a rebuild of the training data from "
                                      "its card (same name, version, size, catalog; another sha256)"),
    quiet: bool = typer.Option(False, help="no progress bar"),
) -> None:
    """Online adaptation: collect attempts with the model on the training split, fine-tune on
    mixed fresh + offline batches, repeat."""
    from .data.schema import DatasetError
    from .models.config import ConfigError
    from .workflows.adapt import AdaptConfig, adapt as run_adapt
    from .models.checkpoint import CheckpointError

    try:
        cfg = AdaptConfig(str(checkpoint), str(dataset), str(out), rounds, episodes, updates, fresh_batch,
                          offline_batch, lr, seed=seed, rebuilt_data=rebuilt_data)
        path = run_adapt(cfg, progress=not quiet)
    except (ConfigError, DatasetError, CheckpointError, CatalogError) as e:
        _fail(str(e))
    log = json.loads((out / "adapt.json").read_text())["rounds"]
    for r in log:
        typer.echo(f"round {r['round']}: success {r['success']:.2f} over {r['episodes']} episodes, "
                   f"{r['fresh_rows']} fresh rows")
    typer.echo(f"model: {path}")


@app.command()
def compare(runs: Path = typer.Option(..., "--runs", help="folder holding your evaluation result folders"),
            against: Path = typer.Option(Path("leaderboard/v0.3/cells"), "--against",
                                         help="the published cells to compare with"),
            methods: Optional[str] = typer.Option(None, help="published methods to compare with, comma list "
                                                  "(default: every published method of the same task and split)"),
            out: Optional[Path] = typer.Option(None, help="also write the comparison as Markdown here"),
            ) -> None:
    """Your cells beside the published ones of the same task and split, each difference paired by
    episode seed (exact McNemar); refuses cells run under another protocol, naming the fields."""
    from .compare import CompareError, compare as run_compare, to_markdown as compare_markdown
    from .significance import PairingError

    try:
        table = run_compare(runs, against, tuple(m.strip() for m in methods.split(",")) if methods else None)
    except (CompareError, PairingError) as e:
        _fail(str(e))
    md = compare_markdown(table)
    typer.echo(md)
    if out is not None:
        out.parent.mkdir(parents=True, exist_ok=True)
        out.write_text(md + "\n")
        typer.echo(f"wrote {out}")


@app.command()
def methods() -> None:
    """List the registered support methods (and those installed packages offer as entry points)."""
    from .methods import list_methods
    from .methods.registry import ENTRY_POINT_GROUP, entry_point_methods

    for m in list_methods():
        typer.echo(m)
    for m in entry_point_methods():
        if m not in list_methods():
            typer.echo(f"{m}  (entry point, group {ENTRY_POINT_GROUP})")


@app.command()
def tasks() -> None:
    """List the tasks, their env ids and their train/test furniture types."""
    from .tasks import TASKS

    cat = _catalog(None)
    for name, env_id in TASKS.items():
        sp = cat.splits[name]
        typer.echo(f"{name:7s} {env_id:15s} train: {', '.join(sp['train'])}; test: {', '.join(sp['test'])}")


def _paper_values_or_fail(runs: Path, warnings: list[str], stale: dict | None = None):
    from .report import ReportError, paper_values

    try:
        return paper_values(runs, warnings, stale)
    except ReportError as e:
        _fail(str(e))


@app.command()
def report(runs: Path = typer.Option(Path("runs/eval"), help="folder holding evaluation result folders"),
           out: Optional[Path] = typer.Option(None, help="write the table as Markdown here"),
           metric: str = typer.Option("success", help="success | first_attempt_success | mean_attempts | "
                                      "invalid_attempt_rate | median_max_translation_cm | median_max_rotation_deg"),
           paper: bool = typer.Option(False, "--paper", help="the paper's Table 1 layout: its seven method rows "
                                      "and eight columns always, cells without results written 'not run'"),
           publish: Optional[Path] = typer.Option(None, "--publish", help="also write the paper's table into this "
                                                  "folder: table1.md/.csv/.tex/.png, first_attempt.md, "
                                                  "mean_attempts.md, significance.md (e.g. leaderboard/v0.3)"),
           by_hidden: bool = typer.Option(False, "--by-hidden", help="instead of the table: success and "
                                          "first-attempt success per bin of each hidden parameter, per method "
                                          "and split, for every task in the results"),
           bins: int = typer.Option(3, help="--by-hidden: equal-width bins per range parameter"),
           significance: bool = typer.Option(False, "--significance", help="instead of the table: every cell's "
                                             "95 % Wilson interval and A3D against the heuristic and DP3 per "
                                             "column, paired by episode seed (exact McNemar)"),
           ) -> None:
    """Fill the paper-style results table (method x task x split success) from stored results."""
    from .report import TASK_ORDER, ReportError, results_table, to_markdown

    if by_hidden:
        from . import results
        from .hidden_breakdown import BreakdownError, breakdown
        from .hidden_breakdown import to_markdown as breakdown_markdown

        try:
            episodes, _ = results.load_many(runs)
            present = [t for t in TASK_ORDER if t in set(episodes["task"])]
            md = "\n\n".join(f"## {t}\n\n{breakdown_markdown(breakdown(episodes, t, bins))}" for t in present)
        except (results.ResultsFolderError, BreakdownError) as e:
            _fail(str(e))
        typer.echo(md)
        if out is not None:
            out.parent.mkdir(parents=True, exist_ok=True)
            out.write_text(md + "\n")
            typer.echo(f"wrote {out}")
        return
    warnings: list[str] = []
    if significance:
        from .report_formats import significance_markdown

        values = _paper_values_or_fail(runs, warnings)
        if values.success.isna().all().all():
            _fail(f"no summary.json found under {runs}; run `a3d-bench benchmark` or `a3d-bench evaluate` first")
        md = significance_markdown(values)
        for w in warnings:
            typer.secho(f"warning: {w}", fg="yellow", err=True)
        typer.echo(md)
        if out is not None:
            out.parent.mkdir(parents=True, exist_ok=True)
            out.write_text(md)
            typer.echo(f"wrote {out}")
        return
    from .eval.benchmark import stale_folders

    stale = stale_folders(runs)  # cells made with another revision / config than would run now
    for folder, why in stale.items():
        warnings.append(f"{folder} is stale ({why}); marked † in the table")
    if publish is not None:
        from .report_formats import publish as write_tables

        values = _paper_values_or_fail(runs, warnings, stale)
        if values.success.isna().all().all():
            _fail(f"no summary.json found under {runs}; run `a3d-bench benchmark` or `a3d-bench evaluate` first")
        for p in write_tables(values, publish):
            typer.echo(f"wrote {p}")
    try:
        table = results_table(runs, metric, warnings, paper=paper, stale=stale)
    except ReportError as e:
        _fail(str(e))
    for w in warnings:
        typer.secho(f"warning: {w}", fg="yellow", err=True)
    if table.empty:
        _fail(f"no summary.json found under {runs}; run `a3d-bench evaluate` first")
    md = to_markdown(table, metric)
    typer.echo(md)
    if out is not None:
        out.parent.mkdir(parents=True, exist_ok=True)
        out.write_text(md + "\n")
        typer.echo(f"wrote {out}")


@app.command()
def generate(
    task: str = typer.Option(..., "--task", "-t", help="screw | push | pull | pickup"),
    split: str = typer.Option("train", "--split", "-s", help="train | test"),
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
    workers: int = typer.Option(1, help="worker processes, each with its own env"),
    seed: int = typer.Option(0, help="dataset seed (episode i uses env seed 1e9+seed*1000003+i, disjoint from evaluation seeds)"),
    out: Path = typer.Option(Path("datasets"), help="datasets root: OUT/NAME/VERSION/"),
    name: str = typer.Option("", help="dataset name (default a3d-TASK-SPLIT)"),
    version: str = typer.Option("1.0.0", help="dataset version X.Y.Z"),
    set_: list[str] = typer.Option([], "--set", help="task config override key=value (repeatable)"),
    backend: str = _backend_opt(),
    address: Optional[str] = _address_opt(),
    cpus_per_worker: float = _cpus_opt(),
    torch_threads: int = _threads_opt(),
    quiet: bool = typer.Option(False, help="no progress bar"),
) -> None:
    """Generate (or resume) the versioned HDF5 interaction dataset with the multi-attempt protocol."""
    from .workflows.generate import GenerateConfig, generate as run_generate
    from .data.schema import DatasetError
    from .scale.ray_backend import BackendError

    opts = _ray_options(backend, address, workers, cpus_per_worker, torch_threads)
    try:
        cfg = GenerateConfig(task, split, samples, sampler, random_weight, workers, seed, name, version, str(out),
                             _parse_pairs(set_, "--set"), side_weight,
                             **({} if random_max_tilt is None else {"random_max_tilt": random_max_tilt}),
                             face_weight=face_weight)
        d = run_generate(cfg, progress=not quiet, backend=backend, ray_options=opts)
        man = json.loads((d / "manifest.json").read_text())
    except (DatasetError, BackendError) as e:
        _fail(str(e))
    typer.echo(f"{d}: {man['samples']} samples in {man['episodes']} episodes; {man['successes']} successful "
               f"attempts: {man['success_ratio']:.2f} of the samples, {man['successes'] / max(1, man['episodes']):.2f} "
               f"of the episodes solved (the progress bar's `solved`); {man['bytes_per_sample'] / 1e3:.1f} kB/sample")


@dataset_app.command("list")
def dataset_list(root: Path = typer.Option(Path("datasets"), help="datasets root")) -> None:
    """List datasets (name, version, task, split, samples) under ROOT."""
    from .data.store import list_datasets

    rows = list_datasets(root)
    if not rows:
        typer.echo(f"no datasets under {root}")
    for r in rows:
        where = r["path"] if r["has_data"] else (f"{r['path']}  [card only: no data.h5; rebuild with the command "
                                                 f"in {r['path']}/README.md]")
        typer.echo(f"{r['name']:28s} {r['version']:8s} {r['task']:7s} {r['split']:5s} {r['samples']:7d} samples  "
                   f"success {r['success_ratio']:.2f}  schema {r['schema_version']}  {where}")


@dataset_app.command("info")
def dataset_info(path: Path) -> None:
    """Print a dataset's manifest; exit 1 with a warning when the data file differs from it."""
    from .data.schema import DatasetError
    from .data.store import read_manifest, resolve
    from .digest import sha256_file

    try:
        man = read_manifest(path)
        typer.echo(json.dumps(man, indent=1, sort_keys=True))
        digest = sha256_file(resolve(path) / "data.h5")
    except DatasetError as e:
        _fail(str(e))
    if digest != man["sha256"]:
        typer.secho(f"warning: data.h5 has sha256 {digest[:12]}, the manifest says {man['sha256'][:12]}: the file "
                    f"is damaged or was changed; run `a3d-bench dataset validate {path}`", fg="yellow", err=True)
        raise typer.Exit(1)


@dataset_app.command("validate")
def dataset_validate(path: Path) -> None:
    """Check schema, shapes, dtypes, NaNs, the file hash and the context references."""
    from .data.schema import DatasetError
    from .data.store import validate

    try:
        problems = validate(path)
    except DatasetError as e:
        _fail(str(e))
    for p in problems:
        typer.secho(f"INVALID {p}", fg="red", err=True)
    if problems:
        raise typer.Exit(1)
    typer.echo(f"ok: {path} is a valid dataset")


def main() -> None:
    app()


if __name__ == "__main__":
    main()
