"""Does an A3D model's chosen support direction turn with the scene? For the first episodes of a
task/split, the decision on the observed clouds and on the same clouds (and p_op) turned about
gravity through the base's centroid by +-90 deg; printed with the turned decision's direction
turned back into the unturned frame (equivariant: it matches the unturned decision).

    .venv/bin/python probes/probe_turn_equivariance.py --task pull --split validation --types cabinet,wardrobe,dresser
"""
from __future__ import annotations

import argparse

import numpy as np

from a3d_bench.eval.runner import make_env
from a3d_bench.methods import make_method
from a3d_bench.tasks.observation import Observation


def turned(obs: Observation, deg: float) -> tuple[Observation, np.ndarray]:
    t = np.radians(deg)
    R = np.array([[np.cos(t), -np.sin(t), 0.0], [np.sin(t), np.cos(t), 0.0], [0.0, 0.0, 1.0]])
    c = obs.base_points[:, :3].mean(0)
    pts = obs.points.copy()
    pts[..., :3] = (pts[..., :3] - c) @ R.T + c
    pts[..., 3:] = pts[..., 3:] @ R.T
    return Observation(pts, (obs.p_op - c) @ R.T + c, obs.tool_state, obs.tool_grasp, obs.part_names, obs.task), R


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--task", default="pull")
    ap.add_argument("--split", default="validation", help="train or validation (the test tier is locked)")
    ap.add_argument("--types", default="", help="comma list of furniture types to keep (default: all)")
    ap.add_argument("--episodes", type=int, default=9)
    ap.add_argument("--checkpoint", default=None, help="default: the shipped checkpoint of the task")
    args = ap.parse_args()
    keep = {t for t in args.types.split(",") if t}
    from a3d_bench.eval.locked_tier import exit_if_test_tier

    exit_if_test_tier(args.split, "the turn-equivariance probe")
    env = make_env(args.task, args.split, {"max_attempts": 1})
    method = make_method("a3d", **({"checkpoint": args.checkpoint} if args.checkpoint else {}))
    method.bind(args.task)
    shown, seed = 0, 0
    try:
        while shown < args.episodes:
            obs, _ = env.reset(seed=seed)
            kind = env.unwrapped.active.spec.furniture_type
            if not keep or kind in keep:
                row = []
                for deg in (0, -90, 90):
                    o, R = turned(obs, deg)
                    method.reset(seed)
                    d = np.asarray(method.act(o, []).action.direction)
                    row.append(f"{deg:+4d}: {np.round(d, 2)} back {np.round(R.T @ d, 2)}")
                print(f"{kind:10s} seed {seed:3d} | " + " | ".join(row), flush=True)
                shown += 1
            seed += 1
    finally:
        env.close()


if __name__ == "__main__":
    main()
