"""`a3d-bench evaluate`, `view` and `benchmark`: the protocol for one cell, its recording, the whole table."""
from __future__ import annotations

import json
from pathlib import Path
from typing import Optional

import typer

from .. import BENCHMARK_VERSION
from ..parts.spec import CatalogError
from .common import address_opt, backend_opt, cpus_opt, fail, parse_pairs, ray_options, threads_opt


def evaluate(
    method: str = typer.Option(..., "--method", "-m", help="registered method (see `a3d-bench methods`)"),
    task: str = typer.Option("screw", "--task", "-t", help="screw | push | pull | pickup"),
    split: str = typer.Option("train", "--split", "-s", help="train | validation | test (test: "
                              "locked, only `benchmark --final` runs it)"),
    episodes: int = typer.Option(100, help="episodes per round"),
    rounds: int = typer.Option(3, help="rounds (success is reported as mean +- std over rounds)"),
    seed: int = typer.Option(0, help="base seed; episode seeds are derived from it and stored"),
    out: Optional[Path] = typer.Option(None, help="results folder (default runs/eval/TASK-SPLIT-METHOD)"),
    rerun: Optional[Path] = typer.Option(None, "--rerun", help="write a Rerun recording (.rrd) here"),
    video: Optional[Path] = typer.Option(None, "--video", help="film every episode run now into this folder "
                                         "(ManiSkill's RecordEpisode: VIDEO/N.mp4, the attempts at the control rate)"),
    set_: list[str] = typer.Option([], "--set", help="task config override key=value (repeatable)"),
    method_arg: list[str] = typer.Option([], "--method-arg", help="method option key=value (repeatable)"),
    resume: bool = typer.Option(False, "--resume", help="continue the run stored in --out (same config)"),
    overwrite: bool = typer.Option(False, "--overwrite", help="replace the results stored in --out"),
    backend: str = backend_opt(),
    address: Optional[str] = address_opt(),
    workers: int = typer.Option(2, help="ray: workers (actors, one env each); local runs in this process"),
    cpus_per_worker: float = cpus_opt(),
    torch_threads: int = threads_opt(),
    quiet: bool = typer.Option(False, help="no progress bar"),
) -> None:
    """Run the protocol for one method on one task and split; store results as each episode ends
    (crash-safe; --resume continues a killed run); print the summary."""
    from ..eval.results_store import ResultsError
    from ..eval.runner import EvalConfig, EvaluationInterrupted, evaluate as run_eval, format_summary
    from ..methods.registry import MethodArgumentError, UnknownMethod
    from ..scale.ray_backend import BackendError
    from ..models.checkpoint import CheckpointError
    from ..errors import ConfigError

    opts = ray_options(backend, address, workers, cpus_per_worker, torch_threads)
    try:
        cfg = EvalConfig(task, method, split, episodes, rounds, seed, parse_pairs(method_arg, "--method-arg"),
                         parse_pairs(set_, "--set"))
        out = out or Path("runs/eval") / f"{task}-{split}-{method}"
        res = run_eval(cfg, out=out, rerun=rerun, progress=not quiet, resume=resume, overwrite=overwrite,
                       backend=backend, ray_options=opts, video=video)
    except EvaluationInterrupted as e:
        typer.secho(str(e), fg="yellow", err=True)
        raise typer.Exit(130)
    except (ConfigError, CatalogError, UnknownMethod, MethodArgumentError, ResultsError, TypeError,
            CheckpointError, BackendError) as e:
        fail(str(e))
    typer.echo(format_summary(res["summary"]))
    typer.echo(f"results: {out}")
    if rerun is not None:
        typer.echo(f"rerun recording: {rerun}  (open with `rerun {rerun}`)")
    if video is not None:
        typer.echo(f"videos: {video}/N.mp4, one per episode run now")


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

    from ..eval.runner import recording_of
    from ..eval.results_store import ResultsError

    try:
        rrd = recording_of(run)
    except ResultsError as e:
        fail(str(e))
    viewer = Path(sys.executable).with_name("rerun")
    exe = str(viewer) if viewer.exists() else shutil.which("rerun")
    if exe is None:
        fail("the Rerun viewer (`rerun`, installed with rerun-sdk) is not on PATH")
    import os

    if not web and not dry_run and not (os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY")):
        fail(f"no display here for the native viewer (neither DISPLAY nor WAYLAND_DISPLAY is set): serve the web "
              f"viewer instead with `a3d-bench view {run} --web` and open http://localhost:9090 (over ssh: "
              f"forward port 9090, e.g. ssh -L 9090:localhost:9090 HOST)")
    cmd = [exe, *(["--serve-web", "--bind", bind] if web else []), str(rrd)]
    if dry_run:
        typer.echo(" ".join(cmd))
        return
    raise typer.Exit(subprocess.call(cmd))


def benchmark(
    out: Path = typer.Option(Path("runs/benchmark"), help="results root: one folder per cell, OUT/TASK-SPLIT-METHOD"),
    methods: str = typer.Option("paper", help="paper (the paper's seven rows) | all (every registered method) | "
                                "a comma list"),
    tasks: str = typer.Option("screw,push,pull,pickup", help="comma list of tasks"),
    splits: str = typer.Option("train", help="comma list of splits (the test tier only with --final)"),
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
    address: Optional[str] = address_opt(),
    quiet: bool = typer.Option(False, help="no progress bars"),
    final: bool = typer.Option(False, "--final", help="the final run: the methods' cells on the locked test tier, "
                               "recorded in the ledger first (docs/protocol.md); needs --requested-by and --reason"),
    requested_by: str = typer.Option("", "--requested-by", help="--final: who asks for it (kept in the ledger)"),
    reason: str = typer.Option("", "--reason", help="--final: why now (kept in the ledger)"),
    again_because: Optional[str] = typer.Option(None, "--again-because", help="--final: the reason for a second "
                                                "final run of a method on the same checkpoints"),
    ledger: Optional[Path] = typer.Option(None, "--ledger", help="--final: the test-tier ledger (default: the "
                                          "repository's leaderboard/v1.0/test-ledger.jsonl)"),
) -> None:
    """Run the whole results table (methods x tasks x splits x rounds), resumable cell by cell, on
    `--workers` processes; then `a3d-bench report --runs OUT --paper` fills the paper's table. The
    test tier runs only with --final, once per method and checkpoint, recorded in the ledger."""
    from ..eval.benchmark import BenchmarkConfig, format_cells, parse_methods, run_benchmark, run_final
    from ..eval.locked_tier import DEFAULT_LEDGER, NO_LEDGER, TestTierLocked
    from ..errors import ConfigError

    ledger = ledger or DEFAULT_LEDGER
    if final and ledger is None:  # an installed a3d-bench: no committed ledger to append to
        fail(NO_LEDGER)
    kwargs: dict[str, dict] = {}
    for item in method_arg:
        if ":" not in item.split("=", 1)[0]:
            fail(f"--method-arg {item!r} must look like METHOD:key=value (e.g. a3d:checkpoint=PATH)")
        m, pair = item.split(":", 1)
        kwargs.setdefault(m.strip(), {}).update(parse_pairs([pair], "--method-arg"))
    split_list = lambda s: tuple(v.strip() for v in s.split(",") if v.strip())  # noqa: E731
    try:
        cfg = BenchmarkConfig(str(out), parse_methods(methods), split_list(tasks),
                              ("train",) if final else split_list(splits), episodes, rounds, seed, workers, kwargs,
                              backend, address, ledger=str(ledger or ""))
    except ConfigError as e:
        fail(str(e))
    if final and split_list(splits) not in (("test",), ("train",)):
        fail(f"--final runs the test tier only; leave out --splits (got {splits!r})")
    if backend == "ray":
        from ..scale.ray_backend import BackendError, require_ray

        try:
            require_ray()
        except BackendError as e:
            fail(str(e))
    if final:
        try:
            df, run_id = run_final(cfg, requested_by, reason, again_because, progress=not quiet)
        except TestTierLocked as e:
            fail(str(e))
        typer.echo(f"final run {run_id}: recorded in {ledger}")
    else:
        df = run_benchmark(cfg, progress=not quiet, retry_not_run=retry_not_run, rerun_stale=rerun_stale)
    typer.echo(format_cells(df))
    if (df["state"] == "stale").any():
        typer.echo("stale cells were left as they are: --rerun-stale replaces them with a run of what is configured now")
    typer.echo(f"results: {out}; table: a3d-bench report --runs {out} --paper")
    if (df["state"] == "failed").any():
        raise typer.Exit(1)


def select(
    tasks: str = typer.Option(..., help="comma list of tasks the decision covers"),
    candidate: str = typer.Option(..., help="the candidate method"),
    incumbent: str = typer.Option(..., help="the incumbent method (what ships now)"),
    candidate_arg: list[str] = typer.Option([], "--candidate-arg", help="candidate option key=value (repeatable), "
                                            "e.g. checkpoint=runs/a3d/model.pt"),
    incumbent_arg: list[str] = typer.Option([], "--incumbent-arg", help="incumbent option key=value (repeatable)"),
    out: Path = typer.Option(..., help="selection folder: OUT/candidate/, OUT/incumbent/, OUT/selection.md"),
    split: str = typer.Option("validation", help="validation (the protocol's) | train (a catalog without a "
                              "validation tier); never test"),
    workers: int = typer.Option(2, help="cells run at once"),
    quiet: bool = typer.Option(False, help="no progress bars"),
) -> None:
    """Model selection by the protocol's one rule (docs/protocol.md, "Selection"): candidate and
    incumbent on the same validation episodes (base seed 2000, 100 per task); the higher mean
    success is chosen, ties by first-attempt success, else the incumbent stays."""
    from ..eval.selection import Contender, SelectionConfig, run_selection, selection_markdown
    from ..parts.spec import CatalogError as CatError
    from ..errors import ConfigError

    try:
        cfg = SelectionConfig(str(out), tuple(t.strip() for t in tasks.split(",") if t.strip()),
                              Contender(candidate, parse_pairs(candidate_arg, "--candidate-arg")),
                              Contender(incumbent, parse_pairs(incumbent_arg, "--incumbent-arg")), split,
                              workers=workers)
        result = run_selection(cfg, progress=not quiet)
    except (ConfigError, CatError) as e:
        fail(str(e))
    typer.echo(selection_markdown(result))
    typer.echo(f"wrote {out / 'selection.json'} and {out / 'selection.md'}")


def replay(
    traj: Path = typer.Argument(..., help="a trajectory file (.h5) that ManiSkill's RecordEpisode wrote"),
    use_env_states: bool = typer.Option(False, "--use-env-states", help="set the recorded env state after every "
                                        "step (as ManiSkill's replay does)"),
    save_video: bool = typer.Option(False, "--save-video", help="film the replay beside the trajectory"),
    save_traj: bool = typer.Option(True, "--save-traj/--no-save-traj", help="write the replayed trajectory"),
    allow_failure: bool = typer.Option(False, "--allow-failure", help="keep replayed episodes that did not "
                                       "succeed (ManiSkill's replay drops them by default)"),
) -> None:
    """ManiSkill's trajectory replay (mani_skill.trajectory.replay_trajectory) with the A3D envs
    registered: each recorded step is one support attempt, replayed from the episode's seed."""
    if not traj.is_file() or traj.suffix != ".h5":
        fail(f"{traj} is not a trajectory file (.h5) written by RecordEpisode")
    meta_path = traj.with_suffix(".json")
    if meta_path.is_file():
        from ..tasks.registration import RETIRED_IDS

        env_id = json.loads(meta_path.read_text()).get("env_info", {}).get("env_id")
        if env_id in RETIRED_IDS:
            fail(f"{traj} was recorded on {env_id}, an env of benchmark {RETIRED_IDS[env_id]}, which this a3d-bench "
                 f"(benchmark {BENCHMARK_VERSION}) no longer has: replay it at the git tag benchmark-0.4")
    import a3d_bench.envs  # noqa: F401  (registers the envs the trajectory names)
    from mani_skill.trajectory import replay_trajectory

    args = ["--traj-path", str(traj)] + (["--use-env-states"] if use_env_states else []) + \
        (["--save-video"] if save_video else []) + (["--save-traj"] if save_traj else []) + \
        (["--allow-failure"] if allow_failure else [])
    replay_trajectory.main(replay_trajectory.parse_args(args))


def submit(
    folder: Path = typer.Argument(..., help="the submission: cells as evaluate / benchmark write them and "
                                  "submission.json (CONTRIBUTING.md)"),
    check: bool = typer.Option(False, "--check", help="check the submission (the only mode: a maintainer's CI "
                               "runs it on a pull request)"),
    episodes: int = typer.Option(100, help="the protocol's episodes per round"),
    rounds: int = typer.Option(3, help="the protocol's rounds"),
    seed: int = typer.Option(0, help="the protocol's base seed"),
    rerun: int = typer.Option(2, help="cells whose first episode is re-run here (where the method imports)"),
) -> None:
    """Check a result submission: metadata, every cell's manifest and summary, the method, the
    protocol (episodes, rounds, seed, task defaults, benchmark version, catalog), the final run
    of test-tier cells, and a bit-for-bit re-run of a sample of cells' first episode."""
    from ..eval.submission import Protocol, check_submission

    if not check:
        fail("say what to do: `a3d-bench submit --check DIR`")
    if not folder.is_dir():
        fail(f"{folder} is not a folder")
    rep = check_submission(folder, Protocol(episodes, rounds, seed), rerun)
    for line in rep.rerun:
        typer.echo(line)
    if not rep.ok:
        fail(f"{len(rep.problems)} problem(s) in {folder}:\n" + "\n".join(f"- {p}" for p in rep.problems))
    typer.echo(f"{folder}: {len(rep.cells)} cell(s) pass (manifests, summaries, method, protocol, re-runs)")
