"""How hard today's support gripper pinches a pick-up rim: per finger, the contact force between
the finger and the object once the fingers have closed (before the lift), with the finger's joint
position and the catalog wall thickness of the assembly (issue 54 item 3: the grip is a PD spring
to a target past the wall, not a force-limited Franka Hand).

The heuristic's first support of each seeded episode is executed as the protocol does; the finger
forces are read right after the closing phase (PickUpEnv._begin_operation), then the attempt goes
on unchanged. One JSON line per episode, then a summary per wall thickness.

    .venv/bin/python probes/probe_pinch_force.py [--split train] [--seeds 0:48] [--hand franka]
"""
from __future__ import annotations

import argparse
import json

import numpy as np

from a3d_bench.eval.locked_tier import exit_if_test_tier

FINGERS = ("panda_leftfinger", "panda_rightfinger")


def finger_forces(u) -> dict[str, float]:
    """N of contact force between each finger link and the base, from the last physics step."""
    from a3d_bench.sim.builders import rigid_component

    base = rigid_component(u.active.base)
    links = {name: u.support.robot.links_map[name]._objs[0] for name in FINGERS}
    dt = 1.0 / u.cfg.sim_freq
    out = {name: 0.0 for name in FINGERS}
    for c in u.scene.get_contacts():
        b0, b1 = c.bodies
        for name, link in links.items():
            if {b0, b1} == {link, base} and c.points:
                out[name] += float(np.linalg.norm(np.sum([p.impulse for p in c.points], axis=0))) / dt
    return out


def probe(split: str, seeds: range, hand: str = "task") -> list[dict]:
    from a3d_bench.methods import make_method
    from a3d_bench.tasks.make import make_env
    from a3d_bench.tasks.pickup import PickUpEnv

    seen: dict = {}
    original = PickUpEnv._begin_operation

    def measured(self):
        original(self)
        if self._support_active:
            q = self.support.robot.get_qpos()[0].numpy()
            seen.update(forces=finger_forces(self), fingers=[float(x) for x in q[-2:]])

    PickUpEnv._begin_operation = measured
    from a3d_bench.sim.hands import HANDS

    env = make_env("pickup", split, {"max_attempts": 1}, **({} if hand == "task" else {"support_hand": HANDS[hand]}))
    method = make_method("heuristic")
    method.bind("pickup")
    rows = []
    try:
        for seed in seeds:
            seen.clear()
            obs, info = env.reset(seed=seed)
            u = env.unwrapped
            part = u.catalog.part(u.active.spec.base_part)
            _, _, _, _, step = env.step(method.act(obs, []).action)
            res = step["result"]
            rows.append({"seed": seed, "assembly": info["assembly"], "wall_m": float(part.params.get("wall", np.nan)),
                         "closed": bool(seen), "left_N": seen.get("forces", {}).get(FINGERS[0]),
                         "right_N": seen.get("forces", {}).get(FINGERS[1]), "finger_q_m": seen.get("fingers"),
                         "success": bool(res.success), "reason": res.reason, "max_rotation_deg": res.max_rotation})
            print(json.dumps(rows[-1]), flush=True)
    finally:
        PickUpEnv._begin_operation = original
        env.close()
    return rows


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--split", default="train")
    ap.add_argument("--seeds", default="0:48")
    ap.add_argument("--hand", default="task", choices=("task", "spring", "franka"),
                    help="the support's hand: the task's own (default) or one of sim/hands.py")
    args = ap.parse_args()
    exit_if_test_tier(args.split, "a probe")
    lo, hi = (int(v) for v in args.seeds.split(":"))
    rows = [r for r in probe(args.split, range(lo, hi), args.hand) if r["closed"]]
    walls = sorted({r["wall_m"] for r in rows})
    print("wall (mm) | episodes | pressing finger, N (median, min-max) | other finger, N (median, max) | "
          "both fingers in contact | success %")
    for w in walls:
        g = [r for r in rows if r["wall_m"] == w]
        f = np.sort(np.array([[r["left_N"], r["right_N"]] for r in g]), axis=1)
        both = int((f[:, 0] > 0.5).sum())
        print(f"{1000 * w:.0f} | {len(g)} | {np.median(f[:, 1]):.1f} ({f[:, 1].min():.1f}-{f[:, 1].max():.1f}) | "
              f"{np.median(f[:, 0]):.1f} ({f[:, 0].max():.1f}) | {both} | {100 * np.mean([r['success'] for r in g]):.0f}")


if __name__ == "__main__":
    main()
