"""The threshold study written out (`a3d-bench report --thresholds`): per column of the table, every
row's success bounds at 0.5x-2x the motion thresholds (thresholds.py) as Markdown, the sentences
naming a ranking that changes inside that range, and a figure with one panel per column in the
manner of rliable's performance profiles (success against the threshold scale, one line per row,
the band between the bounds shaded)."""
from __future__ import annotations

from pathlib import Path

import pandas as pd

from .table import PaperValues
from .thresholds import SCALES, ThresholdError, ranking_changes, threshold_curve


def curves(values: PaperValues, rows: list[str] | None = None,
           scales: tuple[float, ...] = SCALES) -> dict[str, dict[str, pd.DataFrame]]:
    """{column: {row: threshold_curve}} for the stored cells of `rows` (default: every row)."""
    from .cell import read_cell

    rows = rows or list(values.success.index)
    out: dict[str, dict[str, pd.DataFrame]] = {}
    for col in values.columns():
        for row in rows:
            folder = values.folders.get((row, col))
            if folder is None:
                continue
            c = read_cell(folder)
            if "task_config" not in c.config:
                raise ThresholdError(f"{folder}: its config records no task_config, so its thresholds are unknown")
            out.setdefault(col, {})[row] = threshold_curve(c.episodes, c.attempts, c.config["task_config"], scales)
    return out


def _bounds(lo: float, hi: float) -> str:
    return f"{lo:.1f}" if abs(hi - lo) < 0.05 else f"{lo:.1f}–{hi:.1f}"


def thresholds_markdown(all_curves: dict[str, dict[str, pd.DataFrame]], figure: str | None = None) -> str:
    lines = ["# Success at other motion thresholds", "",
             "Success % recomputed from the stored attempts with both motion thresholds (the base's translation and "
             "rotation) scaled by the column head; `a-b` is a bound: below 1x an episode whose stored success no "
             "longer passes would have gone on with attempts that were never run, above 1x an attempt stopped at the "
             "protocol's threshold would have gone on (a3d_bench/results/thresholds.py). Above 1x only a re-run "
             "measures it."]
    if figure:
        lines += ["", f"![success against the threshold scale]({figure})"]
    changed = []
    for col, per_row in all_curves.items():
        scales = list(next(iter(per_row.values()))["scale"])
        lines += ["", f"## {col}", "", "| method | " + " | ".join(f"{s:g}x" for s in scales) + " |",
                  "|---|" + "---:|" * len(scales)]
        for row, c in per_row.items():
            lines.append(f"| {row} | " + " | ".join(_bounds(lo, hi) for lo, hi in zip(c["lower"], c["upper"])) + " |")
        for sentence in ranking_changes(per_row):
            changed.append(f"{col}: {sentence}")
    lines += ["", "## Rankings that change inside 0.5x-2x", ""]
    lines += [f"- {s}" for s in changed] or ["- none"]
    return "\n".join(lines) + "\n"


def thresholds_figure(all_curves: dict[str, dict[str, pd.DataFrame]], path: Path) -> Path:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    cols = list(all_curves)
    ncol = min(4, len(cols)) or 1
    nrow = (len(cols) + ncol - 1) // ncol or 1
    fig, axes = plt.subplots(nrow, ncol, figsize=(3.2 * ncol, 2.8 * nrow), squeeze=False, sharey=True)
    for ax, col in zip(axes.flat, cols):
        for row, c in all_curves[col].items():
            strict = c[c["scale"] <= 1.0]  # the lower bound is the exact part here; above 1x only a band
            line, = ax.plot(strict["scale"], strict["lower"], lw=1.4, marker=".", ms=3, label=row)
            ax.fill_between(c["scale"], c["lower"], c["upper"], color=line.get_color(), alpha=0.10, lw=0)
        ax.axvline(1.0, color="0.5", lw=0.8, ls=":")
        ax.set_xscale("log", base=2)
        ax.set_xticks([0.5, 1, 2], ["0.5x", "1x", "2x"])
        ax.set_title(col, fontsize=10)
        ax.set_ylim(0, 100)
    for ax in axes.flat[len(cols):]:
        ax.axis("off")
    for ax in axes[:, 0]:
        ax.set_ylabel("success %")
    handles, labels = axes.flat[0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="lower center", ncol=min(7, len(labels)), fontsize=8, frameon=False)
    fig.suptitle("success vs motion-threshold scale: line = lower bound (<= 1x), band = up to the upper bound; "
                 "above 1x only a re-run measures it", fontsize=9)
    fig.tight_layout(rect=(0, 0.06, 1, 0.96))
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path
