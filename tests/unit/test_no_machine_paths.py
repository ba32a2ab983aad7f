"""Published files name no machine's absolute paths (repository-relative paths or sha256 only):
every tracked text file is scanned for a checkout's or a home folder's absolute path."""
from __future__ import annotations

import re
import subprocess
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
# a checkout under /work, a home folder, a macOS or Windows user folder
# (written in pieces, so that this file does not itself name such a path)
W, H, R, U = "/" + "work", "/" + "home", "/" + "root", "/" + "Users"
MACHINE_PATH = re.compile(rf"(?<![\w.])({W}/[\w.-]+/|{H}/[\w.-]+/|{R}/|{U}/[\w.-]+/|[A-Z]:\\Users\\)")


def tracked_files() -> list[Path]:
    out = subprocess.run(["git", "ls-files", "-z"], cwd=ROOT, capture_output=True, check=True).stdout
    return [ROOT / p for p in out.decode().split("\0") if p]


def machine_paths(paths) -> list[str]:
    hits = []
    for p in paths:
        if p.resolve() == Path(__file__).resolve() or not p.is_file():
            continue
        try:
            text = p.read_text()
        except (UnicodeDecodeError, OSError):
            continue  # binary files (parquet, png, pt) are checked by their sources
        for m in MACHINE_PATH.finditer(text):
            line = text.count("\n", 0, m.start()) + 1
            name = p.relative_to(ROOT) if p.resolve().is_relative_to(ROOT) else p.name
            hits.append(f"{name}:{line}: {m.group(0)}")
    return hits


def test_no_tracked_file_names_a_machines_absolute_path():
    hits = machine_paths(tracked_files())
    assert not hits, f"{len(hits)} absolute path(s) in published files, e.g. " + "; ".join(hits[:5])


def test_the_scan_finds_one(tmp_path):
    f = tmp_path / "config.json"
    f.write_text(f'{{"checkpoint": "{W}/main/assets/checkpoints/a3d-screw.pt", "ok": "assets/x.pt"}}\n'
                 f'see {H}/alice/runs and {R}/.cache\n')
    hits = machine_paths([f])
    assert len(hits) == 3 and f"config.json:1: {W}/main/" in hits[0]


def test_a_method_records_its_shipped_checkpoint_repository_relative():
    from a3d_bench.repo_paths import shown_path

    assert shown_path(ROOT / "assets" / "checkpoints" / "a3d-screw.pt") == "assets/checkpoints/a3d-screw.pt"
    assert shown_path("/elsewhere/model.pt") == "/elsewhere/model.pt"
