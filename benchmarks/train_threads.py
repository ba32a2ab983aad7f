"""Training throughput of the thread layouts of a 2-core machine, measured side by side in one run:
real `a3d-bench train` runs on a real dataset, (a) one run at 1 thread, (b) one run at 2 threads,
(c) two 1-thread runs at once. Each run's step times are read back from its last.pt (the trainer
records every step's seconds and threads); the medians are printed with the throughput (steps
per second over all runs together) of the two layouts that fill both cores, (b) and (c), which is
what `JOBS` x `THREADS` of scripts/v10_pipeline.sh chooses between. A3D is measured on its first
(scoring) stage, the largest; the input preparation is done once and shared, so it is not timed.
Compare ratios, not absolute times (noisy machines).

    .venv/bin/python benchmarks/train_threads.py --dataset datasets/a3d-screw-train/5.0.0 [--method a3d|dp3] [--steps 40]
"""
from __future__ import annotations

import argparse
import shutil
import statistics
import subprocess
import sys
import tempfile
from pathlib import Path

from a3d_bench.models.checkpoint import read_checkpoint

CLI = [sys.executable, "-m", "a3d_bench.cli"]


def train_cmd(method: str, dataset: str, out: Path, steps: int, threads: int) -> list[str]:
    spec = f"{steps},1,1" if method == "a3d" else str(steps)
    return [*CLI, "train", "--method", method, "--dataset", dataset, "--out", str(out), "--steps", spec,
            "--seed", "0", "--threads", str(threads), "--device", "cpu", "--quiet"]


def step_seconds(out: Path, method: str) -> list[float]:
    ck = read_checkpoint(out / "last.pt")
    history = ck["history"]["scoring"] if method == "a3d" else ck["history"]
    return [h["seconds"] for h in history[1:]]  # the first step warms up the allocator


def run_all(cmds: list[list[str]]) -> None:
    procs = [subprocess.Popen(c, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True) for c in cmds]
    for p, c in zip(procs, cmds):
        _, err = p.communicate()
        if p.returncode:
            raise SystemExit(f"{' '.join(c)} failed ({p.returncode}):\n{err[-2000:]}")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--dataset", required=True, help="dataset folder (datasets/NAME/VERSION)")
    ap.add_argument("--method", choices=("a3d", "dp3"), default="a3d")
    ap.add_argument("--steps", type=int, default=40, help="timed steps per run")
    args = ap.parse_args()
    with tempfile.TemporaryDirectory(prefix="train-threads-") as tmp:
        root = Path(tmp)
        warm = root / "warm"  # prepares the inputs once (A3D caches them in its run folder)
        run_all([train_cmd(args.method, args.dataset, warm, 2, 2)])
        caches = sorted(warm.glob("prepared-*.pt"))

        def fresh(name: str) -> Path:
            d = root / name
            d.mkdir()
            for c in caches:
                shutil.copy(c, d / c.name)
            return d

        layouts = {"a: 1 run x 1 thread": [1], "b: 1 run x 2 threads": [2], "c: 2 runs x 1 thread at once": [1, 1]}
        medians: dict[str, list[float]] = {}
        for name, threads in layouts.items():
            outs = [fresh(f"{name[0]}{i}") for i in range(len(threads))]
            run_all([train_cmd(args.method, args.dataset, o, args.steps, t) for o, t in zip(outs, threads)])
            medians[name] = [statistics.median(step_seconds(o, args.method)) for o in outs]
    print(f"{args.method} training on {args.dataset}, {args.steps} steps per run"
          f"{' (scoring stage)' if args.method == 'a3d' else ''}; median seconds per step:")
    for name, m in medians.items():
        print(f"  {name:30s} " + ", ".join(f"{s:.3f} s" for s in m))
    b = 1 / medians["b: 1 run x 2 threads"][0]
    c = sum(1 / s for s in medians["c: 2 runs x 1 thread at once"])
    a = medians["a: 1 run x 1 thread"][0]
    print(f"  speed-up of the 2nd thread for one run (a / b):  {a * b:.2f} x")
    print(f"  throughput on 2 cores, b: {b:.3f} steps/s; c: {c:.3f} steps/s;  c / b = {c / b:.2f}")


if __name__ == "__main__":
    main()
