"""Worker start-up: from process start to the first observation, for a first and a second process
on the same machine (issue 43 item 3: does anything carry over from one process to the next?).

Each process is a fresh Python that imports a3d_bench, builds the task's env and takes one
observation (reset), then a second one; per process it prints, in seconds:

    start->obs   wall time from the parent's spawn to the first observation's end
    import       `import a3d_bench` + the env and method modules
    build        make_env (ManiSkill env, robots, cameras; no render)
    first obs    the first reset's observation (the renderer's first frame)
    next obs     the second reset's observation (a warm renderer)

On the CPU renderer (lavapipe) the first frame is dominated by SAPIEN's BRDF look-up table,
computed once per process by a compute shader (svulkan2's generateBRDFLUT: 3.3 of ~3.5 s, measured
with a breakpoint, docs/results.md "Trial cost, part two"); no disk cache holds it, so the second
process pays it again. `--against REV` measures REV's code the same way in the same run.

    .venv/bin/python benchmarks/startup.py [--task screw] [--processes 2] [--against 9c8878d]
"""
from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

HERE = Path(__file__).resolve()


def measure(task: str, spawned: float) -> dict:
    """In the child: the stages of one process's start-up."""
    t0 = time.perf_counter()
    import a3d_bench
    from a3d_bench.eval.runner import make_env
    t1 = time.perf_counter()
    env = make_env(task, "train")
    t2 = time.perf_counter()
    env.reset(seed=0)
    t3 = time.perf_counter()
    first_end = time.time()
    env.reset(seed=1)
    t4 = time.perf_counter()
    env.close()
    return {"task": task, "code": str(Path(a3d_bench.__file__).resolve().parents[1]),
            "start_to_obs_s": first_end - spawned, "import_s": t1 - t0, "build_s": t2 - t1,
            "first_obs_s": t3 - t2, "next_obs_s": t4 - t3}


def line(label: str, i: int, m: dict) -> str:
    return (f"{label:>10s} {i:7d} {m['start_to_obs_s']:11.2f} {m['import_s']:7.2f} {m['build_s']:6.2f} "
            f"{m['first_obs_s']:9.2f} {m['next_obs_s']:8.2f}")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--task", default="screw")
    ap.add_argument("--processes", type=int, default=2)
    ap.add_argument("--against", metavar="REV", help="also measure this git revision, side by side")
    ap.add_argument("--json-out", help=argparse.SUPPRESS)  # child mode
    ap.add_argument("--spawned", type=float, help=argparse.SUPPRESS)
    args = ap.parse_args()
    if args.json_out:
        Path(args.json_out).write_text(json.dumps(measure(args.task, args.spawned)))
        return
    if args.processes < 1:
        ap.error(f"--processes must be >= 1, got {args.processes}")
    sys.path.insert(0, str(HERE.parent))
    from revision import run_child, worktree

    print(f"{'code':>10s} {'process':>7s} {'start->obs':>11s} {'import':>7s} {'build':>6s} {'first obs':>9s} "
          f"{'next obs':>8s}   (seconds, {args.task})", flush=True)
    rows = []

    def run_all(rev_root):
        sides = [(None, "this")] + ([(rev_root, args.against[:10])] if rev_root is not None else [])
        for i in range(1, args.processes + 1):
            for root, label in sides:
                m = run_child(root, HERE, ["--task", args.task, "--spawned", repr(time.time())])
                print(line(label, i, m), flush=True)
                rows.append({"code": label, "process": i, **m})

    if args.against:
        with worktree(args.against) as root:
            run_all(root)
    else:
        run_all(None)
    for r in rows:
        print(json.dumps(r))


if __name__ == "__main__":
    main()
