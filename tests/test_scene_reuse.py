"""The scene is built once per env and reused across episodes (tasks/assembly_pool.py): an
episode must still be bit-identical given its seed, whatever ran before it in the process.
Every recorded number of each episode is compared between two orders of the same seeds and a
scene rebuilt at every reset (ManiSkill's reconfiguration_freq=1)."""
from __future__ import annotations

import numpy as np
import pytest

from a3d_bench.eval.protocol import run_episode
from a3d_bench.eval.runner import make_env
from a3d_bench.methods import make_method


def record(env, seed: int) -> dict:
    rec = run_episode(env, make_method("random", seed=5), seed)
    rows = [{k: v for k, v in a.row().items() if k not in ("method_time",)} for a in rec.attempts]
    clouds = [a.observation.points.copy() for a in rec.attempts]
    return {"assembly": rec.assembly, "rows": rows, "clouds": clouds}


def run_in_order(task: str, seeds: list[int], **env_kwargs) -> dict:
    env = make_env(task, "train", **env_kwargs)
    try:
        return {s: record(env, s) for s in seeds}
    finally:
        env.close()


@pytest.mark.parametrize("task,seeds", [("screw", [3, 8, 3, 11]), ("pickup", [2, 9, 4])])
def test_episode_is_identical_whatever_ran_before(task, seeds):
    forward = run_in_order(task, seeds)
    backward = run_in_order(task, seeds[::-1])
    rebuilt = run_in_order(task, seeds[1:2], reconfiguration_freq=1)
    assert len({forward[s]["assembly"] for s in seeds}) >= 2, "the seeds should switch assemblies"
    for s in seeds:
        for other in (backward, rebuilt) if s in rebuilt else (backward,):
            a, b = forward[s], other[s]
            assert a["assembly"] == b["assembly"]
            assert a["rows"] == b["rows"], (task, s)
            for ca, cb in zip(a["clouds"], b["clouds"]):
                assert np.array_equal(ca, cb), (task, s)


def test_unused_assemblies_stay_parked_out_of_view():
    env = make_env("push", "train")
    try:
        u = env.unwrapped
        obs, info = env.reset(seed=1)
        parked = [a for a in u.assemblies.values() if a is not u.active]
        assert len(parked) == len(u.specs) - 1
        for a in parked:
            pose = a.base.pose.raw_pose[0].numpy()
            assert np.linalg.norm(pose[:3]) > 10.0, "beyond every camera's far plane"
            assert a.base._objs[0].find_component_by_type(__import__("sapien").physx.PhysxRigidDynamicComponent).kinematic
        first = info["assembly"]
        _, info2 = env.reset(seed=next(s for s in range(2, 40)
                                       if u._pick_assembly({}, np.random.default_rng(s)) != first))
        assert info2["assembly"] != first
        old = u.assemblies[first]
        assert np.linalg.norm(old.base.pose.raw_pose[0, :3].numpy()) > 10.0, "the previous one went back"
    finally:
        env.close()
