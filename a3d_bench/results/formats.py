"""The paper's Table 1 written out: Markdown, CSV, LaTeX and a matplotlib figure, from the
numbers of `report.paper_values`. Cells: success % as mean ± std over rounds; the best of the
paper's method rows in each column in bold (other measured rows, e.g. the oracle, are listed
below them and never bolded); test columns starred; a cell without results is "not run".
"""
from __future__ import annotations

import math
from pathlib import Path

import pandas as pd

from .table import COLUMNS, NOT_RUN, STALE_MARK, PaperValues

TABLE_FILES = ("table1.md", "table1.csv", "table1.tex", "table1.png", "first_attempt.md", "mean_attempts.md",
               "significance.md")
NOT_SIGNIFICANT = " ⁿˢ"  # a rival's cell whose difference from A3D's is not significant at 5 % (paired)


def _best(values: PaperValues, frame: pd.DataFrame, higher: bool = True) -> dict[str, set[str]]:
    """Per column, the paper rows holding its best value (ties all bold)."""
    rows = values.paper_rows()
    out = {}
    for col in COLUMNS:
        v = frame.loc[rows, col].dropna() if rows else pd.Series(dtype=float)
        if len(v):
            target = v.max() if higher else v.min()
            out[col] = set(v.index[(v - target).abs() < 1e-9])
    return out


def _fmt(mean: float, std: float | None, rounds: float | None, digits: int = 1) -> str:
    if math.isnan(mean):
        return NOT_RUN
    if std is not None and rounds is not None and not math.isnan(rounds) and rounds > 1:
        return f"{mean:.{digits}f} ± {std:.{digits}f}"
    return f"{mean:.{digits}f}"


def _cells(values: PaperValues, frame: pd.DataFrame, std: pd.DataFrame | None, bold: str, digits: int = 1,
           higher: bool = True, mark: str = STALE_MARK) -> pd.DataFrame:
    best = _best(values, frame, higher)
    mixed = values.episodes.stack().dropna().nunique() > 1
    out = pd.DataFrame(index=frame.index, columns=COLUMNS, dtype=object)
    for r in frame.index:
        for c in COLUMNS:
            text = _fmt(frame.loc[r, c], None if std is None else std.loc[r, c], values.rounds.loc[r, c], digits)
            if text != NOT_RUN and r in best.get(c, ()):
                text = bold.format(text)
            if text != NOT_RUN and (r, c) in values.stale:
                text += mark
            if text != NOT_RUN and mixed:  # cells of other sizes: each says its own
                text += f" (n={int(values.episodes.loc[r, c])})"
            out.loc[r, c] = text
    return out


def _md(cells: pd.DataFrame, values: PaperValues, legend: str) -> str:
    lines = ["| method | " + " | ".join(COLUMNS) + " |", "|---|" + "---:|" * len(COLUMNS)]
    paper = set(values.paper_rows())
    separated = False
    for r in cells.index:
        if r not in paper and not separated:  # reference rows (none, oracle, ...) below the paper's
            lines.append("| *reference rows (not in the paper)* |" + " |" * len(COLUMNS))
            separated = True
        lines.append(f"| {r} | " + " | ".join(cells.loc[r]) + " |")
    notes = "\n".join(n for n in (_not_run_notes(values), _stale_notes(values)) if n)
    return "\n".join(lines) + "\n\n" + legend + ("\n\n" + notes if notes else "") + "\n"


def _stale_notes(values: PaperValues) -> str:
    if not values.stale:
        return ""
    lines = [f"- {STALE_MARK.strip()} stale: made with another revision or config of the method than would run now "
             f"(`a3d-bench benchmark --rerun-stale` re-runs it):"]
    lines += [f"  - {r} {c}: {why}" for (r, c), why in sorted(values.stale.items())]
    return "\n".join(lines)


def _not_run_notes(values: PaperValues) -> str:
    reasons: dict[str, str] = {}
    for (method, _col), reason in sorted(values.not_run.items()):
        reasons.setdefault(method, reason if len(reason) <= 240 else reason[:237] + "...")
    return "\n".join(f"- {m}: not run — {why}" for m, why in reasons.items())


def _episodes_note(values: PaperValues) -> str:
    eps = values.episodes.stack().dropna()
    rounds = values.rounds.stack().dropna()
    if eps.empty:
        return ""
    per = sorted({int(e / r) for e, r in zip(eps, rounds.reindex(eps.index))})
    return (f"{'/'.join(str(int(r)) for r in sorted(set(rounds)))} round(s) x "
            f"{'/'.join(str(p) for p in per)} episodes per cell")


def success_markdown(values: PaperValues) -> str:
    legend = (f"Success rate (%), mean ± std over rounds ({_episodes_note(values)}); * = test split (furniture "
              f"types unseen in training); bold = best of the paper's methods per column.")
    cells = _cells(values, values.success, values.success_std, "**{}**")
    ns = _not_significant(values) & set(cells.stack().index)
    for r, c in ns:
        if cells.loc[r, c] != NOT_RUN:
            cells.loc[r, c] += NOT_SIGNIFICANT
    if ns:
        legend += (f"{NOT_SIGNIFICANT} = the heuristic's or DP3's cell does not differ from A3D's significantly at 5 % "
                   f"(paired by episode seed, exact McNemar; significance.md).")
    return _md(cells, values, legend)


def first_attempt_markdown(values: PaperValues) -> str:
    legend = f"First-attempt success (%), all rounds pooled ({_episodes_note(values)}); * = test split."
    return _md(_cells(values, values.first_attempt, None, "**{}**"), values, legend)


def mean_attempts_markdown(values: PaperValues) -> str:
    legend = (f"Mean attempts per episode (up to 3; fewer is better), all rounds pooled "
              f"({_episodes_note(values)}); * = test split.")
    return _md(_cells(values, values.mean_attempts, None, "**{}**", digits=2, higher=False), values, legend)


def success_csv(values: PaperValues) -> str:
    """Columns method, screw, push, pull, pickup, screw*, ...: mean success in %, empty = not run."""
    df = values.success.round(2)
    n = values.episodes.rename(columns=lambda c: f"{c} episodes")
    df = pd.concat([df, n.astype("Int64")], axis=1)[[x for c in COLUMNS for x in (c, f"{c} episodes")]]
    df.index.name = "method"
    return df.reset_index().to_csv(index=False)


def success_latex(values: PaperValues) -> str:
    cells = _cells(values, values.success, values.success_std, r"\textbf{{{}}}", mark=r"$^\dagger$")
    cells = cells.map(lambda s: s.replace("±", r"$\pm$") if isinstance(s, str) else s)
    head = " & ".join(["Method"] + [c.replace("*", "$^*$") for c in COLUMNS]) + r" \\"
    lines = [r"\begin{tabular}{l" + "c" * len(COLUMNS) + "}", r"\toprule",
             r" & \multicolumn{4}{c}{Train categories} & \multicolumn{4}{c}{Test categories (unseen)} \\",
             r"\cmidrule(lr){2-5} \cmidrule(lr){6-9}", head, r"\midrule"]
    paper = set(values.paper_rows())
    ruled = False
    for r in cells.index:
        if r not in paper and not ruled:
            lines.append(r"\midrule")
            ruled = True
        name = r.replace("_", r"\_")
        lines.append(" & ".join([name] + [c.replace("not run", "--") for c in cells.loc[r]]) + r" \\")
    lines += [r"\bottomrule", r"\end{tabular}"]
    return "\n".join(lines) + "\n"


def success_figure(values: PaperValues, path: Path) -> Path:
    """Grouped bars: success per method and task, train and test side by side, std error bars."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np

    rows = [r for r in values.success.index if values.success.loc[r].notna().any()]
    tasks = COLUMNS[:4]
    fig, axes = plt.subplots(1, 2, figsize=(12, 4.2), sharey=True)
    width = 0.8 / max(len(rows), 1)
    cmap = plt.get_cmap("tab10")
    for ax, test in zip(axes, (False, True)):
        cols = [f"{t}*" if test else t for t in tasks]
        x = np.arange(len(cols))
        for k, r in enumerate(rows):
            mean = values.success.loc[r, cols].to_numpy(dtype=float)
            std = values.success_std.loc[r, cols].fillna(0).to_numpy(dtype=float)
            ax.bar(x + (k - (len(rows) - 1) / 2) * width, np.nan_to_num(mean), width, yerr=std,
                   label=r, color=cmap(k % 10), capsize=2, error_kw={"linewidth": 0.8})
            for xi, m in zip(x, mean):
                if np.isnan(m):
                    ax.text(xi + (k - (len(rows) - 1) / 2) * width, 1, "n/r", rotation=90, ha="center",
                            va="bottom", fontsize=6, color="0.4")
        ax.set_xticks(x, cols)
        ax.set_title("test categories (unseen furniture types)" if test else "train categories")
        ax.set_ylim(0, 105)
        ax.grid(axis="y", alpha=0.3)
    axes[0].set_ylabel("success (%)")
    axes[1].legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=8, frameon=False)
    fig.suptitle(f"a3d-bench v0.3: success per method and task ({_episodes_note(values)}; n/r = not run)",
                 fontsize=10)
    fig.tight_layout()
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=130)
    plt.close(fig)
    return path


def _not_significant(values: PaperValues) -> set[tuple[str, str]]:
    """(rival row, column) pairs whose paired difference from A3D is not significant at 5 %."""
    from .table import comparisons

    comp = comparisons(values)
    return set() if comp.empty else {(r, c) for r, c, sig in zip(comp["rival"], comp["column"], comp["significant"])
                                     if not sig}


def significance_markdown(values: PaperValues) -> str:
    """Every cell's 95 % Wilson interval, then A3D against the heuristic and DP3 per column, paired
    by episode seed (exact McNemar)."""
    from .table import cell_intervals, comparisons
    from .significance import ALPHA

    iv = cell_intervals(values)
    lines = ["# How sure the table is", "",
             "Success % with its 95 % Wilson interval over the cell's pooled episodes (all rounds):", "",
             "| method | " + " | ".join(COLUMNS) + " |", "|---|" + "---:|" * len(COLUMNS)]
    for r in iv.index:
        if iv.loc[r].isna().all():
            continue
        cells = []
        for c in COLUMNS:
            v = iv.loc[r, c]
            cells.append("" if not isinstance(v, tuple) else f"{values.success.loc[r, c]:.1f} [{v[0]:.1f}, {v[1]:.1f}]")
        lines.append(f"| {r} | " + " | ".join(cells) + " |")
    comp = comparisons(values)
    lines += ["", f"A3D against each rival, paired by episode seed: the discordant episodes (solved by one of the "
                  f"two only) and the exact McNemar p-value; significant at {ALPHA:g} marked yes.", "",
              "| column | rival | pairs | a3d % | rival % | difference | a3d only | rival only | p | significant |",
              "|---|---|---:|---:|---:|---:|---:|---:|---:|---|"]
    for _, x in comp.iterrows():
        lines.append(f"| {x['column']} | {x['rival']} | {x['pairs']} | {x['method_success']:.1f} | "
                     f"{x['rival_success']:.1f} | {x['difference']:+.1f} | {x['method_only']} | {x['rival_only']} | "
                     f"{x['p_value']:.3g} | {'yes' if x['significant'] else 'no'} |")
    return "\n".join(lines) + "\n"


def publish(values: PaperValues, out_dir: Path) -> list[Path]:
    """Write TABLE_FILES into out_dir; returns their paths."""
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    texts = {"table1.md": success_markdown(values), "table1.csv": success_csv(values),
             "table1.tex": success_latex(values), "first_attempt.md": first_attempt_markdown(values),
             "mean_attempts.md": mean_attempts_markdown(values), "significance.md": significance_markdown(values)}
    paths = []
    for name, text in texts.items():
        (out_dir / name).write_text(text)
        paths.append(out_dir / name)
    paths.append(success_figure(values, out_dir / "table1.png"))
    return paths
