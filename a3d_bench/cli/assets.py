"""`a3d-bench assets ...`: build, verify, list, show and render the procedural part catalog."""
from __future__ import annotations

import json
from pathlib import Path
from typing import Optional

import typer

from ..parts.spec import CatalogError
from .common import ROOT_OPT, catalog, fail


def assets_build(root: Optional[Path] = ROOT_OPT,
                 out: Optional[Path] = typer.Option(None, "--out", help="folder to write (same as --root)"),
                 catalog_version: str = typer.Option("2.0.0", "--catalog-version",
                                                     help="which catalog: 2.0.0 (benchmark 1.0: train / validation "
                                                          "/ test tiers) or 1.1.0 (benchmark 0.3/0.4's)"),
                 variant_seed: Optional[int] = typer.Option(
                     None, "--variant-seed", help="catalog 2: draw fresh variants of the same types and tiers "
                                                  "with this seed (the published catalog is seed 0)")) -> None:
    """Generate every part's meshes and catalog.json (deterministic: same code and seed, same bytes)."""
    from ..parts.catalog import build_catalog

    if root is not None and out is not None and root != out:
        fail(f"--root {root} and --out {out} name two folders; give one")
    try:
        path = build_catalog(out or root, catalog_version, variant_seed)
    except CatalogError as e:
        fail(str(e))
    cat = catalog(path.parent)
    seed = "" if cat.variant_seed is None else f", variant seed {cat.variant_seed}"
    typer.echo(f"wrote {path}: catalog {cat.catalog_version}{seed}, {len(cat.parts)} parts, "
               f"{len(cat.assemblies)} assemblies, {len(cat.furniture_types())} furniture types")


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
    """List the tiers (per task: furniture types and assemblies per tier), then the parts (id,
    furniture type, tier, role, mass, dimensions)."""
    from ..parts.catalog import tier_table

    cat = catalog(root)
    if furniture_type is not None and furniture_type not in cat.furniture_types():
        fail(f"unknown furniture type {furniture_type!r}; valid: {', '.join(cat.furniture_types())}")
    seed = "" if cat.variant_seed is None else f" (variant seed {cat.variant_seed})"
    typer.echo(f"catalog {cat.catalog_version}{seed}: tiers")
    for row in tier_table(cat):
        typer.echo(f"  {row['task']:7s} {row['tier']:10s} {row['assemblies']:3d} assemblies  "
                   + ", ".join(f"{t} {n}" for t, n in row["types"].items()))
    typer.echo("")
    tiers = {}
    for a in cat.assemblies.values():
        for pid in (a.base_part, a.operated_part):
            if pid is not None:
                tiers.setdefault(pid, set()).add(cat.tier(a.id) or "-")
    for pid, p in sorted(cat.parts.items()):
        if furniture_type and p.furniture_type != furniture_type:
            continue
        dims = " x ".join(f"{d:.3f}" for d in (p.bounds()[1] - p.bounds()[0]))
        tier = "/".join(sorted(tiers.get(pid, {"-"})))
        typer.echo(f"{pid:36s} {p.furniture_type:14s} {tier:10s} {p.role:9s} {p.mass:7.3f} kg  {dims} m")


def assets_tiers(markdown: bool = typer.Option(False, "--markdown", help="the table docs/catalog.md holds"),
                 root: Optional[Path] = ROOT_OPT) -> None:
    """The tiers: per task, the furniture types and assemblies of train, validation and test."""
    from ..parts.catalog import tier_markdown, tier_table

    cat = catalog(root)
    if markdown:
        typer.echo(tier_markdown(cat))
        return
    for row in tier_table(cat):
        typer.echo(f"{row['task']:7s} {row['tier']:10s} {row['assemblies']:3d} assemblies  "
                   + ", ".join(f"{t} {n}" for t, n in row["types"].items()))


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


def assets_render(out: Path = typer.Option(Path("runs/catalog-contact-sheet.png"), help="PNG to write"),
                  size: int = typer.Option(160, help="pixels per part"), root: Optional[Path] = ROOT_OPT,
                  tier: Optional[str] = typer.Option(None, help="only the parts of this tier: train, validation "
                                                               "or test")) -> None:
    """Render every part (or one tier's) into one labelled contact sheet (PNG)."""
    from ..envs.contact_sheet import contact_sheet
    from ..parts.catalog import SPLIT_NAMES

    if tier is not None and tier not in SPLIT_NAMES:
        fail(f"unknown tier {tier!r}; valid: {', '.join(SPLIT_NAMES)}")
    try:
        typer.echo(f"wrote {contact_sheet(catalog(root), out, size=size, tier=tier)}")
    except ValueError as e:
        fail(str(e))
