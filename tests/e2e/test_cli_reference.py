"""docs/cli.md is the command line's own reference (a3d_bench/cli/reference.py): every command and
option there, as the code declares them; a new option or command without the document fails here."""
from __future__ import annotations

from pathlib import Path

from a3d_bench.cli.reference import cli_reference

DOC = Path(__file__).resolve().parents[2] / "docs" / "cli.md"


def test_docs_cli_md_is_the_cli():
    assert DOC.read_text() == cli_reference(), "docs/cli.md is stale: run `a3d-bench cli-reference > docs/cli.md`"


def test_the_reference_names_every_command_and_option():
    import click
    import typer

    from a3d_bench.cli import app

    text = cli_reference()
    root = typer.main.get_command(app)
    for name in root.list_commands(click.Context(root)):
        cmd = root.get_command(click.Context(root), name)
        subs = cmd.list_commands(click.Context(cmd)) if isinstance(cmd, click.Group) else [None]
        for sub in subs:
            c = cmd.get_command(click.Context(cmd), sub) if sub else cmd
            assert f"## `a3d-bench {name}{' ' + sub if sub else ''}`" in text
            for p in c.params:
                if isinstance(p, click.Option) and p.name != "help":
                    assert f"`{p.opts[0]}`" in text, (name, sub, p.opts)
