"""Measuring another revision of a3d-bench in the same run (`--against REV` of the benchmarks).

A git worktree of REV is checked out (detached) under a temporary folder and a benchmark is run
in a child process whose `import a3d_bench` resolves to that worktree (PYTHONPATH), with this
checkout's virtualenv. The worktree carries REV's own committed catalog (assets/). The child
runs THIS checkout's benchmark script, so both sides are measured by the same code; the script
may only use library calls that exist in both revisions.
"""
from __future__ import annotations

import json
import os
import subprocess
import sys
import tempfile
from contextlib import contextmanager
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]


@contextmanager
def worktree(rev: str):
    """A detached worktree of `rev`; removed afterwards."""
    sha = subprocess.run(["git", "-C", str(REPO), "rev-parse", "--verify", f"{rev}^{{commit}}"],
                         capture_output=True, text=True)
    if sha.returncode != 0:
        raise SystemExit(f"--against: {rev!r} is not a commit of {REPO}: {sha.stderr.strip()}")
    tmp = Path(tempfile.mkdtemp(prefix="a3d-against-"))
    path = tmp / "tree"
    subprocess.run(["git", "-C", str(REPO), "worktree", "add", "--detach", str(path), sha.stdout.strip()],
                   check=True, capture_output=True)
    try:
        yield path
    finally:
        subprocess.run(["git", "-C", str(REPO), "worktree", "remove", "--force", str(path)], capture_output=True)
        subprocess.run(["git", "-C", str(REPO), "worktree", "prune"], capture_output=True)


def run_child(code_root: Path | None, script: Path, args: list[str]) -> dict:
    """Run `script args --json-out FILE` with a3d_bench imported from `code_root` (None = this
    checkout); return the JSON it wrote."""
    env = dict(os.environ)
    root = str(code_root if code_root is not None else REPO)
    env["PYTHONPATH"] = root + (os.pathsep + env["PYTHONPATH"] if env.get("PYTHONPATH") else "")
    with tempfile.NamedTemporaryFile(suffix=".json", delete=False) as f:
        out = Path(f.name)
    try:
        proc = subprocess.run([sys.executable, str(script), *args, "--json-out", str(out)], env=env, cwd=root,
                              capture_output=True, text=True)
        if proc.returncode != 0:
            raise SystemExit(f"benchmark child failed for {root}:\n{proc.stderr[-3000:]}")
        return json.loads(out.read_text())
    finally:
        out.unlink(missing_ok=True)
