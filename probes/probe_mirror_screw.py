"""Is the screw task mirror-symmetric? (issue 54 item 5)

For a seeded episode on a desk whose top is symmetric about one of its own axes, a method's first
support is executed as the protocol does; then the mirror image of that attempt is executed: the
base placed as the reflection of its pose in the world's xz-plane (y -> -y), the hole that is the
reflection of the episode's hole, the support's point reflected and its hand frame reflected (the
hand flipped across its own finger axis, which maps the Panda hand onto itself), the thread hand
swapped, every other hidden parameter the same. A mirror-symmetric world gives the same verdict and
mirrored motions. One JSON line per pair, then a summary.

    .venv/bin/python probes/probe_mirror_screw.py [--method random] [--seeds 0:60] [--split train]
"""
from __future__ import annotations

import argparse
import json

import numpy as np
import sapien

from a3d_bench.eval.locked_tier import exit_if_test_tier

M_WORLD = np.diag([1.0, -1.0, 1.0])   # the world's reflection (y -> -y)
M_HAND = np.diag([1.0, -1.0, 1.0])    # the hand's own reflection across its finger axis (y)


def part_mirror(part) -> np.ndarray | None:
    """A reflection of the part frame (diag(1,-1,1) or diag(-1,1,1)) that maps the part onto itself."""
    def key(prims, m):
        out = []
        for q in prims:
            pos = tuple(np.round(m @ np.asarray(q.pos), 6))
            poly = tuple(sorted(tuple(np.round(m[:2, :2] @ np.asarray(v), 6)) for v in q.polygon))
            out.append((q.kind, tuple(np.round(q.size, 6)), pos, poly))
        return sorted(out)
    for m in (np.diag([1.0, -1.0, 1.0]), np.diag([-1.0, 1.0, 1.0])):
        if key(part.primitives, m) == key(part.primitives, np.eye(3)):
            return m
    return None


def mirror_pairs(catalog, split: str) -> list[tuple[str, str, np.ndarray]]:
    """(assembly, its mirror assembly, the part-frame reflection) for every symmetric base's holes."""
    out = []
    for a in catalog.split_assemblies("screw", split):
        m = part_mirror(catalog.part(a.base_part))
        if m is None:
            continue
        target = m @ np.asarray(a.coupling.anchor)
        twin = [b for b in catalog.split_assemblies("screw", split) if b.base_part == a.base_part
                and b.operated_part == a.operated_part and np.allclose(b.coupling.anchor, target, atol=1e-6)]
        if twin:
            out.append((a.id, twin[0].id, m))
    return out


def mirrored_pose(pose: sapien.Pose, m_part: np.ndarray) -> sapien.Pose:
    from a3d_bench.geometry import mat_to_quat, quat_to_mat

    R = M_WORLD @ quat_to_mat(np.asarray(pose.q)) @ m_part
    return sapien.Pose(p=(M_WORLD @ np.asarray(pose.p)).tolist(), q=list(mat_to_quat(R)))


def place(u, pose: sapien.Pose) -> None:
    """Put the base at `pose` and let it settle as an episode's start does, then re-mount the arm."""
    u.base_start = pose
    u._place(u.active, pose)
    for _ in range(int(0.2 * u.cfg.sim_freq)):
        u.scene.step()
    u._mount_tool_arm()
    u._cached_obs = None


def pair(env, method, seed: int, a: str, b: str, m_part: np.ndarray, swap_hand: bool = True) -> dict:
    """The attempt and its mirror image; `swap_hand=False` keeps the thread's hand (not a mirror
    image: the negative control of tests/sim/test_mirror_symmetry.py)."""
    from a3d_bench.tasks.support import SupportAction

    u = env.unwrapped
    env.reset(seed=seed, options={"assembly": a})
    hidden = dict(u.hidden)
    start = u.base_start
    obs = u.observe()
    method.reset(seed)
    act = method.act(obs, [], env=None).action
    first = u.run_attempt(act)
    env.reset(seed=seed, options={"assembly": b})
    place(u, mirrored_pose(start, m_part))
    u.set_hidden({**hidden, "thread_hand": -hidden["thread_hand"] if swap_hand else hidden["thread_hand"]})
    u.observe()
    twin = SupportAction(M_WORLD @ act.point, M_WORLD @ act.rotation @ M_HAND)
    second = u.run_attempt(twin)
    return {"seed": seed, "assembly": a, "mirror": b, "hand": hidden["thread_hand"],
            "success": [bool(first.success), bool(second.success)], "reason": [first.reason, second.reason],
            "yaw": [round(first.yaw, 3), round(second.yaw, 3)],
            "max_translation_mm": [round(first.max_translation * 1000, 2), round(second.max_translation * 1000, 2)],
            "max_rotation_deg": [round(first.max_rotation, 3), round(second.max_rotation, 3)]}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--method", default="random")
    ap.add_argument("--split", default="train")
    ap.add_argument("--seeds", default="0:60", help="start:stop")
    args = ap.parse_args()
    exit_if_test_tier(args.split, "the mirror probe")
    from a3d_bench.methods import make_method
    from a3d_bench.tasks.make import make_env

    lo, hi = (int(x) for x in args.seeds.split(":"))
    env = make_env("screw", args.split, {"max_attempts": 1})
    pairs = mirror_pairs(env.unwrapped.catalog, args.split)
    method = make_method(args.method)
    method.bind("screw")
    rows = []
    try:
        for seed in range(lo, hi):
            a, b, m = pairs[seed % len(pairs)]
            row = pair(env, method, seed, a, b, m)
            rows.append(row)
            print(json.dumps(row), flush=True)
    finally:
        env.close()
    same = sum(r["success"][0] == r["success"][1] for r in rows)
    print(f"# {len(rows)} pairs on {len(pairs)} mirror-symmetric assemblies ({args.method}, {args.split}): "
          f"same verdict {same}/{len(rows)} ({100 * same / max(1, len(rows)):.1f} %); success original "
          f"{sum(r['success'][0] for r in rows)}, mirrored {sum(r['success'][1] for r in rows)}")


if __name__ == "__main__":
    main()
