"""Cells that prove their contents (results/cell.py): `evaluate` seals what it writes, and every
reader (the table, the paired comparisons, results.load, `cells verify`) refuses a cell whose
summary was edited, any of whose files had a byte flipped, lost a file or gained one, naming it."""
from __future__ import annotations

import json
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from a3d_bench import results
from a3d_bench.eval.runner import EvalConfig, evaluate
from a3d_bench.results.cell import MANIFEST, RECORD, CellIntegrityError, read_cell
from a3d_bench.results.table import paper_values, results_table

PUBLISHED = Path(__file__).resolve().parents[2] / "leaderboard" / "v0.3" / "cells"


@pytest.fixture(scope="module")
def sealed(tmp_path_factory):
    """A real cell: random on push, 2 episodes, sealed by evaluate."""
    root = tmp_path_factory.mktemp("cells")
    evaluate(EvalConfig("push", "random", "train", episodes=2, rounds=1, seed=3), out=root / "push-train-random",
             progress=False)
    return root / "push-train-random"


def _copy(cell: Path, tmp_path: Path) -> Path:
    root = tmp_path / "runs"
    shutil.copytree(cell, root / cell.name)
    return root / cell.name


def test_evaluate_seals_its_cell_and_the_cell_reads_back(sealed):
    manifest = json.loads((sealed / MANIFEST).read_text())
    assert set(RECORD) <= set(manifest["files"]), manifest
    cell = read_cell(sealed)
    assert cell.summary == json.loads((sealed / "summary.json").read_text())
    assert cell.summary["episodes"] == 2 and len(cell.episodes) == 2


def test_an_edited_summary_is_refused_by_the_table(sealed, tmp_path):
    cell = _copy(sealed, tmp_path)
    s = json.loads((cell / "summary.json").read_text())
    (cell / "summary.json").write_text(json.dumps({**s, "success_mean": 0.99}, indent=1))
    with pytest.raises(CellIntegrityError, match="summary.json"):
        results_table(cell.parent)
    # re-sealed after the edit, the files match their manifest but the rows still contradict it
    from a3d_bench.results.cell import seal

    seal(cell)
    with pytest.raises(CellIntegrityError, match="success_mean is 0.99 but the cell's episode and attempt rows give"):
        paper_values(cell.parent)


@pytest.mark.parametrize("name", [*RECORD, "episodes.csv", "attempts.csv"])
def test_a_flipped_byte_in_any_file_is_refused_naming_it(sealed, tmp_path, name):
    cell = _copy(sealed, tmp_path)
    data = bytearray((cell / name).read_bytes())
    data[len(data) // 2] ^= 0x01
    (cell / name).write_bytes(bytes(data))
    with pytest.raises(CellIntegrityError, match=f"{name} was changed after the cell was sealed"):
        read_cell(cell)
    with pytest.raises(CellIntegrityError, match=name):
        results.load(cell)


def test_a_missing_file_is_refused_and_a_missing_copy_is_not(sealed, tmp_path):
    cell = _copy(sealed, tmp_path)
    (cell / "attempts.csv").unlink()  # a published cell leaves the CSV copies out
    (cell / "episodes.csv").unlink()
    read_cell(cell)
    (cell / "attempts.parquet").unlink()
    with pytest.raises(CellIntegrityError, match="attempts.parquet is missing"):
        read_cell(cell)
    (cell / MANIFEST).unlink()
    with pytest.raises(CellIntegrityError, match="has no cell-manifest.json"):
        results.load(cell)


def test_an_extra_file_is_refused(sealed, tmp_path):
    cell = _copy(sealed, tmp_path)
    (cell / "episodes-extra.parquet").write_bytes((cell / "episodes.parquet").read_bytes())
    with pytest.raises(CellIntegrityError, match="holds episodes-extra.parquet, which its manifest does not name"):
        read_cell(cell)


def test_the_cli_refuses_a_tampered_cell_with_exit_2(sealed, tmp_path):
    cell = _copy(sealed, tmp_path)
    s = json.loads((cell / "summary.json").read_text())
    (cell / "summary.json").write_text(json.dumps({**s, "success_mean": 0.99}))
    for args in (["report", "--runs", str(cell.parent)], ["cells", "verify", str(cell)],
                 ["report", "--runs", str(cell.parent), "--significance"]):
        r = subprocess.run([sys.executable, "-m", "a3d_bench.cli", *args], capture_output=True, text=True)
        assert r.returncode == 2 and "summary.json" in r.stderr and "99.0" not in r.stdout, (args, r.stdout, r.stderr)


def test_every_published_cell_verifies():
    cells = [p.parent for p in PUBLISHED.glob("*/summary.json")]
    assert len(cells) >= 50
    for c in cells:
        read_cell(c)
