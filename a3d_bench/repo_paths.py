"""Where the checkout is, where the shipped files are, and a path as published files name it.

Two ways to run this package: from a source checkout (an editable install, the tests), where the
shipped files are the checkout's top-level assets/; or from an installed wheel (`pip install .`),
which carries the same folder as the package data `a3d_bench_assets` (pyproject.toml). `assets_root()`
is the one answer to "where are the catalog and the checkpoints"; `CHECKOUT_ROOT` is None outside a
checkout, so that what is about a checkout (the committed ledger, the published catalog's rebuild)
asks for an explicit path there instead of writing into site-packages.

A path as published files name it: relative to the repository when it lies inside it (a committed
cell, card or table names no machine's absolute path), a shipped file as `assets/...` in either
way of running, as given otherwise (a file elsewhere, which only its sha256 beside it identifies
across machines)."""
from __future__ import annotations

import functools
import importlib.util
from pathlib import Path

ASSETS_PACKAGE = "a3d_bench_assets"  # the installed name of the top-level assets/ (pyproject.toml)
_PACKAGE_PARENT = Path(__file__).resolve().parents[1]


def _checkout_root() -> Path | None:
    """The source checkout this package is imported from (the folder above a3d_bench/ holds the
    project's pyproject.toml), else None (an installed wheel)."""
    try:
        text = (_PACKAGE_PARENT / "pyproject.toml").read_text()
    except OSError:
        return None
    return _PACKAGE_PARENT if 'name = "a3d-bench"' in text else None


CHECKOUT_ROOT: Path | None = _checkout_root()


@functools.lru_cache(maxsize=None)
def assets_root() -> Path:
    """The shipped files (catalogs/VERSION/ and, when there are any, checkpoints/): the checkout's
    assets/ when running from a checkout, else the installed package data `a3d_bench_assets`
    (where it would lie beside a3d_bench/ when it is missing, so that errors name that folder)."""
    if CHECKOUT_ROOT is not None:
        return CHECKOUT_ROOT / "assets"
    spec = importlib.util.find_spec(ASSETS_PACKAGE)
    locations = list(spec.submodule_search_locations or []) if spec is not None else []
    return Path(locations[0]).resolve() if locations else _PACKAGE_PARENT / ASSETS_PACKAGE


def shown_path(path: str | Path) -> str:
    """`path` as `assets/...` if it is a shipped file, else relative to the repository if it lies
    inside it, else as given."""
    p = Path(path)
    try:
        resolved = p.resolve()
    except OSError:
        return str(path)
    for root, prefix in ((assets_root(), Path("assets")), (CHECKOUT_ROOT, Path())):
        if root is None:
            continue
        try:
            return str(prefix / resolved.relative_to(root.resolve()))
        except (ValueError, OSError):
            continue
    return str(path)
