"""Where the checkout is, and a path as published files name it: relative to the repository when it
lies inside it (a committed cell, card or table names no machine's absolute path), as given
otherwise (a file elsewhere, which only its sha256 beside it identifies across machines)."""
from __future__ import annotations

from pathlib import Path

REPO_ROOT = Path(__file__).resolve().parents[1]


def shown_path(path: str | Path) -> str:
    """`path` relative to the repository if it lies inside it, else as given."""
    p = Path(path)
    try:
        return str(p.resolve().relative_to(REPO_ROOT))
    except (ValueError, OSError):
        return str(path)
