"""Dataset generation throughput: samples per hour with 1 and 2 workers, bytes per sample.

    .venv/bin/python benchmarks/generate.py [--samples 12] [--task screw]

Both runs use the same seed and sample count in fresh temporary folders; the ratio of the two
rates shows the scaling (2 cores here).
"""
from __future__ import annotations

import argparse
import json
import tempfile
import time

from a3d_bench.data.generate import GenerateConfig, generate


def run(task: str, samples: int, workers: int) -> tuple[float, float]:
    with tempfile.TemporaryDirectory() as tmp:
        t0 = time.perf_counter()
        d = generate(GenerateConfig(task, "train", samples=samples, workers=workers, out=tmp), progress=False)
        dt = time.perf_counter() - t0
        man = json.loads((d / "manifest.json").read_text())
    return samples / dt * 3600.0, man["bytes_per_sample"]


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--samples", type=int, default=12)
    ap.add_argument("--task", default="screw")
    args = ap.parse_args()
    r1, b1 = run(args.task, args.samples, 1)
    r2, _ = run(args.task, args.samples, 2)
    print(f"task {args.task}, {args.samples} samples per run (includes env start-up)")
    print(f"1 worker : {r1:8.0f} samples/h")
    print(f"2 workers: {r2:8.0f} samples/h   ratio {r2 / r1:.2f}")
    print(f"bytes per sample: {b1:.0f}")
    print(f"10,000 samples with 2 workers: {10000 / r2:.1f} h")


if __name__ == "__main__":
    main()
