"""Every failure reason an attempt can end with is produced by real physics or real validation:
`unreachable`, `rotation` (invalid actions: scored 0, nothing moves) and `arm_collision` (the tool
arm stops when it touches the support gripper, only with tool_arm_collisions on)."""
from __future__ import annotations

import numpy as np

from a3d_bench.eval.runner import make_env
from a3d_bench.tasks.support import SupportAction, make_action

LOOSE = {"max_translation": 0.5, "max_rotation": 90.0}  # let the operation run on until the arm arrives


def test_invalid_actions_are_named_scored_zero_and_move_nothing():
    env = make_env("push", "train", {"max_attempts": 3})
    try:
        u = env.unwrapped
        obs, _ = env.reset(seed=1)
        before = u.base_pose().copy()
        low = obs.base_points[int(np.argmin(obs.base_points[:, 2])), :3]
        # approached from below the table: d points down, the hand would start under the table top
        _, reward, _, _, info = env.step(make_action(low, [0.0, 0.0, -1.0]).to_vector())
        assert info["result"].reason == "unreachable" and not info["result"].valid and reward == 0.0
        # a method's SupportAction that is not a rotation (a 12-number vector would be projected onto
        # SO(3) instead: tests/sim/test_tasks.py::test_a_sampled_gym_action_is_a_real_attempt)
        bad_r = SupportAction(obs.base_points[0, :3].astype(np.float64), 2.0 * np.eye(3))
        _, reward, _, _, info = env.step(bad_r)
        assert info["result"].reason == "rotation" and not info["result"].valid and reward == 0.0
        assert np.allclose(u.base_pose(), before, atol=1e-4)
    finally:
        env.close()


def _support_near_the_handle(obs, k: int):
    pts = obs.base_points
    i = np.argsort(np.linalg.norm(pts[:, :3] - obs.p_op, axis=1))[10 * k]
    return make_action(pts[i, :3], pts[i, 3:6])


def test_the_tool_arm_stops_on_the_support_only_when_arm_collisions_are_on():
    """Push, seed 0: a support on the carcass front next to the handle is in the hand's path as it
    pushes the drawer home. With collisions on the arm runs into it (arm_collision); without, the
    arm passes through and the attempt ends otherwise."""
    reasons = {}
    for collide in (True, False):
        env = make_env("push", "train", {"tool_arm_collisions": collide, **LOOSE})
        try:
            u = env.unwrapped
            obs, _ = env.reset(seed=0)
            snap = u.snapshot()
            reasons[collide] = []
            for k in range(20):
                reasons[collide].append(u.run_attempt(_support_near_the_handle(obs, k)).reason)
                u.restore(snap)
        finally:
            env.close()
    assert "arm_collision" in reasons[True], reasons[True]
    assert "arm_collision" not in reasons[False], reasons[False]
    hit = [k for k, r in enumerate(reasons[True]) if r == "arm_collision"]
    # the same support without arm collisions is a valid attempt: it was the arm that stopped it
    assert any(reasons[False][k] in ("ok", "goal_missed", "displaced") for k in hit), reasons
