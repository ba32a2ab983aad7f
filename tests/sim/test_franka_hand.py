"""Benchmark 1.0's Franka Hand (sim/hands.py) on pick-up rims: closing on a wall, both fingers press
it and the force limit binds (70 N), on the thinnest, a middle and the thickest wall of every
pick-up type of catalog 2.0's train and validation tiers; the hand centres itself on the wall (the
compliant close). benchmark 0.4's spring hand, the negative control, presses with one finger only."""
from __future__ import annotations

import numpy as np
import pytest

from a3d_bench.parts.catalog import PUBLISHED_ROOTS, Catalog
from a3d_bench.sim.hands import FRANKA_HAND, SPRING_HAND

FINGERS = ("panda_leftfinger", "panda_rightfinger")
WALL_PARAM = {"basket": "wall", "bucket": "wall", "crate": "board"}


def normal_forces(u) -> dict[str, float]:
    """N of normal contact force between each finger link and the base, from the last physics step."""
    from a3d_bench.sim.builders import rigid_component

    base = rigid_component(u.active.base)
    links = {name: u.support.robot.links_map[name]._objs[0] for name in FINGERS}
    out = {name: 0.0 for name in FINGERS}
    for c in u.scene.get_contacts():
        for name, link in links.items():
            if set(c.bodies) == {link, base}:
                out[name] += sum(abs(float(np.dot(p.impulse, p.normal))) for p in c.points) * u.cfg.sim_freq
    return out


def rim_support(u, obs):
    """The support on the middle of the -x wall's top (across from the tool's +x grasp), from above."""
    from a3d_bench.geometry import quat_to_mat
    from a3d_bench.methods.base import protocol_action

    part = u.catalog.part(u.active.spec.base_part)
    lo, hi = part.bounds()
    t = float(part.params[WALL_PARAM[part.furniture_type]])
    local = np.array([lo[0] + t / 2, 0.0, hi[2]])
    b = u.base_pose()
    point = quat_to_mat(b[3:]) @ local + b[:3]
    return protocol_action(obs, point, np.array([0.0, 0.0, 1.0])), t


def chosen_assemblies(cat: Catalog) -> list[str]:
    """Per pick-up type of train and validation: the assemblies with the thinnest, a middle and the
    thickest wall."""
    out = []
    for tier in ("train", "validation"):
        by_type: dict[str, list] = {}
        for a in cat.split_assemblies("pickup", tier):
            part = cat.part(a.base_part)
            by_type.setdefault(part.furniture_type, []).append((float(part.params[WALL_PARAM[part.furniture_type]]), a.id))
        for rows in by_type.values():
            rows.sort()
            out += sorted({rows[0][1], rows[len(rows) // 2][1], rows[-1][1]})
    return out


CAT2 = Catalog.load(PUBLISHED_ROOTS["2.0.0"])


def pinch(hand, assembly: str):
    from a3d_bench.tasks.make import make_env
    from a3d_bench.tasks.pickup import PickUpEnv

    seen = {}
    original = PickUpEnv._begin_operation

    def measured(self):
        original(self)
        if self._support_active:
            seen["forces"] = normal_forces(self)
            seen["q"] = self.support.robot.get_qpos()[0].numpy()[-2:].copy()

    env = make_env("pickup", "train" if CAT2.tier(assembly) == "train" else "validation", {"max_attempts": 1},
                   catalog=CAT2, support_hand=hand)
    try:
        PickUpEnv._begin_operation = measured
        obs, _ = env.reset(seed=0, options={"assembly": assembly})
        act, wall = rim_support(env.unwrapped, obs)
        env.unwrapped.run_attempt(act)
    finally:
        PickUpEnv._begin_operation = original
        env.close()
    return seen, wall


@pytest.mark.parametrize("assembly", chosen_assemblies(CAT2))
def test_the_force_limit_binds_on_both_fingers(assembly):
    seen, wall = pinch(FRANKA_HAND, assembly)
    assert seen, f"{assembly}: the support never closed on the object"
    f = np.array([seen["forces"][n] for n in FINGERS])
    limit = FRANKA_HAND.finger_force_limit
    # both fingers press; the weaker presses with the drive's limit (the limit binds), the other with
    # the limit plus what the hand's hold adds on that side (measured up to ~17 %)
    assert abs(f.min() - limit) < 0.1 * limit and f.max() < 1.25 * limit, (assembly, wall, f)
    q = seen["q"]
    # centred on the wall (each finger's joint the same), the wall (with a basket's rim band) between them
    assert abs(q[0] - q[1]) < 2e-3 and wall - 1e-3 < q.sum() < wall + 0.025, (assembly, wall, q)


def test_the_spring_hand_presses_with_one_finger():
    seen, wall = pinch(SPRING_HAND, chosen_assemblies(CAT2)[0])
    f = sorted(seen["forces"].values())
    assert f[0] < 1.0 < f[1], f
