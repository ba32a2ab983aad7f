"""How well the observation-side start-pose check (a3d_bench/methods/start_pose.py) predicts the
executor's refusal of a support start pose in contact (tasks/support_execution.py), per task.

For each of `episodes` resets, `candidates` support candidates on the observed base cloud (half
along the point's normal tilted by up to 45 deg, half a random upper-hemisphere direction; the
orientation completed as the protocol does, `protocol_rotations`) are judged by the check and then
placed in the real scene (`start_pose_refusal`: one physics step at the start pose, the state
restored after each). Prints one JSON line per task: how many candidates the scene refused, how
many of those the check caught, how many accepted poses it blocked, and the agreement.
tests/sim/test_start_pose.py asserts on `probe_task` at small size.

Usage: python probes/probe_start_pose.py [--tasks screw,push,pull,pickup] [--episodes 4]
       [--candidates 60] [--margin 0.0]
"""
from __future__ import annotations

import argparse
import json

import numpy as np

from a3d_bench.methods.base import protocol_rotations
from a3d_bench.methods.start_pose import start_pose_clear
from a3d_bench.tasks.support import SupportAction
from a3d_bench.tasks.make import make_env


def candidate_actions(obs, rng: np.random.Generator, n: int) -> tuple[np.ndarray, np.ndarray]:
    """(n, 3) points p_sp on the observed base and (n, 3, 3) their orientations."""
    base = obs.base_points
    idx = rng.integers(0, len(base), n)
    p, nrm = base[idx, :3].astype(np.float64), base[idx, 3:6].astype(np.float64)
    d = rng.normal(size=(n, 3))
    d[:, 2] = np.abs(d[:, 2])
    half = n // 2
    tilt = np.tan(np.deg2rad(rng.uniform(0, 45, half)))[:, None]
    d[:half] = nrm[:half] + tilt * rng.normal(size=(half, 3)) / np.sqrt(3)
    d /= np.linalg.norm(d, axis=1, keepdims=True)
    return p, protocol_rotations(obs, p, d)


def probe_task(task: str, episodes: int, candidates: int, margin: float = 0.0, seed: int = 0,
               split: str = "train") -> dict:
    """Counts over every candidate: `refused` by the scene, `refused_caught` (refused and blocked by
    the check), `accepted_blocked` (the scene accepts, the check blocks) and `agreement`."""
    from a3d_bench.eval.locked_tier import exit_if_test_tier

    exit_if_test_tier(split, "the start-pose probe")
    env = make_env(task, split)
    u = env.unwrapped
    rng = np.random.default_rng(seed)
    pred, truth = [], []
    try:
        for e in range(episodes):
            obs, _ = env.reset(seed=seed + e)
            p, R = candidate_actions(obs, rng, candidates)
            cloud = obs.points[:, :, :3].reshape(-1, 3)
            pred.append(start_pose_clear(cloud, p, R, u.cfg.support_clearance, u.support_finger_start, margin))
            truth.append(np.array([bool(u.start_pose_refusal(SupportAction(p[i], R[i]))) for i in range(len(p))]))
    finally:
        env.close()
    clear, refused = np.concatenate(pred), np.concatenate(truth)
    return {"task": task, "candidates": int(len(clear)), "refused": int(refused.sum()),
            "refused_caught": int((refused & ~clear).sum()), "accepted_blocked": int((~refused & ~clear).sum()),
            "agreement": round(float(np.mean(clear != refused)), 3)}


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
