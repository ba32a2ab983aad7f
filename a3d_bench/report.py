"""The paper-style results table (pandas): success rate per method x (split, task) from stored results."""
from __future__ import annotations

import json
from pathlib import Path

import pandas as pd

TASK_ORDER = ["screw", "push", "pull", "pickup"]
METHOD_ORDER = ["none", "random", "heuristic", "dp3", "llm", "a3d-no-topk", "a3d-no-adapt", "a3d", "oracle"]


def load_summaries(root: Path) -> pd.DataFrame:
    rows = [json.loads(p.read_text()) for p in sorted(Path(root).rglob("summary.json"))]
    return pd.DataFrame(rows)


def results_table(root: Path) -> pd.DataFrame:
    """Rows: methods; columns: (split, task); cells: 'mean +- std' success in percent."""
    df = load_summaries(root)
    if df.empty:
        return df
    df["cell"] = [f"{100 * m:.1f} ± {100 * s:.1f}" if r > 1 else f"{100 * m:.1f} (n={n})"
                  for m, s, r, n in zip(df["success_mean"], df["success_std"], df["rounds"], df["episodes"])]
    table = df.pivot_table(index="method", columns=["split", "task"], values="cell", aggfunc="last")
    cols = [(sp, t) for sp in ("train", "test") for t in TASK_ORDER if (sp, t) in table.columns]
    rows = [m for m in METHOD_ORDER if m in table.index] + sorted(set(table.index) - set(METHOD_ORDER))
    return table.reindex(index=rows, columns=pd.MultiIndex.from_tuples(cols, names=["split", "task"]))


def to_markdown(table: pd.DataFrame) -> str:
    head = "| method | " + " | ".join(f"{t}{'*' if sp == 'test' else ''}" for sp, t in table.columns) + " |"
    sep = "|---|" + "---|" * len(table.columns)
    lines = [head, sep]
    for m, row in table.iterrows():
        lines.append(f"| {m} | " + " | ".join("" if pd.isna(v) else str(v) for v in row.values) + " |")
    return "\n".join(lines) + "\n\n(* = test split: furniture types unseen in training; success %, mean ± std over rounds, or (n=episodes) for one round)"
