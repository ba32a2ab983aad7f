"""The command line as a user meets it: what `methods` / `tasks` list, a small generate -> dataset
list / info / validate round trip, and the error exits (bad values named, exit code 2, nothing
written)."""
from __future__ import annotations

import json

import pytest
from typer.testing import CliRunner

from a3d_bench.cli import app
from a3d_bench.methods.registry import list_methods
from a3d_bench.parts.catalog import Catalog
from a3d_bench.tasks import TASKS

runner = CliRunner()


def run(*args):
    res = runner.invoke(app, [str(a) for a in args])
    return res.exit_code, res.output + (res.stderr if res.stderr_bytes is not None else "")


def test_methods_lists_every_registered_method():
    code, out = run("methods")
    assert code == 0
    rows = dict(ln.split(None, 1) for ln in out.splitlines())
    assert sorted(rows) == sorted(list_methods())
    # what each is: the data samplers and the privileged references say so
    assert {m for m, role in rows.items() if role == "data sampler"} == {"side", "face", "hybrid"}
    assert rows["oracle"] == rows["oracle-blind"] == "privileged reference"
    assert rows["heuristic"] == rows["random"] == "rule" and rows["a3d"] == rows["dp3"] == "learned"


def test_tasks_lists_ids_and_the_catalogs_splits():
    code, out = run("tasks")
    assert code == 0
    cat = Catalog.load()
    for task, env_id in TASKS.items():
        line = next(ln for ln in out.splitlines() if ln.split()[:1] == [task])
        assert env_id in line
        for split in ("train", "test"):
            for ftype in cat.splits[task][split]:
                assert ftype in line, (task, split, ftype, line)


@pytest.mark.parametrize("args,message", [
    (["evaluate", "--method", "heuristic", "--task", "screw", "--set", "foo"], "--set 'foo' must look like key=value"),
    (["evaluate", "--method", "nope", "--task", "screw"], "nope"),
    (["evaluate", "--method", "heuristic", "--task", "screwx"], "unknown task 'screwx'; valid: screw, push, pull, pickup"),
    (["evaluate", "--method", "heuristic", "--task", "screw", "--set", "max_attempts=0"], "max_attempts must be > 0"),
    (["generate", "--task", "screwx", "--samples", "3"], "unknown task 'screwx'"),
    (["train", "--dataset", "/nonexistent", "--out", "OUT"], "no data.h5 in /nonexistent"),
    (["adapt", "--checkpoint", "/nonexistent.pt", "--dataset", "/nonexistent", "--out", "OUT"],
     "/nonexistent"),
    (["dataset", "validate", "/nonexistent"], "no data.h5 in /nonexistent"),
    (["dataset", "info", "/nonexistent"], "/nonexistent"),
])
def test_bad_input_exits_2_and_names_the_bad_value(args, message, tmp_path):
    args = [str(tmp_path / "out") if a == "OUT" else a for a in args]
    code, out = run(*args)
    assert code == 2, (code, out)
    assert message in out, out
    assert "Traceback" not in out
    assert not (tmp_path / "out").exists() or not any((tmp_path / "out").iterdir())


def test_generate_then_dataset_list_info_validate(tmp_path):
    code, out = run("generate", "--task", "push", "--split", "train", "--samples", "3", "--seed", "1",
                    "--workers", "1", "--out", tmp_path, "--quiet")
    assert code == 0, out
    made = [p.parent for p in tmp_path.glob("*/*/manifest.json")]
    assert len(made) == 1
    man = json.loads((made[0] / "manifest.json").read_text())
    assert man["samples"] == 3 and man["task"] == "push"

    code, out = run("dataset", "list", "--root", tmp_path)
    assert code == 0 and made[0].parent.name in out and "3 samples" in out, out
    code, out = run("dataset", "info", made[0])
    assert code == 0 and man["sha256"][:12] in out, out
    code, out = run("dataset", "validate", made[0])
    assert code == 0, out

    data = made[0] / "data.h5"
    raw = bytearray(data.read_bytes())
    raw[len(raw) // 2] ^= 0xFF
    data.write_bytes(bytes(raw))
    code, out = run("dataset", "validate", made[0])
    assert code == 1 and "sha256" in out, (code, out)


def test_report_paper_layout_writes_not_run_for_missing_cells(tmp_path):
    code, out = run("evaluate", "--method", "heuristic", "--task", "push", "--episodes", "1", "--rounds", "1",
                    "--set", "max_attempts=1", "--out", tmp_path / "runs" / "push-train-heuristic", "--quiet")
    assert code == 0, out
    code, out = run("report", "--runs", tmp_path / "runs", "--paper")
    assert code == 0, out
    lines = {ln.split(" | ")[0].strip("| "): ln for ln in out.splitlines() if ln.startswith("| ")}
    for method in ("random", "dp3", "llm", "a3d-no-topk", "a3d-no-adapt", "a3d"):
        assert lines[method].count("not run") == 8, lines[method]
    cells = [c.strip() for c in lines["heuristic"].strip("|").split("|")[1:]]
    assert cells[1].endswith("(n=1)") and cells.count("not run") == 7  # push train measured, the rest not
    code, out = run("report", "--runs", tmp_path / "runs")  # the default layout: measured rows only
    assert code == 0 and "llm" not in out and "not run" not in out


def test_a_methods_shipped_checkpoint_per_task_is_one_config():
    from a3d_bench.results.table import config_key

    def cfg(task, ckpt):
        return {"identity": {"eval": {"task": task}, "task_config": {},
                             "method_config": {"checkpoint": ckpt, "seed": 0, "dataset": {"name": f"a3d-{task}"},
                                               "checkpoint_sha256": f"{task}-digest"}}}
    screw = config_key(cfg("screw", "/x/assets/checkpoints/dp3-screw.pt"))
    push = config_key(cfg("push", "/x/assets/checkpoints/dp3-push.pt"))
    assert screw == push  # each task's own shipped file: one row in the table
    own = config_key(cfg("push", "/runs/my/model.pt"))
    assert own != push and own["method_config"]["checkpoint"] == "/runs/my/model.pt"
    # a shipped set of its own (assets/checkpoints/world-frame/): one row too, apart from the main set
    world = [config_key(cfg(t, f"/x/assets/checkpoints/world-frame/a3d-{t}.pt")) for t in ("screw", "push")]
    assert world[0] == world[1] and world[0] != push
    assert world[0]["method_config"]["checkpoint"] == "shipped (world-frame/a3d-TASK.pt)"


def test_a_methods_per_task_shown_height_is_one_config():
    """A3D shows push / pull bases at the training height by default and screw's as observed: one
    row; a cell at another scale_to is another row."""
    from a3d_bench.results.table import config_key

    def cfg(task, **extra):
        return {"identity": {"eval": {"task": task, "method": "a3d"}, "task_config": {},
                             "method_config": {"checkpoint": f"/x/assets/checkpoints/a3d-{task}.pt", "seed": 0,
                                               **extra}}}
    screw, pull = config_key(cfg("screw")), config_key(cfg("pull", scale_to=0.2))
    assert screw["method_config"] == pull["method_config"]
    other = config_key(cfg("pull", scale_to=0.3))
    assert other["method_config"]["scale_to"] == 0.3 and other != pull
