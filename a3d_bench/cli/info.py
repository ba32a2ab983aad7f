"""`a3d-bench doctor`, `methods` and `tasks`: what this install has and can do."""
from __future__ import annotations


import typer

from .common import catalog


def doctor() -> None:
    """Check versions, the render device, the catalog and a tiny ManiSkill scene."""
    from ..doctor import run_checks

    checks = run_checks()
    for c in checks:
        mark = typer.style("PASS", fg="green") if c.ok else typer.style("FAIL", fg="red")
        typer.echo(f"[{mark}] {c.name}: {c.detail}")
        if not c.ok and c.fix:
            typer.echo(f"       fix: {c.fix}")
    if not all(c.ok for c in checks):
        raise typer.Exit(1)


def methods() -> None:
    """List the registered support methods (and those installed packages offer as entry points)."""
    from ..methods import list_methods
    from ..methods.registry import ENTRY_POINT_GROUP, entry_point_methods

    from ..methods.registry import resolve

    names = list_methods()
    width = max(map(len, names))
    for m in names:
        typer.echo(f"{m:<{width}}  {getattr(resolve(m), 'role', 'method')}")
    for m in entry_point_methods():
        if m not in list_methods():
            typer.echo(f"{m}  (entry point, group {ENTRY_POINT_GROUP})")


def tasks(parameters: bool = typer.Option(False, "--parameters", help="print the protocol's parameter table "
                                          "(Markdown, as docs/protocol.md holds it) instead")) -> None:
    """List the tasks, their env ids and the furniture types of each tier."""
    from ..parts.catalog import SPLIT_NAMES
    from ..tasks import TASKS

    if parameters:
        from ..tasks.parameter_table import parameter_table

        typer.echo(parameter_table(), nl=False)
        return
    cat = catalog(None)
    for name, env_id in TASKS.items():
        sp = cat.splits[name]
        tiers = "; ".join(f"{tier}: {', '.join(sp[tier])}" for tier in SPLIT_NAMES if sp.get(tier))
        typer.echo(f"{name:7s} {env_id:15s} {tiers}")
