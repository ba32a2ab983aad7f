"""Which cells of a results table reproduce on this install (a3d_bench/eval/reproduce.py)?

    .venv/bin/python scripts/reproduce_cells.py leaderboard/v0.3/cells [--episodes K] [--cells A,B]

Prints one JSON line per cell: of its first K round-0 episodes, how many have the stored success
and the stored max translation, and the stored and re-run success over them.
"""
from __future__ import annotations

import argparse
import json
from pathlib import Path

from a3d_bench.eval.reproduce import reproduce_cell


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("root", type=Path)
    ap.add_argument("--episodes", type=int, default=10)
    ap.add_argument("--cells", default="", help="comma-separated cell folder names (default: every cell)")
    args = ap.parse_args()
    wanted = [c for c in args.cells.split(",") if c]
    cells = sorted(p.parent for p in args.root.glob("*/summary.json") if not wanted or p.parent.name in wanted)
    missing = sorted(set(wanted) - {c.name for c in cells})
    if missing:
        raise SystemExit(f"no finished cell {', '.join(missing)} under {args.root}")
    for cell in cells:
        print(json.dumps(reproduce_cell(cell, args.episodes), default=str), flush=True)


if __name__ == "__main__":
    main()
