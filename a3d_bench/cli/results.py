"""`a3d-bench report` (the paper-style table, its intervals, the by-hidden breakdown), `compare` (your cells beside the published ones) and `cells verify / seal` (a cell's files against its manifest)."""
from __future__ import annotations

from pathlib import Path
from typing import Optional

import typer

from .common import fail


def compare(runs: Path = typer.Option(..., "--runs", help="folder holding your evaluation result folders"),
            against: Path = typer.Option(Path("leaderboard/v1.0/cells"), "--against",
                                         help="the published cells to compare with (benchmark 1.0's)"),
            methods: Optional[str] = typer.Option(None, help="published methods to compare with, comma list "
                                                  "(default: every published method of the same task and split)"),
            out: Optional[Path] = typer.Option(None, help="also write the comparison as Markdown here"),
            ) -> None:
    """Your cells beside the published ones of the same task and split, each difference paired by
    episode seed (exact McNemar); refuses cells run under another protocol, naming the fields."""
    from ..results.cell import CellIntegrityError
    from ..results.compare import CompareError, compare as run_compare, to_markdown as compare_markdown
    from ..results.significance import PairingError

    if not against.is_dir():
        fail(f"--against {against}: no such folder of published cells (benchmark 1.0's are in "
             f"leaderboard/v1.0/cells of a checkout as its table is measured; 0.3/0.4's, leaderboard/v0.3/cells, "
             f"compare only with cells made at the git tag benchmark-0.4)")
    try:
        table = run_compare(runs, against, tuple(m.strip() for m in methods.split(",")) if methods else None)
    except (CompareError, PairingError, CellIntegrityError) as e:
        fail(str(e))
    md = compare_markdown(table)
    _echo_and_write(md, md + "\n", out)


def _paper_values_or_fail(runs: Path, warnings: list[str], stale: dict | None = None):
    from ..results.cell import CellIntegrityError
    from ..results.table import ReportError, paper_values

    try:
        return paper_values(runs, warnings, stale)
    except (ReportError, CellIntegrityError) as e:
        fail(str(e))


def report(runs: Path = typer.Option(Path("runs/eval"), help="folder holding evaluation result folders"),
           out: Optional[Path] = typer.Option(None, help="write the table as Markdown here"),
           metric: str = typer.Option("success", help="success | first_attempt_success | mean_attempts | "
                                      "invalid_attempt_rate | median_max_translation_cm | median_max_rotation_deg"),
           paper: bool = typer.Option(False, "--paper", help="the paper's Table 1 layout: its seven method rows "
                                      "and eight columns always, cells without results written 'not run' "
                                      "(any other method's cells below them as reference rows)"),
           publish: Optional[Path] = typer.Option(None, "--publish", help="also write the paper's table into this "
                                                  "folder: table1.md/.csv/.tex/.png, first_attempt.md, "
                                                  "mean_attempts.md, significance.md, per_type.md, validation.md, thresholds.md/.png (e.g. "
                                                  "leaderboard/v1.0)"),
           by_hidden: bool = typer.Option(False, "--by-hidden", help="instead of the table: success and "
                                          "first-attempt success per bin of each hidden parameter, per method "
                                          "and split, for every task in the results"),
           bins: int = typer.Option(3, help="--by-hidden: equal-width bins per range parameter"),
           significance: bool = typer.Option(False, "--significance", help="instead of the table: every cell's "
                                             "95 % interval over assemblies (cluster bootstrap) and over episodes "
                                             "(Wilson), and A3D against the heuristic and DP3 per column, paired "
                                             "over assemblies, the exact McNemar beside it"),
           by_type: bool = typer.Option(False, "--by-type", help="instead of the table: success per furniture "
                                        "type of every column and method, with the mean over types"),
           ledger: Optional[Path] = typer.Option(None, "--ledger", help="--publish: the test-tier ledger whose "
                                                 "final runs per row the table shows (e.g. "
                                                 "leaderboard/v1.0/test-ledger.jsonl)"),
           thresholds: bool = typer.Option(False, "--thresholds", help="instead of the table: success recomputed "
                                           "from the stored attempts at 0.5x-2x the motion thresholds (bounds "
                                           "where it cannot be exact) and the rankings that change; with --out "
                                           "also a figure beside it (.png)"),
           ) -> None:
    """Fill the paper-style results table (method x task x split success) from stored results."""
    if by_hidden:
        return _echo_and_write(*_by_hidden_view(runs, bins), out)
    if by_type or thresholds or significance:
        warnings: list[str] = []
        values = _values_with_results(runs, warnings)
        md = (_per_type_view(values) if by_type else _thresholds_view(values, out) if thresholds
              else _significance_view(values))
        _warn(warnings)
        return _echo_and_write(md, md, out)
    _table_view(runs, out, metric, paper, publish, ledger)


def _warn(warnings: list[str]) -> None:
    for w in warnings:
        typer.secho(f"warning: {w}", fg="yellow", err=True)


def _values_with_results(runs: Path, warnings: list[str], stale: dict | None = None):
    """The cells below `runs` as PaperValues; a clear failure when there are none."""
    values = _paper_values_or_fail(runs, warnings, stale)
    if values.success.isna().all().all():
        fail(f"no summary.json found under {runs}; run `a3d-bench benchmark` or `a3d-bench evaluate` first")
    return values


def _by_hidden_view(runs: Path, bins: int) -> tuple[str, str]:
    """--by-hidden: (what is printed, what --out gets)."""
    from ..results import ResultsFolderError
    from ..results.by_hidden import BreakdownError, breakdown_report
    from ..results.cell import CellIntegrityError

    try:
        md = breakdown_report(runs, bins)
    except (ResultsFolderError, BreakdownError, CellIntegrityError) as e:
        fail(str(e))
    return md, md + "\n"


def _per_type_view(values) -> str:
    from ..results.formats import per_type_markdown

    return per_type_markdown(values)


def _thresholds_view(values, out: Optional[Path]) -> str:
    """--thresholds: the curves' Markdown; with --out also their figure beside it."""
    from ..results.cell import CellIntegrityError
    from ..results.threshold_report import curves, thresholds_figure, thresholds_markdown
    from ..results.thresholds import ThresholdError

    try:
        found = curves(values)
    except (ThresholdError, CellIntegrityError) as e:
        fail(str(e))
    figure = None
    if out is not None:
        figure = thresholds_figure(found, out.with_suffix(".png"))
        typer.echo(f"wrote {figure}")
    return thresholds_markdown(found, figure.name if figure else None)


def _significance_view(values) -> str:
    from ..results.formats import significance_markdown

    return significance_markdown(values)


def _table_view(runs: Path, out: Optional[Path], metric: str, paper: bool, publish: Optional[Path],
                ledger: Optional[Path]) -> None:
    """The table (stale cells marked); with --publish also the published files."""
    from ..eval.staleness import stale_folders
    from ..results.cell import CellIntegrityError
    from ..results.table import STALE_MARK, ReportError, results_table, to_markdown

    warnings: list[str] = []
    stale = stale_folders(runs)  # cells made with another revision / config than would run now
    for folder, why in stale.items():
        warnings.append(f"{folder} is stale ({why}); marked{STALE_MARK} in the table")
    if publish is not None:
        _publish(runs, publish, ledger, warnings, stale)
    try:
        table = results_table(runs, metric, warnings, paper=paper, stale=stale)
    except (ReportError, CellIntegrityError) as e:
        fail(str(e))
    _warn(warnings)
    if table.empty:
        fail(f"no summary.json found under {runs}; run `a3d-bench evaluate` first")
    md = to_markdown(table, metric)
    _echo_and_write(md, md + "\n", out)


def _publish(runs: Path, publish: Path, ledger: Optional[Path], warnings: list[str], stale: dict) -> None:
    """--publish: the paper's table and its companions into `publish`, each row's final runs from `ledger`."""
    from ..results.formats import publish as write_tables

    values = _values_with_results(runs, warnings, stale)
    final_runs = None
    if ledger is not None:
        from ..eval.locked_tier import TestTierLocked, final_runs as count_final_runs

        if not ledger.exists():
            fail(f"--ledger {ledger} does not exist")
        try:
            final_runs = count_final_runs(ledger)
        except TestTierLocked as e:
            fail(str(e))
    from ..results.cell import CellIntegrityError
    from ..results.thresholds import ThresholdError

    try:
        paths = write_tables(values, publish, final_runs)
    except (ThresholdError, CellIntegrityError) as e:
        fail(str(e))
    for p in paths:
        typer.echo(f"wrote {p}")


def _echo_and_write(md: str, text: str, out: Optional[Path]) -> None:
    """Print `md`; with --out also write `text` there (its folder made) and say so."""
    typer.echo(md)
    if out is not None:
        out.parent.mkdir(parents=True, exist_ok=True)
        out.write_text(text)
        typer.echo(f"wrote {out}")


def _cell_folders(paths: list[Path]) -> list[Path]:
    """The cells named: each path a cell, or a folder of cells (every summary.json below it)."""
    from ..results import stored_files

    out = []
    for p in paths:
        if not p.exists():
            fail(f"{p} does not exist")
        out += [p] if (p / "summary.json").exists() else [s.parent for s in stored_files(p, "summary.json")]
    if not out:
        fail(f"no cell (a folder with summary.json) in {', '.join(map(str, paths))}")
    return out


def cells_verify(paths: list[Path] = typer.Argument(..., help="cells, or folders of cells")) -> None:
    """Check every cell's files against its manifest and its summary against its rows (exit 2 on the
    first that fails, naming the file)."""
    from ..results.cell import CellIntegrityError, read_cell

    cells = _cell_folders(paths)
    for d in cells:
        try:
            read_cell(d)
        except CellIntegrityError as e:
            fail(str(e))
    typer.echo(f"{len(cells)} cell(s) verified: files as their manifests name them, summaries as their rows give")


def cells_seal(paths: list[Path] = typer.Argument(..., help="cells, or folders of cells"),
               force: bool = typer.Option(False, "--force", help="re-seal cells that already have a manifest "
                                          "(their files as they are now)")) -> None:
    """Write the manifest of cells made before cells were sealed: refused where summary.json says
    anything the episode rows do not, and (without --force) where a manifest exists already."""
    from ..results import load
    from ..results.cell import MANIFEST, CellIntegrityError, cell_summary, check_summary, seal

    cells = _cell_folders(paths)
    for d in cells:
        if (d / MANIFEST).exists() and not force:
            fail(f"{d} is sealed already ({MANIFEST}); `a3d-bench cells verify {d}` checks it, --force re-seals it")
        try:
            episodes, attempts, config = load(d, verify=False)
            check_summary(d, cell_summary(episodes, attempts, config))
        except (CellIntegrityError, ValueError) as e:
            fail(f"not sealed: {e}")
    for d in cells:
        typer.echo(f"sealed {seal(d)}")
