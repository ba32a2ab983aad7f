"""The four tasks on real ManiSkill physics (CPU): sanity floor, heuristic, bad support, determinism,
observations and bad input. Small sizes; the measured rates at scale are in docs/results.md."""
from __future__ import annotations

import numpy as np
import pytest

from a3d_bench.eval.protocol import run_episode
from a3d_bench.geometry import pose_to_mat
from a3d_bench.eval.runner import EvalConfig, make_env
from a3d_bench.tasks.support import SupportAction
from a3d_bench.methods import Decision, SupportMethod, make_method
from a3d_bench.parts.spec import CatalogError
from a3d_bench.errors import ConfigError
from a3d_bench.tasks import TASKS
from a3d_bench.tasks.support import make_action

from helpers import nominal_overrides

SEEDS = [11, 12, 13, 14, 15, 16]


@pytest.fixture(scope="module", params=sorted(TASKS))
def task_env(request):
    env = make_env(request.param, "train")
    yield request.param, env
    env.close()


def rate(env, method, seeds):
    return float(np.mean([run_episode(env, method, s).success for s in seeds]))


def test_unsupported_base_fails_and_moves(task_env):
    task, env = task_env
    for s in SEEDS[:4]:
        rec = run_episode(env, make_method("none"), s)
        assert not rec.success
        first = rec.attempts[0].result
        assert first.reason == "displaced", (task, first.reason)
        u = env.unwrapped
        assert first.max_translation > u.cfg.max_translation or first.max_rotation > u.cfg.max_rotation


def test_heuristic_succeeds_in_a_majority_with_nominal_physics(task_env):
    """The geometry works: with every hidden parameter at its nominal value (a v0.2-like episode)
    the heuristic's static rule holds in most episodes (with the hidden draws it is meant to fail
    often: docs/results.md)."""
    task, _ = task_env
    env = make_env(task, "train", nominal_overrides(task))
    try:
        assert rate(env, make_method("heuristic"), SEEDS) >= 0.5, task
    finally:
        env.close()


def test_support_next_to_the_operation_point_fails(task_env):
    """A deliberately bad support: pressing straight down on the base point nearest p_op."""
    task, env = task_env
    fails = 0
    for s in SEEDS[:3]:
        obs, _ = env.reset(seed=s)
        pts = obs.base_points
        up = pts[pts[:, 5] > 0.8]
        i = int(np.argmin(np.linalg.norm(up[:, :2] - obs.p_op[:2], axis=1)))
        _, _, _, _, info = env.step(make_action(up[i, :3], [0, 0, 1]))
        fails += not info["result"].success
    assert fails >= 2, task


def test_same_seed_same_result_and_seeds_vary(task_env):
    task, env = task_env
    m = make_method("random", seed=3)
    a = run_episode(env, m, 21)
    b = run_episode(env, m, 21)
    def rows(rec):
        return [{k: v for k, v in x.row().items() if k not in ("method_time", "sim_time")} for x in rec.attempts]

    assert rows(a) == rows(b)
    poses = set()
    for s in range(30, 36):
        _, info = env.reset(seed=s)
        poses.add((info["assembly"], tuple(np.round(info["base_pose"], 4))))
    assert len(poses) == 6 and len({p[0] for p in poses}) >= 2


def test_observation_contract(task_env):
    task, env = task_env
    obs, info = env.reset(seed=5)
    u = env.unwrapped
    n_parts = 1 if task == "pickup" else 2
    assert obs.points.shape == (n_parts, u.cfg.points_per_part, 6)
    assert np.allclose(np.linalg.norm(obs.points[..., 3:], axis=-1), 1.0, atol=1e-3)
    # the base cloud lies on the base part: inside its (posed) bounding box
    lo, hi = u.catalog.part(u.active.spec.base_part).bounds()
    T = np.linalg.inv(pose_to_mat(u.base_pose()))
    local = obs.base_points[:, :3] @ T[:3, :3].T + T[:3, 3]
    assert np.all(local >= lo - 0.01) and np.all(local <= hi + 0.01)
    assert obs.p_op.shape == (3,) and obs.tool_state.shape == (7,)
    assert obs.tool_grasp.shape == (7,) and abs(np.linalg.norm(obs.tool_grasp[3:]) - 1) < 1e-6
    assert set(obs) == {"points", "p_op", "tool_state", "tool_grasp"}


class Garbage(SupportMethod):
    def __init__(self, kind):
        self.kind = kind

    def act(self, obs, context, env=None):
        if self.kind == "raise":
            raise RuntimeError("boom")
        if self.kind == "nan":
            return Decision(np.full(12, np.nan))
        if self.kind == "string":
            return "support here please"
        return Decision(SupportAction(obs.p_op + [5.0, 5.0, 0], np.eye(3)))  # far off the part


@pytest.mark.parametrize("kind, reason", [("raise", "method_error"), ("nan", "nan"), ("string", "type"),
                                          ("off", "off_part")])
def test_garbage_method_is_a_recorded_failed_attempt(kind, reason):
    env = make_env("screw", "train")
    try:
        rec = run_episode(env, Garbage(kind), 7)
    finally:
        env.close()
    assert len(rec.attempts) == 3
    assert all(a.result.reason == reason and not a.result.valid for a in rec.attempts)
    assert not rec.success


def test_a_sampled_gym_action_is_a_real_attempt():
    """Issue 40 item 5: `action_space.sample()` (a random 3x3 is no rotation, the point lies anywhere in
    the workspace) is executed as the support at the nearest base point with the nearest rotation,
    so a random agent runs real attempts; NaN stays a recorded invalid attempt."""
    from a3d_bench.tasks.support import nearest_rotation

    env = make_env("push", "train", {"max_attempts": 2})
    try:
        obs, _ = env.reset(seed=3)
        env.action_space.seed(0)
        a = env.action_space.sample()
        assert env.action_space.contains(a)
        R = nearest_rotation(a[3:].reshape(3, 3))
        assert np.allclose(R.T @ R, np.eye(3), atol=1e-9) and np.isclose(np.linalg.det(R), 1.0)
        _, _, _, _, info = env.step(a)
        assert info["result"].valid and info["result"].reason not in ("rotation", "off_part"), info["result"].reason
        _, _, _, _, info = env.step(np.full(12, np.nan))
        assert info["result"].reason == "nan" and not info["result"].valid
    finally:
        env.close()


def test_bad_input_errors_list_valid_choices():
    with pytest.raises(ConfigError, match="unknown task 'weld'.*screw, push, pull, pickup"):
        EvalConfig("weld", "random")
    with pytest.raises(ConfigError, match="unknown method 'magic'.*heuristic"):
        EvalConfig("screw", "magic")
    with pytest.raises(ConfigError, match="unknown split 'val'.*train, validation, test"):
        EvalConfig("screw", "random", split="val")
    with pytest.raises(CatalogError, match="not in the screw/train split; valid: desk-"):
        make_env("screw", "train", assemblies=["lamp-disc-centre"])
    with pytest.raises(ConfigError, match="unknown TaskConfig field"):
        make_env("screw", "train", overrides={"torque": 3})
