"""Per task, how well the observation-side start-pose check predicts the executor's refusal of a
support start pose in contact (a3d_bench/eval/start_pose_probe.py says how it is measured).

Prints one JSON line per task: how many candidates the scene refused, how many of those the check
caught, how many accepted poses it blocked, and the agreement.

Usage: python scripts/probe_start_pose.py [--tasks screw,push,pull,pickup] [--episodes 4]
       [--candidates 60] [--margin 0.0]
"""
from __future__ import annotations

import argparse
import json

from a3d_bench.eval.start_pose_probe import probe_task


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--tasks", default="screw,push,pull,pickup")
    ap.add_argument("--episodes", type=int, default=4)
    ap.add_argument("--candidates", type=int, default=60)
    ap.add_argument("--margin", type=float, default=0.0)
    a = ap.parse_args()
    for task in a.tasks.split(","):
        print(json.dumps(probe_task(task, a.episodes, a.candidates, a.margin)), flush=True)


if __name__ == "__main__":
    main()
