"""The command line: every command has --help; doctor passes on a working install."""
from __future__ import annotations

import pytest
from typer.testing import CliRunner

from a3d_bench.cli import app

runner = CliRunner()


@pytest.mark.parametrize("cmd", [[], ["doctor"], ["assets"], ["assets", "build"], ["assets", "verify"],
                                 ["assets", "list"], ["assets", "show"], ["assets", "render"]])
def test_help(cmd):
    res = runner.invoke(app, cmd + ["--help"])
    assert res.exit_code == 0, res.output
    assert "Usage" in res.output


def test_doctor_passes():
    res = runner.invoke(app, ["doctor"])
    assert res.exit_code == 0, res.output
    assert res.output.count("[PASS]") >= 6 and "FAIL" not in res.output


def test_assets_render(tmp_path):
    out = tmp_path / "sheet.png"
    res = runner.invoke(app, ["assets", "render", "--out", str(out), "--size", "48"])
    assert res.exit_code == 0, res.output
    from PIL import Image

    img = Image.open(out)
    assert img.size[0] == 12 * 48


def test_dataset_list_marks_card_only_datasets():
    from typer.testing import CliRunner

    from a3d_bench.cli import app

    res = CliRunner().invoke(app, ["dataset", "list", "--root", "datasets"])
    assert res.exit_code == 0, res.output
    line = next(ln for ln in res.output.splitlines() if ln.startswith("a3d-screw-train"))
    assert "3000 samples" in line and "card only" in line and "README.md" in line  # its data.h5 is not committed
