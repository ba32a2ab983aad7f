"""Success per hidden parameter: where each method's success comes from, bin by bin of every hidden
parameter the episodes drew (tasks/hidden.py), from stored evaluation results.

Each episode's row holds its hidden draw as `hidden_<name>` labels (never observed by a method).
A parameter drawn from a range is cut into `bins` equal-width bins of its prior's range (so the
bins are the same whatever the sample); one drawn from `choices` gets one bin per choice. Per bin,
method and split: the episodes, the success and the first-attempt success (%), and `gain`, the
points won after the first attempt (success - first-attempt success): where adaptation helps.

    from a3d_bench import results
    from a3d_bench.results.by_hidden import breakdown, to_markdown
    episodes, _ = results.load_many("leaderboard/v0.3/cells")
    print(to_markdown(breakdown(episodes, "push")))
"""
from __future__ import annotations

import numpy as np
import pandas as pd

from ..methods.registry import METHOD_ORDER


class BreakdownError(ValueError):
    """Results that cannot be broken down as asked (no episodes of the task, no hidden labels)."""


def _bin_of(param, values: np.ndarray, bins: int) -> tuple[np.ndarray, list[str]]:
    """(each value's bin index, the bins' labels): equal-width bins of a range parameter's prior
    range, one bin per choice of a choice parameter."""
    if param.choices:
        choices = np.asarray(param.choices, dtype=float)
        return np.abs(values[:, None] - choices[None]).argmin(1), [f"{c:g}" for c in param.choices]
    edges = np.linspace(param.lo, param.hi, bins + 1)
    labels = [f"[{a:.3g}, {b:.3g}{']' if i == bins - 1 else ')'}" for i, (a, b) in enumerate(zip(edges, edges[1:]))]
    return np.clip(np.searchsorted(edges, values, side="right") - 1, 0, bins - 1), labels


def breakdown(episodes: pd.DataFrame, task: str, bins: int = 3) -> pd.DataFrame:
    """One row per (parameter, bin, method, split) of `task`'s episodes (results.load_many's table):
    episodes, success, first_attempt_success and gain in %. Bins without episodes are left out."""
    from ..tasks import TASKS
    from ..tasks.defaults import TASK_DEFAULTS

    if task not in TASKS:
        raise BreakdownError(f"unknown task {task!r}; valid: {', '.join(TASKS)}")
    if bins < 1:
        raise BreakdownError(f"bins must be >= 1, got {bins}")
    eps = episodes[episodes["task"] == task]
    if eps.empty:
        raise BreakdownError(f"no episodes of task {task!r} in these results (tasks: "
                             f"{', '.join(sorted(map(str, episodes['task'].unique()))) or 'none'})")
    parts = []
    for param in TASK_DEFAULTS[task].hidden_prior:
        col = f"hidden_{param.name}"
        if col not in eps:
            raise BreakdownError(f"the results hold no {col!r} labels: they predate benchmark v0.3's hidden "
                                 f"parameters; evaluate again")
        idx, order = _bin_of(param, eps[col].to_numpy(float), bins)
        g = (eps.assign(parameter=param.name, bin_index=idx)
             .groupby(["parameter", "bin_index", "method", "split"])
             .agg(episodes=("success", "size"), success=("success", "mean"),
                  first_attempt_success=("first_attempt_success", "mean"))
             .reset_index())
        g.insert(2, "bin", [order[i] for i in g["bin_index"]])
        parts.append(g)
    out = pd.concat(parts, ignore_index=True)
    out[["success", "first_attempt_success"]] *= 100.0
    out["gain"] = out["success"] - out["first_attempt_success"]
    return out


def _method_key(m: str) -> tuple:
    return (METHOD_ORDER.index(m) if m in METHOD_ORDER else len(METHOD_ORDER), m)


def to_markdown(table: pd.DataFrame) -> str:
    """Per split, one Markdown table: a row per (parameter, bin) with its episodes per method, a
    column per method holding `success (first attempt)`."""
    blocks = []
    for split in sorted(table["split"].unique(), key=lambda s: (s != "train", s)):
        t = table[table["split"] == split]
        methods = sorted(t["method"].unique(), key=_method_key)
        t = t.assign(cell=[f"{s:.0f} ({f:.0f})" for s, f in zip(t["success"], t["first_attempt_success"])])
        keys = ["parameter", "bin_index", "bin"]
        wide = t.pivot_table(index=keys, columns="method", values="cell", aggfunc="first").sort_index()
        n = t.groupby(keys)["episodes"].agg(lambda s: "/".join(map(str, sorted(set(s)))))
        header = "| parameter | bin | episodes | " + " | ".join(methods) + " |"
        lines = [f"{'Test' if split == 'test' else 'Train'} split (success % (first-attempt %)):", "", header,
                 "|" + "---|" * (3 + len(methods))]
        for key, row in wide.iterrows():
            cells = [row.get(m) if isinstance(row.get(m), str) else "" for m in methods]
            lines.append(f"| {key[0]} | {key[2]} | {n.loc[key]} | " + " | ".join(cells) + " |")
        blocks.append("\n".join(lines))
    return "\n\n".join(blocks)


def breakdown_report(runs, bins: int = 3) -> str:
    """`report --by-hidden`: one Markdown section per task present under `runs` (results folders),
    in the registry's task order."""
    from . import load_many
    from ..tasks.registration import TASKS

    episodes, _ = load_many(runs)
    present = [t for t in TASKS if t in set(episodes["task"])]
    return "\n\n".join(f"## {t}\n\n{to_markdown(breakdown(episodes, t, bins))}" for t in present)
