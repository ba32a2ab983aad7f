"""The paper-style results table (pandas): a metric (default success) per method x (split, task) from stored results."""
from __future__ import annotations

import hashlib
import json
from dataclasses import dataclass, field
from pathlib import Path

import pandas as pd

from ..methods.registry import METHOD_ORDER, PAPER_ROWS  # noqa: F401  (the table's rows; read from here too)
from . import flatten, stored_files
from ..tasks.registration import TASKS

TASK_ORDER = list(TASKS)  # the table's columns: the registry's order
NOT_RUN = "not run"



def config_key(config: dict) -> dict:
    """What makes two cells one row of the table: the task config's departures from its task's
    defaults (a `--set`), the method config, the versions and the protocol's sample (episodes per
    round, rounds, base seed: two runs on other seeds are two measurements, never one cell chosen by
    folder name)."""
    from ..tasks.defaults import TASK_DEFAULTS, departures_from_defaults

    ident = config.get("identity", config)
    task = (ident.get("eval") or {}).get("task")
    cfg = ident.get("task_config") or {}
    if task in TASK_DEFAULTS:
        cfg = departures_from_defaults(task, cfg)
    method = (ident.get("eval") or {}).get("method")
    method_config = _current_defaults_as_default(_task_default_scale_as_default(
        _current_revision_as_default(_shipped_checkpoint_as_default(ident.get("method_config"), task), method, task),
        method, task), method, task)
    ev = ident.get("eval") or {}
    return {"task_overrides": cfg, "method_config": method_config,
            "a3d_bench_version": ident.get("a3d_bench_version"), "catalog_version": ident.get("catalog_version"),
            "protocol": {k: ev.get(k) for k in ("episodes", "rounds", "seed")}}


CURRENT_DEFAULTS = {"settings": "the method's defaults on its task", "revision": "current"}


def _current_defaults_as_default(method_config, method, task):
    """A rule method at the settings it runs with by default on its task now reads CURRENT_DEFAULTS:
    its per-task defaults (the oracle searches 4x the candidates on pull and grasps rims on pick-up
    only) must not split it into rows. Another setting stays, another experiment. Methods that need
    a checkpoint or an endpoint are left to the normalisers above (their identity names the model)."""
    from ..methods import registry
    from ..methods.checkpointed import CheckpointedMethod
    from ..methods.llm import LLMGuidedSupport

    if not isinstance(method_config, dict):
        return method_config
    try:
        factory = registry.resolve(str(method))
        if not isinstance(factory, type) or issubclass(factory, (CheckpointedMethod, LLMGuidedSupport)):
            return method_config
        now = json.loads(json.dumps(registry.make_method(str(method)).identity(str(task)), default=str))
    except Exception:  # noqa: BLE001 - a method that cannot be built here keeps its stored settings
        return method_config
    return CURRENT_DEFAULTS if _current_revision_as_default(now, method, task) == method_config else method_config


def _task_default_scale_as_default(method_config, method, task):
    """A learned method shows bases at its task's default height on some tasks only (A3D: push and
    pull, methods.checkpointed.training_base_height): a cell at that default drops the entry, so the
    per-task default does not split the method into rows; another `scale_to` stays, another experiment."""
    from ..methods import registry

    if not isinstance(method_config, dict) or "scale_to" not in method_config:
        return method_config
    try:
        default = getattr(registry.resolve(str(method)), "training_base_height", {}).get(str(task))
    except registry.UnknownMethod:
        return method_config
    if default is not None and method_config["scale_to"] == default:
        return {k: v for k, v in method_config.items() if k != "scale_to"}
    return method_config


def _current_revision_as_default(method_config, method, task):
    """A method's revisions count per task (the heuristic is at 2 on pick-up, 1 elsewhere): a cell at
    its task's current revision reads "current", so that the count does not split the method into
    rows; an older one keeps its number, another experiment. A cell stored before revisions existed
    has none: provenance.revision_of reads it, as the stale check does."""
    from ..methods import registry
    from ..provenance import revision_of

    if not isinstance(method_config, dict):
        return method_config
    revision = revision_of(method_config)
    current = registry.method_revision(str(method), str(task))
    return {**method_config, "revision": "current" if revision == current else revision}


def _shipped_checkpoint_as_default(method_config, task):
    """A learned method on its task's shipped checkpoint (assets/checkpoints/[SET/]NAME-TASK.pt) is one
    config across tasks: each task has its own file, which must not split the method into rows
    (nor its per-task record: the dataset and the benchmark version of the task it was trained on)."""
    if not isinstance(method_config, dict) or not method_config.get("checkpoint"):
        return method_config
    path = Path(str(method_config["checkpoint"]))
    # assets/checkpoints/NAME-TASK.pt, or a shipped set's own folder (assets/checkpoints/SET/: 0.3's world-frame/)
    shelf = path.parent if path.parent.name == "checkpoints" else path.parent.parent
    if shelf.name == "checkpoints" and shelf.parent.name == "assets" and path.stem.endswith(f"-{task}"):
        mc = {k: v for k, v in method_config.items() if k not in ("checkpoint", "checkpoint_sha256", "dataset",
                                                                    "trained_on_benchmark")}
        where = "" if path.parent == shelf else f"{path.parent.name}/"
        mc["checkpoint"] = f"shipped ({where}{path.stem[: -len(task) - 1]}-TASK.pt)"
        return mc
    return method_config


def load_summaries(root: Path, warnings: list[str] | None = None) -> pd.DataFrame:
    """One row per results folder below `root` with its figures and `config_id` (a short hash of
    its config_key). The figures are computed from the cell's episode and attempt rows, its files
    checked against its manifest and its summary.json against the rows (results/cell.py): a cell
    that fails is refused (CellIntegrityError naming the file), never shown. A summary.json with no
    config.json beside it (not a cell) is skipped with a warning naming the file."""
    from .cell import read_cell

    warnings = warnings if warnings is not None else []
    rows = []
    for p in stored_files(root, "summary.json"):
        if not (p.parent / "config.json").is_file():
            warnings.append(f"skipped {p}: not an a3d-bench evaluation summary (no config.json beside it)")
            continue
        cell = read_cell(p.parent)
        row = dict(cell.summary)
        try:
            key = config_key(cell.config)
        except (ValueError, AttributeError):
            warnings.append(f"{p.parent}: no readable config.json; its cell cannot be checked against others")
            key = {}
        row["folder"] = str(p.parent)
        row["config_key"] = key
        row["config_id"] = hashlib.sha256(json.dumps(key, sort_keys=True, default=str).encode()).hexdigest()[:8]
        rows.append(row)
    return pd.DataFrame(rows)


def _differences(a: dict, b: dict) -> list[str]:
    fa, fb = flatten(a), flatten(b)
    return sorted(k for k in set(fa) | set(fb) if fa.get(k) != fb.get(k))


# metric -> (summary.json key, how a cell is written); success also shows the std over rounds
METRICS = {
    "success": ("success_mean", "percent"),
    "first_attempt_success": ("first_attempt_success", "percent"),
    "mean_attempts": ("mean_attempts", "number"),
    "invalid_attempt_rate": ("invalid_attempt_rate", "percent"),
    "median_max_translation_cm": ("median_max_translation_cm", "number"),
    "median_max_rotation_deg": ("median_max_rotation_deg", "number"),
}


class ReportError(ValueError):
    """A report request that cannot be answered (unknown metric)."""


def _cell(metric: str, row) -> str:
    key, kind = METRICS[metric]
    v = row[key]
    if pd.isna(v):
        return ""
    if metric == "success" and row["rounds"] > 1:
        return f"{100 * v:.1f} ± {100 * row['success_std']:.1f}"
    text = f"{100 * v:.1f}" if kind == "percent" else f"{v:.2f}"
    return f"{text} (n={row['episodes']})"


def results_table(root: Path, metric: str = "success", warnings: list[str] | None = None,
                  paper: bool = False, stale: dict | None = None) -> pd.DataFrame:
    """Rows: methods; columns: (split, task); cells: `metric` (success: 'mean ± std' in percent over
    rounds, or 'value (n=episodes)' for one round). Cells are grouped by their full config: when a
    method's folders ran under different configs (a `--set` override, another method argument or
    benchmark version), each config gets its own row, `method @config_id`, and a warning names the
    folders and the fields that differ; two folders of one config and cell also get a warning.
    `paper`: the paper's Table 1 layout: its seven method rows and eight columns always, a cell
    without stored results written "not run" (never 0), other methods' rows after them.
    `stale` ({folder: reason}): those cells are marked STALE_MARK (see _label_rows)."""
    warnings = warnings if warnings is not None else []
    if metric not in METRICS:
        raise ReportError(f"unknown metric {metric!r}; valid: {', '.join(METRICS)}")
    df = load_summaries(root, warnings)
    if df.empty:
        return _paper_layout(pd.DataFrame()) if paper else df
    if METRICS[metric][0] not in df.columns:
        df[METRICS[metric][0]] = float("nan")
    df["cell"] = [_cell(metric, row) for _, row in df.iterrows()]
    _label_rows(df, warnings, stale)
    df["cell"] = [c + STALE_MARK if why and c else c for c, why in zip(df["cell"], df["stale"])]
    table = df.pivot_table(index="row", columns=["split", "task"], values="cell", aggfunc="last")
    cols = [(sp, t) for sp in SPLIT_ORDER for t in TASK_ORDER if (sp, t) in table.columns]
    order = {m: i for i, m in enumerate(METHOD_ORDER)}
    rows = sorted(table.index, key=lambda r: (order.get(r.split(" @")[0], len(order)), r))
    table = table.reindex(index=rows, columns=pd.MultiIndex.from_tuples(cols, names=["split", "task"]))
    return _paper_layout(table) if paper else table


def _label_rows(df: pd.DataFrame, warnings: list[str], stale: dict | None = None) -> None:
    """df["row"]: the method, or `method @config_id` where a method's folders ran under several
    configs (a warning names the folders and the differing fields); a warning for two folders of
    one config and cell is a ReportError naming them. `stale` ({folder: reason}, eval/benchmark.py's
    stale_folders): a stale folder's config does not split its method's row when the method's
    other folders share one config; it joins that row, marked STALE_MARK by the caller."""
    stale = stale or {}
    labels = {}
    for method, g in df.groupby("method"):
        ids = list(dict.fromkeys(g["config_id"]))
        fresh_ids = set(g.loc[~g["folder"].isin(list(stale)), "config_id"])
        if len(fresh_ids) == 1:  # one current config: its row, which the stale folders join
            labels.update({(method, cid): method for cid in ids})
            continue
        for cid in ids:
            labels[(method, cid)] = method if len(ids) == 1 else f"{method} @{cid}"
        first = g[g["config_id"] == ids[0]].iloc[0]
        for cid in ids[1:]:
            other = g[g["config_id"] == cid].iloc[0]
            warnings.append(f"{method}: {first['folder']} and {other['folder']} ran with different configs "
                            f"(differ in {', '.join(_differences(first['config_key'], other['config_key']))}); "
                            f"shown as separate rows")
    df["row"] = [labels[(m, c)] for m, c in zip(df["method"], df["config_id"])]
    df["stale"] = [stale.get(f, "") for f in df["folder"]]
    for (row, sp, t), g in df.groupby(["row", "split", "task"]):
        if len(g) > 1:  # the same config and seeds twice: which one is the cell is not the report's to guess
            raise ReportError(f"{row} on {t}/{sp}: {len(g)} folders hold the same cell (same config and seeds): "
                              f"{', '.join(sorted(g['folder']))}; keep one (move the others out of "
                              f"the results folder) and report again")


COLUMNS = [t for t in TASK_ORDER] + [f"{t}*" for t in TASK_ORDER]  # the paper's columns; * = test split
VALIDATION_COLUMNS = [f"{t}†" for t in TASK_ORDER]  # benchmark 1.0's validation tier (not in the paper's table)
STALE_MARK = " ‡"  # a cell made with another revision or config of its method than would run now († is the validation tier)


SPLIT_ORDER = ("train", "validation", "test")  # the plain table's column groups (the paper's layout: train, test)
SPLIT_MARKS = {"validation": "†", "test": "*"}


def column_of(split: str, task: str) -> str:
    """The table column of a cell: the task (train), task* (test) or task† (validation)."""
    return task + SPLIT_MARKS.get(split, "")


@dataclass
class PaperValues:
    """The paper's table as numbers: rows = methods (the paper's seven first, then any other
    measured method), columns = COLUMNS then VALIDATION_COLUMNS; NaN where a cell has no results.
    The paper's table shows COLUMNS; the intervals, comparisons and per-type tables also show the
    validation columns that hold cells (`columns`)."""

    success: pd.DataFrame          # mean over rounds, %
    success_std: pd.DataFrame      # std over rounds, % (0 for one round)
    first_attempt: pd.DataFrame    # first-attempt success, %
    mean_attempts: pd.DataFrame
    episodes: pd.DataFrame         # episodes per cell (all rounds)
    rounds: pd.DataFrame
    not_run: dict                  # (row, column) -> the reason a cell was not run (its not_run.json)
    stale: dict = field(default_factory=dict)  # (row, column) -> why the stored cell is stale
    folders: dict = field(default_factory=dict)  # (row, column) -> the results folder the cell is read from

    def paper_rows(self) -> list[str]:
        return [r for r in self.success.index if r.split(" @")[0] in PAPER_ROWS]

    def columns(self) -> list[str]:
        """The paper's columns, then the validation columns that hold a cell."""
        return COLUMNS + [c for c in VALIDATION_COLUMNS if c in self.success.columns and self.success[c].notna().any()]


def paper_values(root: Path, warnings: list[str] | None = None, stale: dict | None = None) -> PaperValues:
    """Numbers of the paper's layout from the results below `root` (see results_table); `stale`
    ({folder: reason}) marks those cells."""
    warnings = warnings if warnings is not None else []
    df = load_summaries(root, warnings)
    frames = {}
    stale_cells, folders = {}, {}
    if not df.empty:
        _label_rows(df, warnings, stale)
        df["column"] = [column_of(sp, t) for sp, t in zip(df["split"], df["task"])]
        stale_cells = {(r, c): why for r, c, why in zip(df["row"], df["column"], df["stale"]) if why}
        folders = {(r, c): f for r, c, f in zip(df["row"], df["column"], df["folder"])}  # the last, as the pivots
        for key in ("success_mean", "success_std", "first_attempt_success", "mean_attempts"):
            if key not in df.columns:
                df[key] = float("nan")
        scale = {"success_mean": 100, "success_std": 100, "first_attempt_success": 100}
        for key in ("success_mean", "success_std", "first_attempt_success", "mean_attempts", "episodes", "rounds"):
            vals = df.assign(v=df[key].astype(float) * scale.get(key, 1))
            frames[key] = vals.pivot_table(index="row", columns="column", values="v", aggfunc="last")
    not_run = {}
    for p in stored_files(root, "not_run.json"):
        try:
            d = json.loads(p.read_text())
            not_run[(d["method"], column_of(d["split"], d["task"]))] = str(d.get("reason", ""))
        except (OSError, ValueError, KeyError) as e:
            warnings.append(f"skipped {p}: {e}")
    present = set(frames["success_mean"].index) if frames else set()
    order = {m: i for i, m in enumerate(METHOD_ORDER)}
    rows = sorted(set(PAPER_ROWS) | present,
                  key=lambda r: (r.split(" @")[0] not in PAPER_ROWS, order.get(r.split(" @")[0], 99), r))

    def shaped(key):
        f = frames.get(key, pd.DataFrame())
        return f.reindex(index=rows, columns=COLUMNS + VALIDATION_COLUMNS).astype(float)

    return PaperValues(shaped("success_mean"), shaped("success_std"), shaped("first_attempt_success"),
                       shaped("mean_attempts"), shaped("episodes"), shaped("rounds"), not_run, stale_cells, folders)


def comparisons(values: PaperValues, method: str = "a3d", rivals: tuple[str, ...] = ("heuristic", "dp3"),
                warnings: list[str] | None = None) -> pd.DataFrame:
    """Per column with results for `method` and a rival, on the episodes both ran (paired by seed):
    the two success rates, the difference with its cluster-bootstrap interval and p over the shared
    assemblies (clusters.py: the benchmark's test, `significant`), and the episode-level exact
    McNemar beside it (significance.py: `mcnemar_p`, `mcnemar_significant`; too sure where episodes
    of one assembly move together). One row per (column, rival); a pair whose episode tables cannot
    be read or share no seed is left out with a warning."""
    from .clusters import ClusterError, paired_cluster_comparison
    from .significance import PairingError, episodes_of, paired_comparison

    warnings = warnings if warnings is not None else []
    rows = []
    for col in values.columns():
        for rival in rivals:
            if (method, col) not in values.folders or (rival, col) not in values.folders:
                continue
            a, b = values.folders[(method, col)], values.folders[(rival, col)]
            try:
                ea, eb = episodes_of(a), episodes_of(b)
                c = paired_comparison(ea, eb)
                k = paired_cluster_comparison(ea, eb)
            except (OSError, ValueError, KeyError) as e:  # PairingError, ClusterError are ValueErrors
                kind = ("no shared seed" if isinstance(e, PairingError) else "not pairable over assemblies"
                        if isinstance(e, ClusterError) else "unreadable episodes")
                warnings.append(f"{method} vs {rival} on {col}: not compared ({kind}: {e})")
                continue
            rows.append({"column": col, "method": method, "rival": rival, "pairs": c.pairs, "assemblies": k.assemblies,
                         "method_success": 100 * c.a_success, "rival_success": 100 * c.b_success,
                         "difference": 100 * c.difference, "difference_ci": (100 * k.low, 100 * k.high),
                         "p_value": k.p_value, "significant": k.significant,
                         "method_only": c.a_only, "rival_only": c.b_only,
                         "mcnemar_p": c.p_value, "mcnemar_significant": c.significant})
    return pd.DataFrame(rows)


def cell_intervals(values: PaperValues, over: str = "assemblies") -> pd.DataFrame:
    """(lo, hi) % of every stored cell's success: `over` "assemblies" (the cluster bootstrap,
    clusters.py) or "episodes" (the 95 % Wilson interval over its pooled episodes)."""
    from .clusters import cell_interval
    from .significance import episodes_of, wilson_interval

    if over not in ("assemblies", "episodes"):
        raise ReportError(f"unknown interval {over!r}; valid: assemblies, episodes")
    out = pd.DataFrame(index=values.success.index, columns=values.columns(), dtype=object)
    for (row, col), folder in values.folders.items():
        if col not in out.columns:
            continue
        e = episodes_of(folder)
        if over == "episodes":
            lo, hi = wilson_interval(int(e["success"].sum()), len(e))
        else:
            k = cell_interval(e)
            lo, hi = k.low, k.high
        out.loc[row, col] = (100 * lo, 100 * hi)
    return out


def per_type_table(values: PaperValues) -> dict[str, pd.DataFrame]:
    """Per column: success % per furniture type (rows: methods), with the mean over types (every type
    weighted alike) and the table's pooled number (every episode alike) beside it."""
    from .clusters import per_type
    from .significance import episodes_of

    out = {}
    for col in values.columns():
        rows = {}
        for row in values.success.index:
            if (row, col) not in values.folders:
                continue
            e = episodes_of(values.folders[(row, col)])
            rows[row] = {**(100 * per_type(e)).to_dict(), "pooled": 100 * float(e["success"].astype(bool).mean())}
        if rows:
            t = pd.DataFrame.from_dict(rows, orient="index")
            types = sorted(c for c in t.columns if c not in ("mean over types", "pooled"))
            out[col] = t[types + ["mean over types", "pooled"]]
    return out


def _paper_layout(table: pd.DataFrame) -> pd.DataFrame:
    cols = pd.MultiIndex.from_tuples([(sp, t) for sp in ("train", "test") for t in TASK_ORDER], names=["split", "task"])
    have = list(table.index) if not table.empty else []
    present = {r.split(" @")[0] for r in have}
    rows = [r for r in PAPER_ROWS if r not in present] + have
    order = {m: i for i, m in enumerate(METHOD_ORDER)}
    rows = sorted(rows, key=lambda r: (r.split(" @")[0] not in PAPER_ROWS, order.get(r.split(" @")[0], len(order)), r))
    out = table.reindex(index=rows, columns=cols) if not table.empty else pd.DataFrame(index=rows, columns=cols)
    return out.fillna(NOT_RUN).replace("", NOT_RUN)


def to_markdown(table: pd.DataFrame, metric: str = "success") -> str:
    head = "| method | " + " | ".join(f"{t}{SPLIT_MARKS.get(sp, '')}" for sp, t in table.columns) + " |"
    sep = "|---|" + "---|" * len(table.columns)
    lines = [head, sep]
    for m, row in table.iterrows():
        lines.append(f"| {m} | " + " | ".join("" if pd.isna(v) else str(v) for v in row.values) + " |")
    return "\n".join(lines) + "\n\n" + _legend(metric)



def _legend(metric: str) -> str:
    what = {"success": "success %, mean ± std over rounds, or (n=episodes) for one round",
            "mean_attempts": "mean attempts per episode (n=episodes)",
            "median_max_translation_cm": "median over attempts of the base's largest translation, cm (n=episodes)",
            "median_max_rotation_deg": "median over attempts of the base's largest rotation, deg (n=episodes)"}
    unit = what.get(metric, f"{metric.replace('_', ' ')} % (n=episodes)")
    return f"(† = validation tier, * = test tier: furniture types unseen in training; {unit})"
