"""The README's results table is the committed cells' numbers: every row and column of it equals
the success mean ± std over rounds in the summary of leaderboard/v1.0/cells/TASK-TIER-METHOD (the
cell's seal checked first), so a hand-copied table cannot drift from what was measured."""
from __future__ import annotations

import json
import re
from pathlib import Path

from a3d_bench.results.cell import read_cell

ROOT = Path(__file__).resolve().parents[2]
CELLS = ROOT / "leaderboard" / "v1.0" / "cells"


def _readme_table() -> tuple[list[str], dict[str, list[str]]]:
    text = (ROOT / "README.md").read_text()
    section = text.split("\n## Results\n", 1)[1].split("\n## ", 1)[0]
    lines = [ln for ln in section.splitlines() if ln.startswith("| ")]
    head = [c.strip() for c in lines[0].strip("|").split("|")]
    rows = {}
    for ln in lines[1:]:
        cells = [c.strip() for c in ln.strip("|").split("|")]
        rows[cells[0]] = cells[1:]
    return head[1:], rows


def test_readme_results_are_the_committed_cells():
    columns, rows = _readme_table()
    assert columns == ["screw", "push", "pull", "pickup", "screw*", "push*", "pull*", "pickup*"]
    assert {"random", "heuristic", "heuristic-adaptive"} <= set(rows)
    for method, values in rows.items():
        for col, shown in zip(columns, values):
            task, tier = (col[:-1], "test") if col.endswith("*") else (col, "train")
            cell = CELLS / f"{task}-{tier}-{method}"
            read_cell(cell)  # refuses a cell whose files do not match its seal
            s = json.loads((cell / "summary.json").read_text())
            want = f"{100 * s['success_mean']:.1f} ± {100 * s['success_std']:.1f}"
            assert re.sub(r"\*\*", "", shown) == want, f"README {method} {col}: {shown!r}, the cell says {want!r}"
