"""Dataset generation throughput: samples per hour with 1 and 2 workers, bytes per sample.

Each run generates `--samples` samples (hybrid sampler, seed 0) into a fresh temporary folder;
the wall time includes the workers' start-up (process spawn, env build). `--against REV` runs
the same generations with git revision REV (a worktree, benchmarks/revision.py) in the same run,
alternating with this checkout, and prints the speed-up per worker count.

    .venv/bin/python benchmarks/generate.py [--samples 200] [--task screw] [--against 5d5e0c6]
"""
from __future__ import annotations

import argparse
import json
import sys
import tempfile
import time
from pathlib import Path

HERE = Path(__file__).resolve()


def run(task: str, samples: int, workers: int) -> dict:
    """In the process whose a3d_bench is under test."""
    import a3d_bench
    try:  # a revision from before the workflows package (issue 39) has it in data/; the editable
        # install's finder would otherwise hand a worktree child this checkout's workflows module
        from a3d_bench.data.generate import GenerateConfig, generate
    except ImportError:
        from a3d_bench.workflows.generate import GenerateConfig, generate

    with tempfile.TemporaryDirectory() as tmp:
        t0 = time.perf_counter()
        d = generate(GenerateConfig(task, "train", samples=samples, workers=workers, out=tmp), progress=False)
        dt = time.perf_counter() - t0
        man = json.loads((d / "manifest.json").read_text())
    return {"task": task, "samples": samples, "workers": workers, "wall_s": dt,
            "samples_per_hour": samples / dt * 3600.0, "bytes_per_sample": man["bytes_per_sample"],
            "code": str(Path(a3d_bench.__file__).resolve().parents[1]), "a3d_bench": a3d_bench.__version__}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--samples", type=int, default=200)
    ap.add_argument("--task", default="screw")
    ap.add_argument("--workers", default="1,2", help="worker counts to measure, comma-separated")
    ap.add_argument("--against", metavar="REV", help="also measure this git revision, side by side")
    ap.add_argument("--json-out", help=argparse.SUPPRESS)
    args = ap.parse_args()
    workers = [int(w) for w in args.workers.split(",")]
    if args.json_out:
        Path(args.json_out).write_text(json.dumps(run(args.task, args.samples, workers[0])))
        return
    sys.path.insert(0, str(HERE.parent))
    from revision import run_child, worktree

    rows = []

    def measure_all(rev_root):
        for w in workers:
            child = ["--task", args.task, "--samples", str(args.samples), "--workers", str(w)]
            m = run_child(None, HERE, child)
            print(f"this      {w} worker(s): {m['samples_per_hour']:8.0f} samples/h ({m['wall_s']:.1f} s)", flush=True)
            ref = None
            if rev_root is not None:
                ref = run_child(rev_root, HERE, child)
                if Path(ref["code"]) != rev_root:
                    raise SystemExit(f"the child imported a3d_bench from {ref['code']}, not {rev_root}")
                print(f"{args.against[:9]:9s} {w} worker(s): {ref['samples_per_hour']:8.0f} samples/h "
                      f"({ref['wall_s']:.1f} s)", flush=True)
            rows.append((m, ref))

    print(f"task {args.task}, {args.samples} samples per run (wall time includes the workers' start-up)")
    if args.against:
        with worktree(args.against) as root:
            measure_all(root.resolve())
    else:
        measure_all(None)
    if len(rows) > 1:
        print(f"scaling {rows[-1][0]['workers']} / {rows[0][0]['workers']} workers (this): "
              f"{rows[-1][0]['samples_per_hour'] / rows[0][0]['samples_per_hour']:.2f}")
    best = rows[-1][0]
    print(f"bytes per sample: {best['bytes_per_sample']:.0f}; 10,000 samples with {best['workers']} worker(s): "
          f"{10000 / best['samples_per_hour']:.2f} h")
    for m, ref in rows:
        out = {k: m[k] for k in ("task", "workers", "samples", "samples_per_hour", "wall_s")}
        if ref is not None:
            out.update(against=args.against, against_samples_per_hour=ref["samples_per_hour"],
                       speedup=m["samples_per_hour"] / ref["samples_per_hour"])
        print(json.dumps(out))


if __name__ == "__main__":
    main()
