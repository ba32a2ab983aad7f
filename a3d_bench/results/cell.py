"""A finished result cell that proves its contents: the manifest of its files' sha256, and the one
reader that checks it and derives the cell's figures from its episode and attempt rows.

A cell (the folder `evaluate` writes) is finished when it holds its record, the files every table
and analysis reads:

    config.json  episodes.parquet  attempts.parquet  summary.json

and `cell-manifest.json`, written last and atomically, naming each of those files with its sha256
(and the CSV copies of the tables, which a published cell may leave out: `leaderboard/*/cells/*.csv`
is not committed). `read_cell` refuses, naming the file, a cell whose manifest is missing, a file of
the manifest that is missing or whose bytes changed, and a file the manifest does not name (other
than the run's working files: the per-episode store `episodes/` and `recording.json`). It then
computes the summary from the rows (`summarize`) and refuses a summary.json that says anything
else, so a table never shows a number the episodes do not hold.
"""
from __future__ import annotations

import json
import math
from dataclasses import dataclass
from pathlib import Path

import pandas as pd

from ..atomic import write_text
from ..digest import sha256_file
from ..provenance import CELL
from . import ResultsFolderError

MANIFEST = "cell-manifest.json"
MANIFEST_FORMAT = 1
RECORD = ("config.json", "episodes.parquet", "attempts.parquet", "summary.json")  # must be there
COPIES = ("episodes.csv", "attempts.csv")  # checked when present, may be left out of a published cell
WORKING = ("episodes", "recording.json")   # the run's own working files: not part of the record
SUMMARY_FROM_CONFIG = ("task", "method", "split")


class CellIntegrityError(ResultsFolderError):
    """A cell whose files are not the ones its manifest names, or whose summary its rows contradict."""


def summarize(episodes: pd.DataFrame, attempts: pd.DataFrame) -> dict:
    """The cell's figures, from its rows: success mean and std over rounds, first-attempt success,
    mean attempts, invalid-attempt rate, median base motion, success per furniture type."""
    per_round = episodes.groupby("round")["success"].mean()
    return {
        "episodes": int(len(episodes)), "rounds": int(episodes["round"].nunique()),
        "success_mean": float(per_round.mean()), "success_std": float(per_round.std(ddof=0)),
        "first_attempt_success": float(episodes["first_attempt_success"].mean()),
        "mean_attempts": float(episodes["attempts"].mean()),
        "invalid_attempt_rate": float((~attempts["valid"].astype(bool)).mean()) if len(attempts) else 0.0,
        "median_max_translation_cm": float(attempts["max_translation"].median() * 100) if len(attempts) else 0.0,
        "median_max_rotation_deg": float(attempts["max_rotation"].median()) if len(attempts) else 0.0,
        "success_by_furniture": {k: float(v) for k, v in episodes.groupby("furniture_type")["success"].mean().items()},
    }


def cell_summary(episodes: pd.DataFrame, attempts: pd.DataFrame, config: dict) -> dict:
    """summary.json's content: the figures of the rows and the cell's task, method and split."""
    ev = config.get("eval", {})
    return {**summarize(episodes, attempts), **{k: ev.get(k) for k in SUMMARY_FROM_CONFIG}}


def seal(folder: str | Path) -> Path:
    """Write the manifest of a finished cell's files (atomically, last); returns its path. Refuses a
    folder without its whole record."""
    d = Path(folder)
    missing = [n for n in RECORD if not (d / n).is_file()]
    if missing:
        raise CellIntegrityError(f"{d} is not a finished cell: {', '.join(missing)} missing")
    files = {n: sha256_file(d / n) for n in (*RECORD, *COPIES) if (d / n).is_file()}
    path = d / MANIFEST
    write_text(path, json.dumps({"format": MANIFEST_FORMAT, "files": files, "copies": list(COPIES)}, indent=1) + "\n")
    return path


def verify_files(folder: str | Path) -> dict[str, str]:
    """Check the cell's files against its manifest; the manifest's {file: sha256}. Raises
    CellIntegrityError naming the first file that is missing, changed or not in the manifest."""
    d = Path(folder)
    mpath = d / MANIFEST
    if not mpath.is_file():
        raise CellIntegrityError(f"{d} has no {MANIFEST}: its files cannot be checked (a cell from before "
                                 f"cells were sealed, or an unfinished one). Re-run it, or check it and seal it "
                                 f"with `a3d-bench cells seal {d}`")
    try:
        manifest = json.loads(mpath.read_text())
        files = dict(manifest["files"])
    except (ValueError, KeyError, TypeError) as e:
        raise CellIntegrityError(f"{mpath} is not a cell manifest ({e})") from None
    copies = set(manifest.get("copies", COPIES))
    for name in RECORD:
        if name not in files:
            raise CellIntegrityError(f"{mpath} does not name {name}, part of every cell's record")
    for name, digest in sorted(files.items()):
        p = d / name
        if not p.is_file():
            if name in copies:
                continue  # a copy left out of a published cell
            raise CellIntegrityError(f"{p} is missing: the cell's manifest names it")
        if sha256_file(p) != digest:
            raise CellIntegrityError(f"{p} was changed after the cell was sealed (sha256 {sha256_file(p)[:12]}... "
                                     f"where the manifest says {digest[:12]}...)")
    extra = sorted(p.name for p in d.iterdir()
                   if p.name not in files and p.name != MANIFEST and p.name not in WORKING)
    if extra:
        raise CellIntegrityError(f"{d} holds {', '.join(extra)}, which its manifest does not name: a cell holds "
                                 f"its record ({', '.join(RECORD)}) and nothing else")
    return files


def _same(a, b) -> bool:
    if isinstance(a, dict) and isinstance(b, dict):
        return a.keys() == b.keys() and all(_same(a[k], b[k]) for k in a)
    if isinstance(a, (int, float)) and isinstance(b, (int, float)) and not isinstance(a, bool):
        return math.isclose(float(a), float(b), rel_tol=1e-9, abs_tol=1e-12) or (math.isnan(a) and math.isnan(b))
    return a == b


def check_summary(folder: str | Path, derived: dict) -> None:
    """Refuse a summary.json that says anything other than what the rows give (naming the entry)."""
    p = Path(folder) / "summary.json"
    try:
        stored = json.loads(p.read_text())
    except ValueError as e:
        raise CellIntegrityError(f"{p} is not JSON ({e})") from None
    if not isinstance(stored, dict):
        raise CellIntegrityError(f"{p} is not a cell summary")
    for k in sorted(set(stored) | set(derived)):
        if k not in stored or k not in derived or not _same(stored[k], derived[k]):
            raise CellIntegrityError(f"{p}: {k} is {stored.get(k, '(absent)')!r} but the cell's episode and attempt "
                                     f"rows give {derived.get(k, '(absent)')!r}")


@dataclass(frozen=True)
class Cell:
    """A verified cell: its rows, its config and the summary computed from the rows."""

    folder: Path
    episodes: pd.DataFrame
    attempts: pd.DataFrame
    config: dict
    summary: dict


def _evals_differ(top_eval, ident: dict) -> bool:
    """Whether config.json's eval settings and its identity's differ, by provenance.CELL's rules: a
    run resumed after its checkpoint moved keeps the first run's eval (the old path) beside an
    identity naming the new one, and the checkpoint's sha256 says they are the same model."""
    mc = ident.get("method_config")
    return bool(CELL.differences({"eval": top_eval, "method_config": mc}, {"eval": ident["eval"], "method_config": mc},
                                 ("eval",)))


def read_cell(folder: str | Path) -> Cell:
    """The cell in `folder`, its files checked against its manifest and its summary.json against its
    rows; CellIntegrityError (naming the file) otherwise."""
    from . import load

    d = Path(folder)
    verify_files(d)
    episodes, attempts, config = load(d, verify=False)
    ident = config.get("identity")
    if isinstance(ident, dict) and "eval" in ident and _evals_differ(config.get("eval"), ident):
        raise CellIntegrityError(f"{d / 'config.json'}: its eval settings and its identity's differ (task, method or "
                                 f"split would read one way in the table and another in a re-run)")
    check_locked_tier(d, config)
    derived = cell_summary(episodes, attempts, config)
    check_summary(d, derived)
    return Cell(d, episodes, attempts, config, derived)


def check_locked_tier(folder: Path, config: dict) -> None:
    """A test-tier cell of benchmark 1.0 or later is read only if a final run made it (its config
    names the run: eval/locked_tier.py); the test cells of earlier versions (made before the lock,
    leaderboard/v0.3/) are read as they are."""
    ident = config.get("identity") if isinstance(config.get("identity"), dict) else {}
    split = (config.get("eval") or {}).get("split") or ident.get("eval", {}).get("split")
    version = str(ident.get("benchmark_version") or config.get("benchmark_version") or "")
    if split == "test" and version and version.split(".")[0] not in ("", "0") and not config.get("final_run"):
        raise CellIntegrityError(f"{folder / 'config.json'}: a benchmark-{version} cell on the locked test tier that "
                                 f"names no final run; test cells are made only by `a3d-bench benchmark --final` "
                                 f"(docs/protocol.md, \"Tiers and the locked test tier\")")
