"""docs/cli.md, written from the command line itself: every command and sub-command with its help
text and its options (names, default, help), read from the Typer app's click commands, so the
reference cannot drift from the code (`a3d-bench cli-reference` prints it;
tests/e2e/test_cli_reference.py compares it with docs/cli.md)."""
from __future__ import annotations

import click
import typer

HEADER = ("# Command reference\n\nWritten from the code by `a3d-bench cli-reference > docs/cli.md` "
          "(tests/e2e/test_cli_reference.py fails when this file and the command line disagree). "
          "`a3d-bench COMMAND --help` says the same in the terminal.\n")


def _default(p: click.Parameter) -> str:
    if p.required:
        return "required"
    d = p.default
    if isinstance(p, click.Option) and p.is_flag:
        return "off" if not d else "on"
    if d is None or d == () or d == []:
        return ""
    return f"`{d}`"


def _param_row(p: click.Parameter) -> str:
    if isinstance(p, click.Argument):
        names = f"`{p.name.upper()}`"
    else:
        names = ", ".join(f"`{o}`" for o in (*p.opts, *p.secondary_opts))
    help_text = " ".join((getattr(p, "help", None) or "").split()).replace("|", "\\|")
    return f"| {names} | {_default(p)} | {help_text} |"


def _command(path: str, cmd: click.Command) -> list[str]:
    doc = " ".join((cmd.help or "").split())
    lines = [f"## `a3d-bench {path}`", "", doc, ""]
    params = [p for p in cmd.params if p.name != "help"]
    if params:
        lines += ["| argument / option | default | what |", "|---|---|---|"] + [_param_row(p) for p in params] + [""]
    return lines


def cli_reference(app: typer.Typer | None = None) -> str:
    if app is None:
        from . import app
    root = typer.main.get_command(app)
    lines = [HEADER]
    for name in root.list_commands(click.Context(root)):
        cmd = root.get_command(click.Context(root), name)
        if isinstance(cmd, click.Group):
            lines += [f"## `a3d-bench {name}`", "", " ".join((cmd.help or "").split()), ""]
            for sub in cmd.list_commands(click.Context(cmd)):
                lines += _command(f"{name} {sub}", cmd.get_command(click.Context(cmd), sub))
        else:
            lines += _command(name, cmd)
    return "\n".join(lines).rstrip() + "\n"
