"""`a3d-bench assets ...`: build, verify, list, show and render the procedural part catalog."""
from __future__ import annotations

import json
from pathlib import Path
from typing import Optional

import typer

from ..parts.spec import CatalogError
from .common import ROOT_OPT, catalog, fail


def assets_build(root: Optional[Path] = ROOT_OPT) -> None:
    """Generate every part's meshes and catalog.json (deterministic: same code, same bytes)."""
    from ..parts.catalog import DEFAULT_ROOT, build_catalog

    path = build_catalog(root or DEFAULT_ROOT)
    cat = catalog(path.parent)
    typer.echo(f"wrote {path}: {len(cat.parts)} parts, {len(cat.assemblies)} assemblies, "
               f"{len(cat.furniture_types())} furniture types")


def assets_verify(root: Optional[Path] = ROOT_OPT) -> None:
    """Recompute every file's sha256 and name any that differ from the catalog."""
    cat = catalog(root)
    problems = cat.verify()
    for p in problems:
        typer.secho(f"MISMATCH {p}", fg="red", err=True)
    if problems:
        raise typer.Exit(1)
    typer.echo(f"ok: {sum(len(f) for f in cat.files.values())} files match catalog {cat.catalog_version}")


def assets_list(furniture_type: Optional[str] = typer.Option(None, "--type", help="only this furniture type"),
                root: Optional[Path] = ROOT_OPT) -> None:
    """List parts (id, furniture type, role, mass, dimensions)."""
    cat = catalog(root)
    if furniture_type is not None and furniture_type not in cat.furniture_types():
        fail(f"unknown furniture type {furniture_type!r}; valid: {', '.join(cat.furniture_types())}")
    for pid, p in sorted(cat.parts.items()):
        if furniture_type and p.furniture_type != furniture_type:
            continue
        dims = " x ".join(f"{d:.3f}" for d in (p.bounds()[1] - p.bounds()[0]))
        typer.echo(f"{pid:36s} {p.furniture_type:13s} {p.role:9s} {p.mass:7.3f} kg  {dims} m")


def assets_show(part_id: str, root: Optional[Path] = ROOT_OPT) -> None:
    """Show one part's catalog entry (or an assembly's) as JSON."""
    cat = catalog(root)
    doc = json.loads((cat.root / "catalog.json").read_text())
    entries = {e["id"]: e for e in doc["parts"]} | {a["id"]: a for a in doc["assemblies"]}
    if part_id not in entries:
        try:
            cat.part(part_id)
        except CatalogError as e:
            fail(str(e))
    typer.echo(json.dumps(entries[part_id], indent=2, sort_keys=True))


def assets_render(out: Path = typer.Option(Path("docs/catalog-contact-sheet.png"), help="PNG to write"),
                  size: int = typer.Option(160, help="pixels per part"), root: Optional[Path] = ROOT_OPT) -> None:
    """Render every part into one labelled contact sheet (PNG)."""
    from ..envs.contact_sheet import contact_sheet

    typer.echo(f"wrote {contact_sheet(catalog(root), out, size=size)}")
