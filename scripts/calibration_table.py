"""Benchmark 1.0's calibration targets (issue 54 item 6) checked on the stored cells of the train and
validation tiers: each method's success (and first-attempt success) per column with its 95 % interval
over assemblies, the target and whether the cell meets it. Reads cells only, and tabulates none of
the test tier (the calibration does not look at the locked tier).

    .venv/bin/python scripts/calibration_table.py leaderboard/v1.0/cells [--write docs/results.md]

With --write, the Markdown replaces the CALIBRATION block of that file.
"""
from __future__ import annotations

import argparse
import re
from pathlib import Path

from a3d_bench.results.clusters import cell_interval
from a3d_bench.results.significance import episodes_of
from a3d_bench.results.table import TASK_ORDER, paper_values

TIERS = {"train": "", "validation": "†"}
BLIND_GAP = 15.0  # points: oracle-blind's first attempt at least this far below the oracle's


def target(method: str, tier: str):
    """(text, check(success %, first attempt %, oracle first attempt % or None, episodes)) or None."""
    if method == "none":
        return "0", lambda s, f, o, n: s == 0.0
    if method == "random":
        return "<= 20", lambda s, f, o, n: s <= 20.0
    if method == "heuristic" and tier == "train":
        return "30-70", lambda s, f, o, n: 30.0 <= s <= 70.0
    if method == "oracle":
        return ">= 90, >= 100 episodes", lambda s, f, o, n: s >= 90.0 and n >= 100
    if method == "oracle-blind":
        return (f"first attempt <= oracle's - {BLIND_GAP:g}, >= 100 episodes",
                lambda s, f, o, n: o is not None and f <= o - BLIND_GAP and n >= 100)
    return None


def table(root: Path) -> str:
    values = paper_values(root)
    lines = ["| method | tier | task | episodes | success % [95 % over assemblies] | first attempt % | target | met |",
             "|---|---|---|---:|---:|---:|---|---|"]
    methods = ["none", "random", "heuristic", "heuristic-adaptive", "oracle", "oracle-blind"]
    from a3d_bench.eval.staleness import stale_folders

    stale = {str(f) for f in stale_folders(root)}
    def row_of(method: str, col: str):
        """The table row holding `method`'s cell in `col` (a method run with other settings than its
        defaults in some cells has one row per config, `method @id`: each is read)."""
        return next((r for r in values.success.index if r.split(" @")[0] == method and (r, col) in values.folders),
                    None)

    for method in methods:
        for tier, mark in TIERS.items():
            for task in TASK_ORDER:
                col = task + mark
                row = row_of(method, col)
                if row is None:
                    continue
                e = episodes_of(values.folders[(row, col)])
                k = cell_interval(e)
                s, f = 100 * k.success, float(values.first_attempt.loc[row, col])
                oracle = row_of("oracle", col)
                o = None if oracle is None else float(values.first_attempt.loc[oracle, col])
                t = target(method, tier)
                met = "" if t is None else ("yes" if t[1](s, f, o, len(e)) else "**no**")
                if str(values.folders[(row, col)]) in stale:  # not what runs now: its re-run decides
                    met = "stale: being re-run"
                lines.append(f"| {method} | {tier} | {task} | {len(e)} | {s:.1f} [{100 * k.low:.1f}, {100 * k.high:.1f}] "
                             f"| {f:.1f} | {'' if t is None else t[0]} | {met} |")
    return "\n".join(lines) + "\n"


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("cells", type=Path)
    ap.add_argument("--write", type=Path, help="replace the CALIBRATION block of this Markdown file")
    args = ap.parse_args()
    md = table(args.cells)
    if args.write:
        text = args.write.read_text()
        new, n = re.subn(r"<!-- CALIBRATION -->.*?<!-- /CALIBRATION -->",
                         lambda _: f"<!-- CALIBRATION -->\n{md}<!-- /CALIBRATION -->", text, flags=re.S)
        if n != 1:
            raise SystemExit(f"{args.write}: no CALIBRATION block (<!-- CALIBRATION --> ... <!-- /CALIBRATION -->)")
        args.write.write_text(new)
    print(md, end="")


if __name__ == "__main__":
    main()
