"""Evaluation results as pandas tables: the Python API for analysis.

    from a3d_bench import results
    episodes, attempts, config = results.load("runs/eval/screw-train-heuristic")
    episodes.groupby("furniture_type")["success"].mean()
    episodes, attempts = results.load_many("runs/v021")   # every results folder below, with a
                                                          # `run` column naming its folder

`evaluate` writes `episodes.parquet` and `attempts.parquet` (pyarrow) beside the CSVs: vectors are
real list columns (`m` 12 floats, `p_sp`, `direction`, `p_op` 3, `rotation_matrix` 9; in the CSVs
they are JSON strings). Folders written before the Parquet files existed are read from their CSVs
with those columns parsed back into lists.

The rest of the package reads these results: table.py (the paper-style table, `report`),
formats.py (what `report --publish` writes), significance.py (Wilson intervals, paired exact
McNemar), by_hidden.py (`report --by-hidden`), compare.py (`a3d-bench compare`).
"""
from __future__ import annotations

import json
from pathlib import Path

import pandas as pd

VECTOR_COLUMNS = ("m", "p_sp", "direction", "rotation_matrix", "p_op")


class ResultsFolderError(ValueError):
    """A folder that holds no (complete) evaluation results."""


def write_tables(out: Path, episodes: pd.DataFrame, attempts: pd.DataFrame) -> None:
    """The tables of one evaluation as CSV (vectors as JSON strings) and Parquet (list columns)."""
    out = Path(out)
    episodes.to_parquet(out / "episodes.parquet", index=False)
    attempts.to_parquet(out / "attempts.parquet", index=False)
    episodes.to_csv(out / "episodes.csv", index=False)
    csv = attempts.copy()
    for c in VECTOR_COLUMNS:
        if c in csv:
            csv[c] = [json.dumps(v) if isinstance(v, list) else v for v in csv[c]]
    csv.to_csv(out / "attempts.csv", index=False)


def _parse_vector(v):
    if isinstance(v, str) and v.startswith("["):
        return json.loads(v)
    return None if pd.isna(v) else v


def load(folder: str | Path, verify: bool = True) -> tuple[pd.DataFrame, pd.DataFrame, dict]:
    """(episodes, attempts, config) of one results folder. `verify` (the default): its files are
    first checked against its manifest (results/cell.py; CellIntegrityError naming the file);
    verify=False reads an unsealed folder (one from before cells were sealed) as it is."""
    d = Path(folder)
    if verify:
        from .cell import verify_files

        if not (d / "config.json").exists():
            raise ResultsFolderError(f"{d} holds no evaluation results (no config.json)")
        if not (d / "episodes.parquet").exists() and not (d / "episodes.csv").exists():
            raise ResultsFolderError(f"{d} holds an unfinished evaluation (no tables yet): finish it with "
                                     f"`a3d-bench evaluate ... --out {d} --resume`")
        verify_files(d)
    cfg_path = d / "config.json"
    if not cfg_path.exists():
        raise ResultsFolderError(f"{d} holds no evaluation results (no config.json)")
    config = json.loads(cfg_path.read_text())
    if (d / "episodes.parquet").exists() and (d / "attempts.parquet").exists():
        episodes = pd.read_parquet(d / "episodes.parquet")
        attempts = pd.read_parquet(d / "attempts.parquet")
        for c in VECTOR_COLUMNS:  # pyarrow gives numpy arrays; lists match the CSV path
            if c in attempts:
                attempts[c] = [None if v is None else list(v) for v in attempts[c]]
    elif (d / "episodes.csv").exists() and (d / "attempts.csv").exists():
        episodes = pd.read_csv(d / "episodes.csv")
        attempts = pd.read_csv(d / "attempts.csv")
        for c in VECTOR_COLUMNS:
            if c in attempts:
                attempts[c] = [_parse_vector(v) for v in attempts[c]]
    else:
        raise ResultsFolderError(f"{d} holds an unfinished evaluation (no tables yet): finish it with "
                                 f"`a3d-bench evaluate ... --out {d} --resume`")
    return episodes, attempts, config


def stored_files(root: str | Path, name: str) -> list[Path]:
    """Every file called `name` below `root`, sorted, except those inside hidden folders (a name
    starting with "."): `a3d-bench benchmark --rerun-stale` keeps the cells it replaces in
    OUT/.replaced/, which no table or analysis should read as results."""
    root = Path(root)
    return [p for p in sorted(root.rglob(name))
            if not any(part.startswith(".") for part in p.relative_to(root).parts[:-1])]


def load_many(root: str | Path, verify: bool = True) -> tuple[pd.DataFrame, pd.DataFrame]:
    """Every finished results folder below `root`, concatenated, with `run` (the folder relative to
    root), `method`, `task` and `split` columns. Unfinished folders are left out; a finished one
    whose files fail their manifest stops the read (CellIntegrityError, naming the file)."""
    from .cell import CellIntegrityError

    root = Path(root)
    eps, ats = [], []
    for cfg in stored_files(root, "config.json"):
        d = cfg.parent
        try:
            e, a, config = load(d, verify=verify)
        except CellIntegrityError:
            raise
        except (ResultsFolderError, ValueError, OSError):
            continue
        ev = config.get("eval", {})
        for df in (e, a):
            df.insert(0, "run", str(d.relative_to(root)))
            for k in ("method", "task", "split"):
                df[k] = ev.get(k)
        eps.append(e)
        ats.append(a)
    if not eps:
        raise ResultsFolderError(f"no finished evaluation results below {root}")
    return pd.concat(eps, ignore_index=True), pd.concat(ats, ignore_index=True)


def flatten(d: dict, prefix: str = "") -> dict:
    """A nested dict as one level, its keys joined by dots ({"a": {"b": 1}} -> {"a.b": 1})."""
    out = {}
    for k, v in d.items():
        if isinstance(v, dict):
            out.update(flatten(v, f"{prefix}{k}."))
        else:
            out[f"{prefix}{k}"] = v
    return out
