"""docs/dataset.md's commands run as written: its first ```bash block (generate, dataset list,
info, validate) and its ```python snippet (the PyTorch loader on the file that block made) are
taken from the doc and run from an empty folder, changed only where the doc says the test changes
them (`--samples 10000 --workers 2` -> `--samples 4 --workers 1`). datasets/README.md's commands
for the official training sets are checked against the committed cards and configs (not run:
10,000 samples each)."""
from __future__ import annotations

import json
import os
import re
import shlex
import subprocess
import sys
from pathlib import Path

from a3d_bench.workflows.generate import GenerateConfig

DOC = Path(__file__).resolve().parents[2] / "docs" / "dataset.md"
CLI = [sys.executable, "-m", "a3d_bench.cli"]
TINY = {"--samples 10000": "--samples 4", "--workers 2": "--workers 1"}  # what the doc says the test changes


def doc_blocks_of(text: str, kind: str) -> list[str]:
    return re.findall(rf"```{kind}\n(.*?)```", text, re.S)


def doc_blocks(kind: str) -> list[str]:
    return doc_blocks_of(DOC.read_text(), kind)


def command_lines(block: str) -> list[str]:
    """The block's commands, one per line: continuation lines joined, spaces collapsed."""
    return [" ".join(line.split()) for line in block.replace("\\\n", " ").splitlines() if line.strip()]


def test_the_doc_states_what_the_test_changes():
    text = " ".join(DOC.read_text().split())
    assert "runs as `--samples 4 --workers 1`" in text and "tests/e2e/test_dataset_doc.py" in text


def test_the_dataset_doc_runs_as_written(tmp_path):
    lines = command_lines(doc_blocks("bash")[0])
    for full, tiny in TINY.items():
        assert full in lines[0], f"the doc's first command no longer says {full!r}: update TINY and the doc"
        lines[0] = lines[0].replace(full, tiny)
    cmds = [shlex.split(line, comments=True) for line in lines]
    assert [c[:2] for c in cmds] == [["a3d-bench", "generate"], ["a3d-bench", "dataset"], ["a3d-bench", "dataset"],
                                    ["a3d-bench", "dataset"]], cmds
    env = {**os.environ, "OMP_NUM_THREADS": "1"}
    outputs = []
    for cmd in cmds:
        run = subprocess.run(CLI + cmd[1:], cwd=tmp_path, env=env, capture_output=True, text=True, timeout=600)
        assert run.returncode == 0, f"{shlex.join(cmd)} exited {run.returncode}:\n{run.stdout[-2000:]}{run.stderr[-3000:]}"
        outputs.append(run.stdout)
    data = tmp_path / "runs" / "data" / "my-screw-data" / "1.0.0"
    assert (data / "data.h5").is_file() and (data / "manifest.json").is_file()
    assert "my-screw-data" in outputs[1] and "ok:" in outputs[3]

    snippets = doc_blocks("python")
    assert len(snippets) == 1, "one PyTorch snippet in the doc"
    run = subprocess.run([sys.executable, "-c", snippets[0]], cwd=tmp_path, env=env, capture_output=True, text=True,
                         timeout=300)
    assert run.returncode == 0, run.stderr[-3000:]
    n, points, mask = run.stdout.strip().split(" ", 1)[0], *re.findall(r"\([^)]*\)", run.stdout)
    assert int(n) == 4, run.stdout
    assert points.startswith("(4, 2, ") and points.endswith(", 6)") and mask == "(4, 2)", run.stdout


README = DOC.parents[1] / "datasets" / "README.md"
OPTION_FIELDS = {"--task": "task", "--split": "split", "--samples": "samples", "--sampler": "sampler",
                 "--random-weight": "random_weight", "--side-weight": "side_weight",
                 "--random-max-tilt": "random_max_tilt", "--face-weight": "face_weight",
                 "--face-top-band": "face_top_band", "--seed": "seed", "--version": "version",
                 "--workers": "workers", "--out": "out"}


def test_the_official_training_sets_build_as_their_cards_say():
    """datasets/README.md's generate commands: each is its card's Reproduce line plus `--workers 2
    --out runs/official`, its config is the committed generate-config.json (so the command runs
    under the same identity, not a refused or a different dataset), one per task (benchmark 0.3/0.4's
    sets, built at the git tag benchmark-0.4; benchmark 1.0's come with its training)."""
    root = DOC.parents[1]
    text = README.read_text()
    section = text.split("## The official training sets", 1)[1]
    lines = [line for line in command_lines(doc_blocks_of(section, "bash")[0]) if line.startswith("a3d-bench generate")]
    assert len(lines) == 4
    built = {}
    for line in lines:
        args = shlex.split(line)[2:]
        opts = dict(zip(args[::2], args[1::2]))
        assert set(opts) <= set(OPTION_FIELDS), line
        fields = {OPTION_FIELDS[k]: v for k, v in opts.items()}
        for k in ("samples", "seed", "workers"):
            fields[k] = int(fields[k])
        for k in ("random_weight", "side_weight", "random_max_tilt", "face_weight", "face_top_band"):
            if k in fields:
                fields[k] = float(fields[k])
        cfg = GenerateConfig(**fields)
        folder = root / "datasets" / cfg.dataset_name / cfg.version
        stored = json.loads((folder / "generate-config.json").read_text())
        if stored.get("benchmark_version", "0.3") == cfg.identity().get("benchmark_version"):
            assert json.loads(json.dumps(cfg.identity())) == stored, line
        else:  # a set of an earlier benchmark: the same generator settings, built at its git tag
            assert {k: v for k, v in json.loads(json.dumps(cfg.identity())).items() if k in stored and k not in
                    ("catalog_digest", "catalog_version", "benchmark_version")} == \
                {k: v for k, v in stored.items() if k not in ("catalog_digest", "catalog_version", "benchmark_version")
                 and k in cfg.identity()}, line
            assert "benchmark-0.4" in text
        card = (folder / "README.md").read_text()
        reproduce = re.search(r"Reproduce \([^)]*\): `([^`]*)`", card).group(1)
        assert line == f"{reproduce} --workers 2 --out runs/official", line
        built[cfg.task] = (cfg.dataset_name, cfg.version)
    for task, (name, version) in built.items():
        assert f"{name} {version}" in text and f"{name} {version}" in (root / "README.md").read_text()
    assert set(built) == {"screw", "push", "pull", "pickup"}

