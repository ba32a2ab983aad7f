"""The paper-style results table (pandas): a metric (default success) per method x (split, task) from stored results."""
from __future__ import annotations

import json
from pathlib import Path

import pandas as pd

TASK_ORDER = ["screw", "push", "pull", "pickup"]
METHOD_ORDER = ["none", "random", "heuristic", "dp3", "llm", "a3d-no-topk", "a3d-no-adapt", "a3d", "oracle"]


def load_summaries(root: Path) -> pd.DataFrame:
    rows = [json.loads(p.read_text()) for p in sorted(Path(root).rglob("summary.json"))]
    return pd.DataFrame(rows)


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


def results_table(root: Path, metric: str = "success") -> pd.DataFrame:
    """Rows: methods; columns: (split, task); cells: `metric` (success: 'mean ± std' in percent over
    rounds, or 'value (n=episodes)' for one round)."""
    if metric not in METRICS:
        raise ReportError(f"unknown metric {metric!r}; valid: {', '.join(METRICS)}")
    df = load_summaries(root)
    if df.empty:
        return df
    if METRICS[metric][0] not in df.columns:
        df[METRICS[metric][0]] = float("nan")
    df["cell"] = [_cell(metric, row) for _, row in df.iterrows()]
    table = df.pivot_table(index="method", columns=["split", "task"], values="cell", aggfunc="last")
    cols = [(sp, t) for sp in ("train", "test") for t in TASK_ORDER if (sp, t) in table.columns]
    rows = [m for m in METHOD_ORDER if m in table.index] + sorted(set(table.index) - set(METHOD_ORDER))
    return table.reindex(index=rows, columns=pd.MultiIndex.from_tuples(cols, names=["split", "task"]))


def to_markdown(table: pd.DataFrame, metric: str = "success") -> str:
    head = "| method | " + " | ".join(f"{t}{'*' if sp == 'test' else ''}" for sp, t in table.columns) + " |"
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
    return f"(* = test split: furniture types unseen in training; {unit})"
