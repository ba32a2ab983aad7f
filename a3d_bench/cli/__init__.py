"""The `a3d-bench` command line: a thin Typer layer over the library functions, one module per
command group. This file is the front door's plan: every command, in the order `--help` lists
them, with the module that holds it.

    doctor, methods, tasks        info.py        what this install has
    evaluate, view, benchmark     evaluation.py  the protocol: one cell, its recording, the table
    replay                        evaluation.py  ManiSkill's trajectory replay on the A3D envs
    submit --check                evaluation.py  a result submission checked before it joins the leaderboard
    select                        evaluation.py  model selection on validation by the protocol's rule
    train, adapt                  training.py    A3D and DP3 training, online adaptation
    compare, report               results.py     the table, intervals, by-hidden, your cells vs ours
    cells verify / seal           results.py     a cell's files against its manifest
    cli-reference                 reference.py   docs/cli.md, written from this command line
    generate, dataset ...         data.py        the HDF5 interaction dataset
    assets ...                    assets.py      the procedural part catalog
Each command imports what it runs on first use, so `a3d-bench --help` stays fast (no ManiSkill)."""
from __future__ import annotations

import os
from pathlib import Path
from typing import Optional

import typer

from . import assets, data, evaluation, info, results, training

app = typer.Typer(help="a3d-bench: dual-arm assembly with adaptive support (A3D) — tasks, data, methods, reports.",
                  no_args_is_help=True, add_completion=False)
assets_app = typer.Typer(help="Build, verify, list, show and render the procedural part catalog.",
                         no_args_is_help=True)
dataset_app = typer.Typer(help="List, inspect and validate generated HDF5 datasets.", no_args_is_help=True)
cells_app = typer.Typer(help="Check result cells against their manifests, or seal cells made before manifests.",
                        no_args_is_help=True)


@app.callback()
def use_catalog(catalog: Optional[Path] = typer.Option(
        None, "--catalog", help="the part catalog folder every command of this run uses (default: $A3D_CATALOG, "
                                "else the shipped assets/); e.g. one built by `assets build --variant-seed S --out DIR`")
                ) -> None:
    """a3d-bench: dual-arm assembly with adaptive support (A3D)."""
    if catalog is not None:
        from ..parts.catalog import CATALOG_ENV, Catalog
        from ..parts.spec import CatalogError
        from .common import fail

        try:
            Catalog.load(catalog)
        except CatalogError as e:
            fail(f"--catalog {catalog}: {e}")
        # the command and every worker it starts (process pools, Ray) load this catalog
        os.environ[CATALOG_ENV] = str(Path(catalog).resolve())


app.add_typer(assets_app, name="assets")
app.add_typer(dataset_app, name="dataset")
app.add_typer(cells_app, name="cells")

for command in (info.doctor, evaluation.evaluate, evaluation.view, evaluation.benchmark, evaluation.select,
                evaluation.replay, evaluation.submit, training.train,
                training.adapt, results.compare, info.methods, info.tasks, results.report, data.generate):
    app.command()(command)
for name, command in (("build", assets.assets_build), ("verify", assets.assets_verify), ("list", assets.assets_list),
                      ("show", assets.assets_show), ("tiers", assets.assets_tiers), ("render", assets.assets_render)):
    assets_app.command(name)(command)
for name, command in (("verify", results.cells_verify), ("seal", results.cells_seal)):
    cells_app.command(name)(command)
for name, command in (("list", data.dataset_list), ("info", data.dataset_info), ("validate", data.dataset_validate),
                      ("check-rebuild", data.dataset_check_rebuild)):
    dataset_app.command(name)(command)


@app.command("cli-reference")
def cli_reference_command() -> None:
    """Print the command reference (docs/cli.md) written from this command line."""
    from .reference import cli_reference

    typer.echo(cli_reference(), nl=False)


def main() -> None:
    app()
