"""The support gripper's geometry, the finger axis of the completed orientation and the
observation-side start-pose check, against the real scene (ManiSkill physics on CPU)."""
from __future__ import annotations

import importlib.util
from pathlib import Path

import numpy as np
import pytest

from a3d_bench.eval.runner import make_env
from a3d_bench.methods import make_method
from a3d_bench.sim.gripper_shape import gripper_pieces
from a3d_bench.geometry import (rotation_from_axes, rotation_from_direction, rotations_from_axes,
                                     rotations_from_directions)


def _probe(name: str):
    """A probe script of probes/ as a module (its functions, without running its main)."""
    path = Path(__file__).resolve().parents[2] / "probes" / f"{name}.py"
    spec = importlib.util.spec_from_file_location(name, path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def finger_positions(u) -> dict[str, np.ndarray]:
    links = {l.name: l for l in u.support.robot.get_links()}
    return {n: np.asarray(links[n]._objs[0].entity.pose.p) for n in ("panda_leftfinger", "panda_rightfinger")}


def test_batched_rotations_equal_the_single_ones():
    rng = np.random.default_rng(0)
    d, f = rng.normal(size=(100, 3)), rng.normal(size=(100, 3))
    d[:3] = [0.0, 0.0, 1.0]
    f[3] = d[3]  # a finger axis along d falls back to roll 0
    assert np.allclose(rotations_from_directions(d), [rotation_from_direction(x) for x in d], atol=1e-12)
    assert np.allclose(rotations_from_axes(d, f), [rotation_from_axes(x, y) for x, y in zip(d, f)], atol=1e-12)


def test_rotation_from_axes_opens_the_fingers_along_the_axis():
    R = rotation_from_axes([0.0, 0.0, 1.0], [1.0, 1.0, 0.3])
    assert np.allclose(R[:, 1], np.array([1.0, 1.0, 0.0]) / np.sqrt(2))
    assert np.allclose(R[:, 2], [0.0, 0.0, -1.0]) and np.isclose(np.linalg.det(R), 1.0)
    fingers = [p.vertices.mean(0) for p in gripper_pieces(0.04) if "finger" in p.name]
    assert np.ptp([c[1] for c in fingers]) > 0.09 and np.ptp([c[0] for c in fingers]) < 0.01  # hand y


@pytest.fixture(scope="module")
def pickup_env():
    env = make_env("pickup", "train")
    yield env
    env.close()


def test_pickup_grasp_fingers_straddle_the_wall(pickup_env):
    """The heuristic's rim grasp: after the approach the two fingers sit one inside and one outside
    the container's wall, i.e. they are apart along the radial direction, not along the wall."""
    u = pickup_env.unwrapped
    for seed in (3, 4):
        obs, _ = pickup_env.reset(seed=seed)
        action = make_method("heuristic").act(obs, []).action
        u._execute_support(action)
        f = finger_positions(u)
        apart = f["panda_leftfinger"] - f["panda_rightfinger"]
        radial = action.point - obs.base_points[:, :3].mean(0)
        radial[2] = 0.0
        cos = abs(apart[:2] @ radial[:2]) / np.linalg.norm(apart[:2]) / np.linalg.norm(radial[:2])
        assert cos > 0.95, (seed, cos)
        inner, outer = sorted(np.linalg.norm(f[n][:2] - obs.base_points[:, :2].mean(0)) for n in f)
        wall = np.linalg.norm(action.point[:2] - obs.base_points[:, :2].mean(0))
        assert inner < wall < outer, (seed, inner, wall, outer)


@pytest.mark.parametrize("task", ["pickup", "push"])
def test_start_pose_check_agrees_with_the_executor(task):
    """probes/probe_start_pose.py's draw at small size: the check from the observation and the
    scene's own refusal agree on at least 90 % (measured on 4 x 60: 93 % pick-up, 99 % push), and
    the check blocks at least 80 % of the poses the scene refuses (the rest touch surfaces the
    cameras do not see)."""
    r = _probe("probe_start_pose").probe_task(task, episodes=1, candidates=40)
    assert 5 <= r["refused"] <= 35, r  # the draw holds both kinds
    assert r["agreement"] >= 0.9, r
    assert r["refused_caught"] >= 0.8 * r["refused"], r


def test_a3d_start_check_picks_only_startable_supports():
    """With the check the pick-up A3D's choices are never refused for their start pose;
    without it some are (the unseen containers, where the learned pick collides most)."""
    env = make_env("pickup", "test")
    u = env.unwrapped
    refused = {True: 0, False: 0}
    for seed in range(1004, 1009):  # 1006 and 1007: the unchecked first choice collides (measured)
        obs, _ = env.reset(seed=seed)
        for check in (True, False):
            # the pick-up 0.3 checkpoint (world frame) on pick-up 0.4 scenes: their first observations
            # are the same (the hidden load acts after the parts settle), and this tests the check, not a result
            m = make_method("a3d-world-frame", start_check=check, allow_other_benchmark=True)
            m.reset(seed)
            refused[check] += bool(u.start_pose_refusal(m.act(obs, []).action))
    env.close()
    assert refused[True] == 0
    assert refused[False] >= 1, refused


def test_a3d_ranks_its_candidates_by_the_candidate_scores_hook():
    """A3DSupport.act chooses by `candidate_scores` (the hook the decision-rule probe overrides):
    ranking by the negated critic picks the critic's worst candidate, not the shipped choice."""
    from a3d_bench.methods.a3d import A3DSupport
    from a3d_bench.models.inputs import to_world_points

    class Worst(A3DSupport):
        def candidate_scores(self, x, out):
            self.seen = (x, out)
            return -out["candidate_score"][0]

    env = make_env("push", "train")
    obs, _ = env.reset(seed=1000)
    env.close()
    best, worst = A3DSupport(start_check=False), Worst(start_check=False)
    for m in (best, worst):
        m.reset(1000)
    a_best, a_worst = best.act(obs, []).action, worst.act(obs, []).action
    x, out = worst.seen
    cloud = to_world_points(x, x["points"][0, :, :3]).numpy()
    scores = out["candidate_score"][0].numpy()
    lowest = cloud[out["candidate_idx"][0, int(scores.argmin())]]
    highest = cloud[out["candidate_idx"][0, int(scores.argmax())]]
    np.testing.assert_allclose(a_worst.point, lowest, atol=1e-6)
    np.testing.assert_allclose(a_best.point, highest, atol=1e-6)
    assert np.linalg.norm(a_best.point - a_worst.point) > 1e-3
