"""Trial throughput per task: where a trial's time goes, and how far it is from its physics.

One trial = reset(seed) (the episode's assembly onto the table, pose, settle, tool-arm mount and
the observation it returns) + the heuristic's decision + one support attempt (approach, hold,
operation, back-off). Per task, over `--trials` trials after one warm-up reset (the scene build is
a per-process cost, not a per-trial one), it prints the means of:

    physics s   time inside ManiSkillScene.step() during the trial (the limit at this sim rate)
    attempt s   the support attempt (run_attempt), physics included
    observe s   the observation (render 4 cameras + fuse + FPS), inside reset
    reset s     the whole reset, its observation included
    trial s     reset + decision + attempt
    trials/h/core, trial / physics

and one JSON line per task: {"task", "trial_s", "physics_s", "trial_over_physics",
"trials_per_hour_per_core", ...}.

`--against REV` measures git revision REV the same way in the same run (a worktree, see
benchmarks/revision.py), task by task alternating with this checkout, and prints the speed-up
(REV trial time / this trial time). Only library calls that exist in both revisions are used.

    .venv/bin/python benchmarks/trials.py [--trials 10] [--tasks screw,push,pull,pickup] [--against 5d5e0c6]
"""
from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

HERE = Path(__file__).resolve()


def measure(task: str, trials: int, overrides: dict) -> dict:
    """Run in the process whose a3d_bench is under test."""
    import numpy as np
    from mani_skill.envs.scene import ManiSkillScene

    import a3d_bench
    from a3d_bench.eval.runner import make_env
    from a3d_bench.methods import make_method

    from timers import patch

    clock = {"physics": 0.0, "observe": 0.0}
    patch(ManiSkillScene, "step", clock, "physics")
    env = make_env(task, "train", overrides)
    u = env.unwrapped
    patch(type(u), "observe", clock, "observe")
    method = make_method("heuristic")
    method.bind(task)
    env.reset(seed=0)  # warm-up: scene build and first render are per-process costs
    rows = []
    for i in range(trials):
        clock["physics"] = clock["observe"] = 0.0
        t0 = time.perf_counter()
        obs, _ = env.reset(seed=100 + i)
        t1 = time.perf_counter()
        obs_s = clock["observe"]
        method.reset(100 + i)
        action = method.act(obs, []).action
        t2 = time.perf_counter()
        u.run_attempt(action)
        t3 = time.perf_counter()
        rows.append({"reset_s": t1 - t0, "observe_s": obs_s, "decide_s": t2 - t1, "attempt_s": t3 - t2,
                     "trial_s": t3 - t0, "physics_s": clock["physics"]})
    env.close()
    mean = {k: float(np.mean([r[k] for r in rows])) for k in rows[0]}
    return {"task": task, "trials": trials, "a3d_bench": a3d_bench.__version__,
            "code": str(Path(a3d_bench.__file__).resolve().parents[1]), **mean,
            "trials_per_hour_per_core": 3600.0 / mean["trial_s"],
            "trial_over_physics": mean["trial_s"] / mean["physics_s"]}


HEADER = (f"{'task':7s} {'code':>10s} {'physics s':>9s} {'attempt s':>9s} {'observe s':>9s} {'reset s':>8s} "
          f"{'trial s':>8s} {'trials/h/core':>13s} {'trial/physics':>13s}")


def line(m: dict, label: str) -> str:
    return (f"{m['task']:7s} {label:>10s} {m['physics_s']:9.3f} {m['attempt_s']:9.3f} {m['observe_s']:9.3f} "
            f"{m['reset_s']:8.3f} {m['trial_s']:8.3f} {m['trials_per_hour_per_core']:13.0f} "
            f"{m['trial_over_physics']:13.2f}")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--trials", type=int, default=10)
    ap.add_argument("--tasks", default="screw,push,pull,pickup")
    ap.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                    help="task config override for this checkout's side (e.g. tool_arm=parked)")
    ap.add_argument("--against", metavar="REV", help="also measure this git revision, side by side")
    ap.add_argument("--json-out", help=argparse.SUPPRESS)  # child mode: measure one task, write JSON
    args = ap.parse_args()
    if args.trials < 1:
        ap.error(f"--trials must be >= 1, got {args.trials}")
    overrides = {}
    for kv in args.set:
        if "=" not in kv:
            ap.error(f"--set expects KEY=VALUE, got {kv!r}")
        k, v = kv.split("=", 1)
        overrides[k] = json.loads(v) if v[:1] in "0123456789-[{tf" and v not in ("t", "f") else v
    tasks = args.tasks.split(",")
    if args.json_out:
        Path(args.json_out).write_text(json.dumps(measure(tasks[0], args.trials, overrides)))
        return
    sys.path.insert(0, str(HERE.parent))
    from revision import run_child, worktree

    child = ["--trials", str(args.trials)] + [f"--set={kv}" for kv in args.set]
    results = []
    print(HEADER, flush=True)

    def run_all(rev_root):
        for task in tasks:
            m = run_child(None, HERE, ["--tasks", task, *child])
            print(line(m, "this"), flush=True)
            ref = None
            if rev_root is not None:
                ref = run_child(rev_root, HERE, ["--tasks", task, "--trials", str(args.trials)])
                if Path(ref["code"]) != rev_root:
                    raise SystemExit(f"the child imported a3d_bench from {ref['code']}, not {rev_root}")
                print(line(ref, args.against[:10]), flush=True)
            results.append((m, ref))

    if args.against:
        with worktree(args.against) as root:
            run_all(root.resolve())
    else:
        run_all(None)
    if args.against:
        print(f"\nspeed-up against {args.against} (its trial time / this trial time, same run):")
        for m, ref in results:
            print(f"  {m['task']:7s} {ref['trial_s'] / m['trial_s']:6.2f}x   trials/h/core "
                  f"{ref['trials_per_hour_per_core']:7.0f} -> {m['trials_per_hour_per_core']:7.0f}")
    for m, ref in results:
        out = {k: m[k] for k in ("task", "trial_s", "physics_s", "trial_over_physics", "trials_per_hour_per_core",
                                 "attempt_s", "observe_s", "reset_s")}
        if ref is not None:
            out.update(against=args.against, against_trial_s=ref["trial_s"],
                       against_trial_over_physics=ref["trial_over_physics"],
                       speedup=ref["trial_s"] / m["trial_s"])
        print(json.dumps(out))


if __name__ == "__main__":
    main()
