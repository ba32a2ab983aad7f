"""The README's Python example, run as written: the ```python block under "## Your method in ten
lines" is taken from README.md and run as a script from an empty folder (the class it defines lives
in that script's __main__, as a user's would), at the size it states (2 episodes, 1 round). Its
output must be what the README's prose says it prints."""
from __future__ import annotations

import os
import re
import subprocess
import sys
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]
README = REPO / "README.md"
SECTION = "## Your method in ten lines"


def readme_example() -> str:
    text = README.read_text()
    assert SECTION in text, f"README.md has no section {SECTION!r}"
    section = text.split(SECTION, 1)[1].split("\n## ", 1)[0]
    blocks = re.findall(r"```python\n(.*?)```", section, re.S)
    assert len(blocks) == 1, f"the section should hold one python block, found {len(blocks)}"
    return blocks[0]


def test_readme_stays_short():
    assert len(README.read_text().splitlines()) <= 150


def test_the_readme_example_runs_as_written(tmp_path):
    code = readme_example()
    assert len(code.splitlines()) <= 10, "the README promises a ten-line example"
    assert "a3d_bench.evaluate(" in code and "episodes=2" in code and "rounds=1" in code
    script = tmp_path / "example.py"
    script.write_text(code)
    env = {**os.environ, "OMP_NUM_THREADS": "1"}
    run = subprocess.run([sys.executable, str(script)], cwd=tmp_path, env=env, capture_output=True, text=True,
                         timeout=600)
    assert run.returncode == 0, run.stderr[-3000:]
    lines = run.stdout.strip().splitlines()
    assert float(lines[0]) == 0.5, run.stdout
    assert lines[1].split() == ["seed", "furniture_type", "success", "attempts"], run.stdout
    rows = [line.split() for line in lines[2:]]
    # what the README's prose says it prints: seed 0 fails its 3 attempts, seed 1 holds at its second
    assert rows == [["0", "0", "desk", "False", "3"], ["1", "1", "desk", "True", "1"]], run.stdout
    assert list(tmp_path.iterdir()) == [script], "the example writes nothing without out="
