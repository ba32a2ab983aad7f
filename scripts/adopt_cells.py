"""File stored cells under another method that makes the same episodes (a3d_bench/eval/reproduce.py,
`adopt_cell`): e.g. benchmark 0.3's `a3d-world-frame` row was filed from the A3D cells made with
the same world-frame checkpoint. A cell is filed only when the method's settings equal the cell's
(but for the checkpoint's path), it is of this benchmark version, and its re-run of the first K
episodes matches every attempt exactly.

    .venv/bin/python scripts/adopt_cells.py CELL [CELL ...] --method METHOD
        [--out leaderboard/v1.0/cells] [--episodes 10] [--overwrite]

Prints one JSON line per cell; exits 1 if any cell was not adopted.
"""
from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from a3d_bench.eval.reproduce import adopt_cell


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("cells", nargs="+", type=Path)
    ap.add_argument("--method", required=True)
    ap.add_argument("--out", type=Path, default=Path("leaderboard/v1.0/cells"))
    ap.add_argument("--episodes", type=int, default=10)
    ap.add_argument("--overwrite", action="store_true")
    args = ap.parse_args()
    if args.episodes < 1:
        ap.error(f"--episodes must be >= 1, got {args.episodes}")
    missing = [str(c) for c in args.cells if not (c / "summary.json").exists()]
    if missing:
        ap.error(f"not a finished cell (no summary.json): {', '.join(missing)}")
    ok = True
    for cell in args.cells:
        r = adopt_cell(cell, args.method, args.out, args.episodes, overwrite=args.overwrite)
        print(json.dumps(r), flush=True)
        ok &= r["adopted"]
    sys.exit(0 if ok else 1)


if __name__ == "__main__":
    main()
