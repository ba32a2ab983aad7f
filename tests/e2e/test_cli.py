"""The command line: every command has --help; doctor passes on a working install."""
from __future__ import annotations

import re

import pytest
from typer.testing import CliRunner

from a3d_bench.cli import app

runner = CliRunner()


HELP = {  # command -> (words of its summary, the options a user needs from it)
    (): ("dual-arm assembly", set()),
    ("doctor",): ("render device", set()),
    ("evaluate",): ("protocol", {"--method", "--task", "--split", "--episodes", "--rounds", "--seed", "--out",
                                 "--set", "--method-arg", "--resume", "--overwrite", "--quiet"}),
    ("train",): ("Train A3D", {"--dataset", "--out", "--steps", "--batch-size", "--lr", "--seed", "--set"}),
    ("adapt",): ("adaptation", {"--checkpoint", "--dataset", "--out", "--rounds", "--episodes", "--updates"}),
    ("report",): ("results table", {"--runs", "--out", "--metric"}),
    ("generate",): ("HDF5", {"--task", "--split", "--samples", "--sampler", "--workers", "--seed", "--out",
                             "--name", "--version", "--set"}),
    ("methods",): ("methods", set()),
    ("tasks",): ("env ids", set()),
    ("dataset", "list"): ("", {"--root"}),
    ("assets", "build"): ("", {"--root"}),
    ("assets", "verify"): ("", {"--root"}),
    ("assets", "list"): ("", {"--type", "--root"}),
    ("assets", "render"): ("", {"--out", "--size", "--root"}),
}


@pytest.mark.parametrize("cmd", sorted(HELP), ids=lambda c: " ".join(c) or "a3d-bench")
def test_help_documents_the_commands_options(cmd):
    res = runner.invoke(app, list(cmd) + ["--help"], terminal_width=200)
    assert res.exit_code == 0, res.output
    summary, options = HELP[cmd]
    assert summary in res.output, res.output
    shown = set(re.findall(r"(--[a-z][a-z-]+)", res.output))
    assert options <= shown, sorted(options - shown)
    if not cmd:  # the top level lists every command
        for name in ("doctor", "evaluate", "train", "adapt", "methods", "tasks", "report", "generate", "assets",
                     "dataset"):
            assert re.search(rf"\b{name}\b", res.output), name


def test_doctor_passes():
    res = runner.invoke(app, ["doctor"])
    assert res.exit_code == 0, res.output
    assert res.output.count("[PASS]") >= 6 and "FAIL" not in res.output


def test_assets_render(tmp_path):
    out = tmp_path / "sheet.png"
    res = runner.invoke(app, ["assets", "render", "--out", str(out), "--size", "48"])
    assert res.exit_code == 0, res.output
    from PIL import Image

    import numpy as np

    from a3d_bench.parts.catalog import Catalog

    n = len(Catalog.load().parts)
    rows = -(-n // 12)
    img = np.asarray(Image.open(out).convert("RGB"), dtype=np.float32)
    assert img.shape[:2] == (rows * (48 + 26) + 30, 12 * 48)
    tiles = [img[30 + (i // 12) * 74: 30 + (i // 12) * 74 + 48, (i % 12) * 48: (i % 12 + 1) * 48] for i in range(n)]
    # every tile shows something (a part in front of the table and background), not a flat colour,
    # and the tiles are not one image repeated
    assert min(t.std() for t in tiles) > 5.0, min(t.std() for t in tiles)
    means = np.array([t.mean(axis=(0, 1)) for t in tiles])
    assert len(np.unique(np.round(means, 0), axis=0)) > n // 2
    assert img[30 + rows * 74 - 26:, : 12 * 48].std() > 0  # labels under the last row


def test_dataset_list_marks_card_only_datasets():
    from typer.testing import CliRunner

    from a3d_bench.cli import app

    res = CliRunner().invoke(app, ["dataset", "list", "--root", "datasets"])
    assert res.exit_code == 0, res.output
    line = next(ln for ln in res.output.splitlines() if ln.startswith("a3d-screw-train"))
    assert "3000 samples" in line and "card only" in line and "README.md" in line  # its data.h5 is not committed
