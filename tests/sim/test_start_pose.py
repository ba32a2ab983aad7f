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


def untrained_model(task: str):
    """A freshly initialised small A3D network (what is tested is how A3D ranks, not what it learned)."""
    import torch

    from a3d_bench.models.networks import A3DModel
    from a3d_bench.models.config import A3DConfig
    from sizes import SMALL_A3D

    torch.manual_seed(0)
    return A3DModel(A3DConfig.from_dict({**SMALL_A3D, "task": task})).eval()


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


RULE_METHODS = ("random", "side", "face", "heuristic", "heuristic-adaptive")


@pytest.fixture(scope="module")
def push_env():
    env = make_env("push", "train")
    yield env
    env.close()


def test_every_proposing_method_follows_the_start_pose_rule(push_env):
    """The start-pose rule (methods/start_pose.py), one for all: with the check every method's
    supports start clear of the scene (the executor refuses none on 3 episodes x 4 decisions);
    without it random and the face sampler lose some to `collision` (measured: 2 of 12 each)."""
    from a3d_bench.methods.start_pose import clear_start

    u = push_env.unwrapped
    refused = {}
    for name in RULE_METHODS:
        for check in (True, False):
            n = 0
            for seed in range(3):
                obs, _ = push_env.reset(seed=seed)
                m = make_method(name, start_check=check)
                m.reset(seed)
                for _ in range(4):
                    a = m.act(obs, []).action
                    n += bool(u.start_pose_refusal(a))
                    if check:
                        assert clear_start(obs, a.point[None], a.rotation[None])[0], (name, seed)
            refused[(name, check)] = n
    assert all(refused[(n, True)] == 0 for n in RULE_METHODS), refused
    assert refused[("random", False)] >= 1 and refused[("face", False)] >= 1, refused


def test_with_the_check_off_the_first_candidate_is_executed(push_env):
    """`start_check=False` is the method's first draw: the same support the checked method offers
    first (random's first of its draws), so the check only ever skips candidates."""
    from a3d_bench.methods.start_pose import START_CANDIDATES

    obs, _ = push_env.reset(seed=1)
    off = make_method("random", start_check=False)
    on = make_method("random")
    off.reset(1), on.reset(1)
    first = off.act(obs, []).action
    drawn = [on.draw(obs) for _ in range(START_CANDIDATES)]
    np.testing.assert_allclose(drawn[0].point, first.point)
    np.testing.assert_allclose(drawn[0].rotation, first.rotation)


def test_a3d_ranks_its_candidates_by_the_candidate_scores_hook():
    """A3DSupport.act chooses by `candidate_scores` (the hook the decision-rule probe overrides):
    ranking by the negated critic picks the critic's worst candidate, not its best."""
    from a3d_bench.methods.a3d import A3DSupport
    from a3d_bench.models.inputs import to_world_points

    class Worst(A3DSupport):
        def candidate_scores(self, x, out):
            self.seen = (x, out)
            return -out["candidate_score"][0]

    env = make_env("push", "train")
    obs, _ = env.reset(seed=1000)
    env.close()
    best, worst = (cls.from_model(untrained_model("push"), start_check=False) for cls in (A3DSupport, Worst))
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
