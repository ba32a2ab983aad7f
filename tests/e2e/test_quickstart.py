"""The quick start runs as written: every `a3d-bench` command and every Python block of
docs/quickstart.md, in order, in a fresh folder, at small size (episode, sample, step and round
counts shrunk; nothing else changed). The viewer, `make` and shell lines are skipped. The commands
go through the console script's Typer app in this process (what `a3d-bench` runs), so that the
imports are paid once, not once per command (12 commands, ~8 s each)."""
from __future__ import annotations

import re
import traceback
from pathlib import Path

from typer.testing import CliRunner

from a3d_bench.cli import app

DOC = Path(__file__).resolve().parents[2] / "docs" / "quickstart.md"
SMALL = [(r"--episodes \d+", "--episodes 1"), (r"--samples \d+", "--samples 30"), (r"--steps [\d,]+", "--steps 2,2,2"),
         (r"--rounds \d+", "--rounds 1"), (r"--workers \d+", "--workers 1"),
         (r"--updates \d+", "--updates 1")]


def blocks(kind: str) -> list[str]:
    return re.findall(rf"```{kind}\n(.*?)```", DOC.read_text(), flags=re.S)


def cli_commands() -> list[str]:
    out = []
    for block in blocks("bash"):
        for cmd in block.replace("\\\n", " ").splitlines():
            cmd = cmd.split("#", 1)[0].strip()
            if cmd.startswith("a3d-bench "):
                for pat, rep in SMALL:
                    cmd = re.sub(pat, rep, cmd)
                out.append(cmd)
    return out


def test_quickstart_runs_as_written(tmp_path, monkeypatch):
    cmds = cli_commands()
    assert any(c.startswith("a3d-bench generate") for c in cmds) and any(c.startswith("a3d-bench train") for c in cmds)
    monkeypatch.chdir(tmp_path)
    runner = CliRunner()
    for cmd in cmds:
        res = runner.invoke(app, cmd.split()[1:])
        trace = "".join(traceback.format_exception(*res.exc_info)) if res.exc_info and res.exit_code else ""
        assert res.exit_code == 0, f"{cmd}\n{res.output[-1500:]}\n{trace[-3000:]}"
    for code in blocks("python"):
        exec(compile(code, str(DOC), "exec"), {})  # noqa: S102 - the documented examples, as written
