"""Does a failed lift's tilt tell where the hidden load is? (issue 38 on benchmark 0.4's pick-up; re-measured on 1.0's.)

Runs a method's first attempt on pick-up episodes (the heuristic by default: it grasps the far side
whatever the load) and, for every lift that fails by tilting ("displaced" past 8 deg), compares the
direction the object tilted toward (the horizontal part of its rotated up-axis, read from the
attempt's motion m: what a method's interaction context holds) with where the load is:
  - `side_angle`: the angle between the tilt direction and the direction from the grasp line (tool
    grasp -> support point) to the loaded object's centre of mass, across that line: the load's side;
  - `centre_angle`: the angle between the tilt direction and the load's direction from the object's
    centre (where a method must move its support toward).
The load's position is rebuilt from the episode's hidden draw and its start pose (the env's
privileged labels: never shown to the method). Writes a CSV of every first attempt and a histogram
figure of both angles over the failed lifts.

Usage: python probes/probe_pickup_tilt.py [--split train] [--seeds 0:120] [--method heuristic]
       [--out runs/probes/pickup-tilt] [--world registered|probe] [--load 1.5:3.5]
`--world registered` (default): the pick-up task as this install registers it (benchmark 1.0: catalog
2.0.0, the Franka Hand, a 1.5-3.5 kg load). `--world probe`: probes/probe_pickup_world.py's build of
that world (the Franka Hand, catalog 2.0.0) with the load drawn from `--load` kg instead, as the
measurement in docs/results.md was made before the bump.
"""
from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np
import pandas as pd

from a3d_bench.eval.protocol import run_episode
from a3d_bench.geometry import quat_to_mat, tilt_direction
from a3d_bench.methods import make_method
from a3d_bench.sim.builders import rigid_component
from a3d_bench.tasks.make import make_env
from a3d_bench.eval.locked_tier import exit_if_test_tier


def _angle(a: np.ndarray, b: np.ndarray) -> float:
    na, nb = np.linalg.norm(a), np.linalg.norm(b)
    if na < 1e-9 or nb < 1e-9:
        return float("nan")
    return float(np.degrees(np.arccos(np.clip(a @ b / (na * nb), -1.0, 1.0))))


def load_world(u) -> tuple[np.ndarray, np.ndarray]:
    """(x, y) in the world at the episode's start of the loaded object's centre of mass and of the
    object's own centre (of its bounds)."""
    lo, hi = u.catalog.part(u.active.spec.base_part).bounds()
    R = quat_to_mat(u.base_start.q)
    com = np.asarray(rigid_component(u.active.base).cmass_local_pose.p)
    return (R @ com + np.asarray(u.base_start.p))[:2], (R @ ((lo + hi) / 2) + np.asarray(u.base_start.p))[:2]


def make_pickup(split: str, world: str, load: str):
    """The pick-up env as registered (`registered`) or probe_pickup_world's build with `load` (`probe`)."""
    if world == "registered":
        return make_env("pickup", split, {"max_attempts": 1})
    from probe_pickup_world import world_env  # probes/ is on the path when a probe runs

    return world_env(split, load, "franka", {"max_attempts": 1})


def probe(split: str, seeds: range, method: str, world: str = "registered", load: str = "1.5:3.5") -> pd.DataFrame:
    env = make_pickup(split, world, load)
    u = env.unwrapped
    m = make_method(method)
    m.bind("pickup")
    rows = []
    try:
        for s in seeds:
            rec = run_episode(env, m, s)
            a = rec.attempts[0]
            res = a.result
            load, centre = load_world(u)
            p_op = np.asarray(a.observation.p_op)[:2]
            row = {"seed": s, "assembly": rec.assembly, "success": bool(res.success), "reason": res.reason,
                   "max_rotation": res.max_rotation, **{f"hidden_{k}": v for k, v in rec.hidden.items()}}
            point = getattr(a.decision.action, "point", None)
            if point is not None and res.reason == "displaced":
                t = tilt_direction(res.motion[3:6])
                line = np.asarray(point)[:2] - p_op
                line /= max(np.linalg.norm(line), 1e-9)
                rel = load - p_op
                across = rel - (rel @ line) * line  # from the grasp line to the load, across it
                row.update(side_angle=_angle(t, across), centre_angle=_angle(t, load - centre),
                           load_from_line_m=float(np.linalg.norm(across)), tilt_deg=float(np.degrees(
                               np.linalg.norm(res.motion[3:6]))))
            rows.append(row)
    finally:
        env.close()
    return pd.DataFrame(rows)


def figure(df: pd.DataFrame, path: Path, title: str) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    failed = df.dropna(subset=["side_angle"])
    fig, axes = plt.subplots(1, 2, figsize=(9, 3.4), sharey=True)
    bins = np.arange(0, 181, 15)
    for ax, col, label in zip(axes, ("side_angle", "centre_angle"),
                              ("tilt vs the load's side of the grasp line", "tilt vs the load's direction from the centre")):
        ax.hist(failed[col], bins=bins, color="#4c72b0", edgecolor="white")
        ax.axvline(90, color="grey", lw=0.8, ls="--")
        ax.set_xlabel("angle (deg)")
        ax.set_title(f"{label}\n{(failed[col] < 90).mean():.0%} within 90 deg, median {failed[col].median():.0f}",
                     fontsize=9)
    axes[0].set_ylabel("failed first lifts")
    fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=120)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--split", default="train")
    ap.add_argument("--seeds", default="0:120", help="first:last (exclusive)")
    ap.add_argument("--method", default="heuristic")
    ap.add_argument("--out", default="runs/probes/pickup-tilt")
    ap.add_argument("--world", default="registered", choices=("registered", "probe"))
    ap.add_argument("--load", default="1.5:3.5", help="with --world probe: the load mass range, kg")
    args = ap.parse_args()
    exit_if_test_tier(args.split, "a probe")
    lo, hi = (int(v) for v in args.seeds.split(":"))
    df = probe(args.split, range(lo, hi), args.method, args.world, args.load)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    stem = f"{args.method}-{args.split}" + ("" if args.world == "registered" else f"-{args.world}-load{args.load}")
    df.to_csv(out / f"{stem}.csv", index=False)
    failed = df.dropna(subset=["side_angle"])
    title = (f"pick-up {args.world} {args.split}, {args.method}'s first lift, seeds {lo}-{hi - 1}: "
             f"{len(failed)} failed by tilting of {len(df)}")
    figure(df, out / f"{stem}.png", title)
    print(title)
    print(f"side of the grasp line: {(failed.side_angle < 90).mean():.1%} within 90 deg, median "
          f"{failed.side_angle.median():.1f} deg; load's direction from the centre: "
          f"{(failed.centre_angle < 90).mean():.1%} within 90 deg, median {failed.centre_angle.median():.1f} deg")
    print(f"wrote {out / f'{stem}.csv'} and .png")


if __name__ == "__main__":
    main()
