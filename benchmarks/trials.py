"""Trials per hour per core for each task, and the cost of the observation relative to physics.

One trial = reset (scene rebuild + settle + the one observation it returns: 4 cameras fused,
FPS) + one support attempt (approach, hold, operation, back-off). Physics-only = the attempt
alone. `observe s` is one extra observation timed on its own. `posed/parked` is the trial time
with the tool arm posed by IK (the default) over the same trials with it parked (v0.1 scene),
measured in the same run: the cost of mounting and tracking the tool arm.
All figures come from one run on this machine; compare the ratios, not absolute times.

    .venv/bin/python benchmarks/trials.py [--trials 5] [--tasks screw,push,pull,pickup]
"""
from __future__ import annotations

import argparse
import time

import numpy as np

from a3d_bench.eval.runner import make_env
from a3d_bench.methods import make_method


def measure(task: str, trials: int, tool_arm: str = "posed") -> dict:
    env = make_env(task, "train", {"tool_arm": tool_arm})
    u = env.unwrapped
    method = make_method("heuristic")
    env.reset(seed=0)  # warm-up: first render-system initialisation is not a per-trial cost
    t_reset, t_obs, t_attempt = [], [], []
    for i in range(trials):
        t0 = time.perf_counter()
        env.reset(seed=100 + i)  # includes one observation
        t1 = time.perf_counter()
        obs = u.observe()
        t2 = time.perf_counter()
        u.run_attempt(method.act(obs, []).action)
        t3 = time.perf_counter()
        t_reset.append(t1 - t0)
        t_obs.append(t2 - t1)
        t_attempt.append(t3 - t2)
    env.close()
    r, o, a = (float(np.median(x)) for x in (t_reset, t_obs, t_attempt))
    trial = r + a
    return {"task": task, "reset_s": r, "observe_s": o, "attempt_s": a, "trial_s": trial,
            "trials_per_hour_per_core": 3600.0 / trial, "trial_over_physics_only": trial / a}


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--trials", type=int, default=5)
    ap.add_argument("--tasks", default="screw,push,pull,pickup")
    args = ap.parse_args()
    print(f"{'task':7s} {'reset+obs s':>11s} {'observe s':>9s} {'attempt s':>9s} {'trial s':>8s} "
          f"{'trials/h/core':>13s} {'trial/physics':>13s} {'posed/parked':>12s}")
    for task in args.tasks.split(","):
        m = measure(task, args.trials)
        parked = measure(task, args.trials, tool_arm="parked")
        print(f"{task:7s} {m['reset_s']:11.3f} {m['observe_s']:9.3f} {m['attempt_s']:9.3f} {m['trial_s']:8.3f} "
              f"{m['trials_per_hour_per_core']:13.0f} {m['trial_over_physics_only']:13.2f} "
              f"{m['trial_s'] / parked['trial_s']:12.2f}")


if __name__ == "__main__":
    main()
