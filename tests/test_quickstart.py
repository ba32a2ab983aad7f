"""The quick start runs as written: every `a3d-bench` command and every Python block of
docs/quickstart.md, in order, in a fresh folder, at small size (episode, sample, step and round
counts shrunk; nothing else changed). The viewer, `make` and shell lines are skipped."""
from __future__ import annotations

import os
import re
import subprocess
import sys
from pathlib import Path

DOC = Path(__file__).resolve().parents[1] / "docs" / "quickstart.md"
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


def test_quickstart_runs_as_written(tmp_path):
    cmds = cli_commands()
    assert any(c.startswith("a3d-bench generate") for c in cmds) and any(c.startswith("a3d-bench train") for c in cmds)
    env = {**os.environ, "PYTHONPATH": str(DOC.parents[1])}
    for cmd in cmds:
        args = cmd.split()[1:]
        res = subprocess.run([sys.executable, "-m", "a3d_bench.cli", *args], cwd=tmp_path, env=env,
                             capture_output=True, text=True, timeout=600)
        assert res.returncode == 0, f"{cmd}\n{res.stdout[-1500:]}\n{res.stderr[-1500:]}"
    cwd = os.getcwd()
    os.chdir(tmp_path)
    try:
        for code in blocks("python"):
            exec(compile(code, str(DOC), "exec"), {})  # noqa: S102 - the documented examples, as written
    finally:
        os.chdir(cwd)
