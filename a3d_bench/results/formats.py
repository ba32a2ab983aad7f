"""The paper's Table 1 written out: Markdown, CSV, LaTeX and a matplotlib figure, from the
numbers of `report.paper_values`. Cells: success % as mean ± std over rounds; the best of the
paper's method rows in each column in bold (other measured rows, e.g. the oracle, are listed
below them and never bolded); test columns starred; a cell without results is "not run".
"""
from __future__ import annotations

import math
from pathlib import Path

import pandas as pd

from .table import COLUMNS, NOT_RUN, STALE_MARK, TASK_ORDER, VALIDATION_COLUMNS, PaperValues

TABLE_FILES = ("table1.md", "table1.csv", "table1.tex", "table1.png", "first_attempt.md", "mean_attempts.md",
               "significance.md", "per_type.md", "validation.md", "thresholds.md", "thresholds.png")
START_POSE_NOTE = ("Every method that proposes supports executes the first of its candidates whose start pose is clear "
                   "of the observed scene (the start-pose rule, docs/protocol.md); llm answers once and the oracles "
                   "simulate theirs.")
SELECTION_COLUMNS = list(TASK_ORDER) + VALIDATION_COLUMNS  # validation.md: train beside the validation tier
NOT_SIGNIFICANT = " ⁿˢ"  # a rival's cell whose difference from A3D's is not significant at 5 % (paired)


def _best(values: PaperValues, frame: pd.DataFrame, higher: bool = True,
          columns: list[str] = COLUMNS) -> dict[str, set[str]]:
    """Per column, the paper rows holding its best value (ties all bold)."""
    rows = values.paper_rows()
    out = {}
    for col in columns:
        v = frame.loc[rows, col].dropna() if rows and col in frame.columns else pd.Series(dtype=float)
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
           higher: bool = True, mark: str = STALE_MARK, columns: list[str] = COLUMNS) -> pd.DataFrame:
    best = _best(values, frame, higher, columns)
    mixed = values.episodes.stack().dropna().nunique() > 1  # any two cells of the results differ in size
    out = pd.DataFrame(index=frame.index, columns=columns, dtype=object)
    for r in frame.index:
        for c in columns:
            if c not in frame.columns:
                out.loc[r, c] = NOT_RUN
                continue
            text = _fmt(frame.loc[r, c], None if std is None else std.loc[r, c], values.rounds.loc[r, c], digits)
            if text != NOT_RUN and r in best.get(c, ()):
                text = bold.format(text)
            if text != NOT_RUN and (r, c) in values.stale:
                text += mark
            if text != NOT_RUN and mixed:  # cells of other sizes: each says its own
                text += f" (n={int(values.episodes.loc[r, c])})"
            out.loc[r, c] = text
    return out


def _md(cells: pd.DataFrame, values: PaperValues, legend: str, final_runs: dict | None = None) -> str:
    """The table (the columns of `cells`); with `final_runs` ({method: final runs in the test-tier
    ledger}) a last column says each row's number of final runs."""
    extra = final_runs is not None
    columns = list(cells.columns)
    lines = ["| method | " + " | ".join(columns) + (" | final runs |" if extra else " |"),
             "|---|" + "---:|" * (len(columns) + extra)]
    paper = set(values.paper_rows())
    separated = False
    for r in cells.index:
        if r not in paper and not separated:  # reference rows (none, oracle, ...) below the paper's
            lines.append("| *reference rows (not in the paper)* |" + " |" * (len(columns) + extra))
            separated = True
        runs = f" | {final_runs.get(r.split(' @')[0], 0)}" if extra else ""
        lines.append(f"| {r} | " + " | ".join(cells.loc[r]) + runs + " |")
    notes = "\n".join(n for n in (_not_run_notes(values), _stale_notes(values)) if n)
    return "\n".join(lines) + "\n\n" + legend + ("\n\n" + notes if notes else "") + "\n"


def _stale_notes(values: PaperValues) -> str:
    if not values.stale:
        return ""
    lines = [f"- {STALE_MARK.strip()} stale: made with another revision or config of the method than would run now "
             f"(`a3d-bench benchmark --rerun-stale` re-runs it):"]
    lines += [f"  - {r} {c}: {why}" for (r, c), why in sorted(values.stale.items())]
    return "\n".join(lines)


def _shortened(text: str, limit: int) -> str:
    """`text`, or its words up to `limit` characters and "..." (never cut inside a word)."""
    if len(text) <= limit:
        return text
    cut = text[:limit - 3].rsplit(" ", 1)[0].rstrip(" ,;:")
    return cut + "..."


def _not_run_notes(values: PaperValues) -> str:
    reasons: dict[str, str] = {}
    for (method, _col), reason in sorted(values.not_run.items()):
        reasons.setdefault(method, _shortened(reason, 240))
    return "\n".join(f"- {m}: not run — {why}" for m, why in reasons.items())


def _episodes_note(values: PaperValues) -> str:
    eps = values.episodes.stack().dropna()
    rounds = values.rounds.stack().dropna()
    if eps.empty:
        return ""
    per = sorted({int(e / r) for e, r in zip(eps, rounds.reindex(eps.index))})
    return (f"{'/'.join(str(int(r)) for r in sorted(set(rounds)))} round(s) x "
            f"{'/'.join(str(p) for p in per)} episodes per cell")


def _threshold_sentence(changes: list[str]) -> str:
    """The caption's sentence on the rankings that change inside 0.5x-2x the motion thresholds."""
    shown = "; ".join(changes[:3]) + ("; ..." if len(changes) > 3 else "")
    return (f" Inside 0.5x-2x the motion thresholds the order of two rows changes in {len(changes)} place(s) "
            f"(thresholds.md): {shown}.")


def success_markdown(values: PaperValues, final_runs: dict | None = None,
                     threshold_changes: list[str] | None = None) -> str:
    """The paper's table; with `threshold_changes` (ranking_changes' sentences, "COLUMN: ...") the
    caption says where a ranking changes inside 0.5x-2x the motion thresholds."""
    legend = (f"Success rate (%), mean ± std over rounds ({_episodes_note(values)}); * = test split (furniture "
              f"types unseen in training); bold = best of the paper's methods per column. {START_POSE_NOTE}")
    cells = _cells(values, values.success, values.success_std, "**{}**")
    ns = _not_significant(values) & set(cells.stack().index)
    for r, c in ns:
        if cells.loc[r, c] != NOT_RUN:
            cells.loc[r, c] += NOT_SIGNIFICANT
    if ns:
        legend += (f"{NOT_SIGNIFICANT} = the heuristic's or DP3's cell does not differ from A3D's significantly: the "
                   f"95 % interval of the paired difference over the column's assemblies holds 0 (cluster bootstrap; "
                   f"significance.md).")
    if final_runs is not None:
        legend += " final runs = the row's runs on the locked test tier in its ledger (test-ledger.jsonl)."
    if threshold_changes:
        legend += _threshold_sentence(threshold_changes)
    elif threshold_changes is not None:
        legend += " Inside 0.5x-2x the motion thresholds no two rows change order (thresholds.md)."
    return _md(cells, values, legend, final_runs)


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
    from .. import BENCHMARK_VERSION

    fig.suptitle(f"a3d-bench benchmark {BENCHMARK_VERSION}: success per method and task ({_episodes_note(values)}; n/r = not run)",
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


def _iv(v) -> str:
    return "" if not isinstance(v, tuple) else f"[{v[0]:.1f}, {v[1]:.1f}]"


def significance_markdown(values: PaperValues) -> str:
    """Every cell's 95 % interval over assemblies (cluster bootstrap) and over episodes (Wilson), then
    A3D against the heuristic and DP3 per column: the paired difference with its interval over the
    shared assemblies, and the episode-level exact McNemar beside it."""
    from .clusters import CONFIDENCE, RESAMPLES, SEED, format_p
    from .table import cell_intervals, comparisons
    from .significance import ALPHA

    by_assembly, by_episode = cell_intervals(values, "assemblies"), cell_intervals(values, "episodes")
    cols = values.columns()  # the paper's, then the validation tier's (†) where it has cells
    lines = ["# How sure the table is", "",
             f"Success % with its {100 * CONFIDENCE:g} % interval over assemblies (a cluster bootstrap: the column's "
             f"assemblies resampled with all their episodes, {RESAMPLES:,} resamples, seed {SEED}, percentile), "
             f"then over episodes (Wilson, as if the episodes were independent):", "",
             "| method | " + " | ".join(cols) + " |", "|---|" + "---:|" * len(cols)]
    for r in by_assembly.index:
        if by_assembly.loc[r].isna().all():
            continue
        cells = []
        for c in cols:
            a, e = by_assembly.loc[r, c], by_episode.loc[r, c]
            cells.append("" if not isinstance(a, tuple) else
                         f"{values.success.loc[r, c]:.1f} {_iv(a)} ({_iv(e).strip('[]')})")
        lines.append(f"| {r} | " + " | ".join(cells) + " |")
    comp = comparisons(values)
    lines += ["", "(a cell: success [interval over assemblies] (Wilson interval over episodes))", "",
              f"A3D against each rival on the same episodes: the difference with its {100 * CONFIDENCE:g} % interval "
              f"and two-sided bootstrap p over the shared assemblies (the benchmark's test: significant where the "
              f"interval leaves out 0), and beside it the episode-level exact McNemar (significant at {ALPHA:g}), "
              f"which treats episodes of one assembly as independent.", "",
              "| column | rival | assemblies | pairs | a3d % | rival % | difference [interval over assemblies] | p "
              "(assemblies) | significant | a3d only | rival only | p (McNemar) | significant (McNemar) |",
              "|---|---|---:|---:|---:|---:|---:|---:|---|---:|---:|---:|---|"]
    for _, x in comp.iterrows():
        lines.append(f"| {x['column']} | {x['rival']} | {x['assemblies']} | {x['pairs']} | {x['method_success']:.1f} | "
                     f"{x['rival_success']:.1f} | {x['difference']:+.1f} {_iv(x['difference_ci'])} | "
                     f"{format_p(x['p_value'])} | "
                     f"{'yes' if x['significant'] else 'no'} | {x['method_only']} | {x['rival_only']} | "
                     f"{x['mcnemar_p']:.3g} | {'yes' if x['mcnemar_significant'] else 'no'} |")
    return "\n".join(lines) + "\n"


def validation_markdown(values: PaperValues, threshold_changes: list[str] | None = None) -> str:
    """Success on the train tier beside the validation tier (task†): the tier every selection,
    recipe and threshold decision is made on (docs/protocol.md), in the paper table's rows."""
    legend = (f"Success rate (%), mean ± std over rounds ({_episodes_note(values)}); † = validation tier (furniture "
              f"types unseen in training, used for every selection; the test tier is in table1.md); bold = best "
              f"of the paper's methods per column. {START_POSE_NOTE}")
    if threshold_changes:
        legend += _threshold_sentence(threshold_changes)
    elif threshold_changes is not None:
        legend += " Inside 0.5x-2x the motion thresholds no two rows change order (thresholds.md)."
    return "# Train and validation tiers\n\n" + _md(
        _cells(values, values.success, values.success_std, "**{}**", columns=SELECTION_COLUMNS), values, legend)


def per_type_markdown(values: PaperValues) -> str:
    """Success % per furniture type, one table per column, every method; with the mean over types
    (each type weighted alike) beside the table's pooled number (each episode alike)."""
    from .table import per_type_table

    lines = ["# Success per furniture type", "",
             "Success % per furniture type of each column. `mean over types` weighs every type alike; `pooled` is "
             "the results table's number, which weighs every episode alike (a type with many assemblies counts "
             "more there)."]
    for col, t in per_type_table(values).items():
        lines += ["", f"## {col}", "", "| method | " + " | ".join(t.columns) + " |", "|---|" + "---:|" * len(t.columns)]
        for r, row in t.iterrows():
            lines.append(f"| {r} | " + " | ".join("" if pd.isna(v) else f"{v:.1f}" for v in row.values) + " |")
    return "\n".join(lines) + "\n"


def _threshold_changes(all_curves: dict, columns: list[str]) -> list[str]:
    """"COLUMN: sentence" for every ranking that changes inside the threshold range, in `columns`."""
    from .thresholds import ranking_changes

    return [f"{col}: {sentence}" for col, per_row in all_curves.items() if col in columns
            for sentence in ranking_changes(per_row)]


def publish(values: PaperValues, out_dir: Path, final_runs: dict | None = None) -> list[Path]:
    """Write TABLE_FILES into out_dir; returns their paths. `final_runs`: see success_markdown. The
    threshold study (threshold_report.py) of every column's rows is written beside the table, and
    the table's caption names the rankings that change inside it."""
    from .threshold_report import curves, thresholds_figure, thresholds_markdown

    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    all_curves = curves(values)
    studied = set(all_curves)

    def changes(columns):  # None: no cell of these columns was studied, so the caption says nothing
        return _threshold_changes(all_curves, columns) if studied & set(columns) else None

    texts = {"table1.md": success_markdown(values, final_runs, changes(COLUMNS)),
             "table1.csv": success_csv(values), "thresholds.md": thresholds_markdown(all_curves, "thresholds.png"),
             "table1.tex": success_latex(values), "first_attempt.md": first_attempt_markdown(values),
             "mean_attempts.md": mean_attempts_markdown(values), "significance.md": significance_markdown(values),
             "per_type.md": per_type_markdown(values),
             "validation.md": validation_markdown(values, changes(SELECTION_COLUMNS))}
    paths = []
    for name, text in texts.items():
        (out_dir / name).write_text(text)
        paths.append(out_dir / name)
    paths.append(success_figure(values, out_dir / "table1.png"))
    paths.append(thresholds_figure(all_curves, out_dir / "thresholds.png"))
    return paths
