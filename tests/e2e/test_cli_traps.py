"""Bad input is refused with a named reason and exit 2, before anything is written, and a run never
deletes what is not its own (issue 40 item 6)."""
from __future__ import annotations

from typer.testing import CliRunner

from a3d_bench.cli import app

RUN = ["evaluate", "--method", "none", "--task", "push", "--episodes", "1", "--rounds", "1", "--quiet"]


def invoke(args):
    return CliRunner().invoke(app, args)


def test_negative_settings_and_seeds_exit_2_naming_the_value(tmp_path):
    for extra, reason in ((["--set", "pos_noise=-0.5"], "TaskConfig.pos_noise must be >= 0, got -0.5"),
                          (["--set", "settle_time=-1"], "TaskConfig.settle_time must be >= 0, got -1"),
                          (["--seed", "-1"], "seed must be >= 0, got -1")):
        out = tmp_path / extra[1].replace("=", "_")
        res = invoke(RUN + ["--out", str(out), *extra])
        assert res.exit_code == 2, (extra, res.output, res.exception)
        assert reason in res.output, (extra, res.output)
        assert not out.exists(), f"{extra}: a refused run left {out} behind"


def test_overwrite_replaces_the_results_and_keeps_the_users_own_files(tmp_path):
    out = tmp_path / "run"
    assert invoke(RUN + ["--out", str(out)]).exit_code == 0
    (out / "notes.txt").write_text("my notes")
    res = invoke(RUN + ["--out", str(out), "--overwrite"])
    assert res.exit_code == 0, res.output
    assert (out / "notes.txt").read_text() == "my notes"
    assert (out / "summary.json").exists()


def test_the_training_advice_names_an_option_that_exists():
    res = invoke(["train", "--help"])
    assert "--val-fraction" in res.output


def test_view_without_a_display_says_how_to_serve_the_web_viewer(tmp_path, monkeypatch):
    """Issue 40 item 7: no display gave winit's raw error; now exit 2 naming --web, and --web listens on
    this machine only unless --bind says otherwise."""
    rrd = tmp_path / "run.rrd"
    rrd.write_bytes(b"")
    monkeypatch.delenv("DISPLAY", raising=False)
    monkeypatch.delenv("WAYLAND_DISPLAY", raising=False)
    res = invoke(["view", str(rrd)])
    assert res.exit_code == 2 and "--web" in res.output and "localhost:9090" in res.output, res.output
    shown = invoke(["view", str(rrd), "--web", "--dry-run"]).output
    assert "--serve-web --bind 127.0.0.1" in shown, shown
