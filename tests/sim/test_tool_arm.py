"""The Panda tool arm on real ManiSkill scenes: mounted at the operation, its hand on the grasp
whenever it is looked at during the operation (solved on demand), the parked mode refused, optional collisions with the
support gripper, and bad configuration."""
from __future__ import annotations

import numpy as np
import pytest
import sapien

from a3d_bench.eval.runner import make_env
from a3d_bench.geometry import quat_to_mat
from a3d_bench.methods import make_method
from a3d_bench.errors import ConfigError
from a3d_bench.tasks import TaskConfig
from a3d_bench.tasks.support import make_action

from helpers import nominal_overrides


def tcp_error(u, target: sapien.Pose) -> tuple[float, float]:
    """(m, deg) between the arm's TCP and `target`, the angle modulo the hand's half-turn symmetry."""
    tcp = u.tool_arm.tcp_pose()
    dp = float(np.linalg.norm(tcp[:3] - np.asarray(target.p)))
    Ra, Rb = quat_to_mat(tcp[3:]), quat_to_mat(np.asarray(target.q))
    z_err = np.degrees(np.arccos(np.clip(Ra[:, 2] @ Rb[:, 2], -1, 1)))   # approach axis
    y_err = np.degrees(np.arccos(np.clip(abs(Ra[:, 1] @ Rb[:, 1]), -1, 1)))  # finger axis, up to sign
    return dp, float(max(z_err, y_err))


@pytest.mark.parametrize("task", ["screw", "pull", "pickup"])
def test_hand_stays_on_the_grasp_through_the_operation(task):
    """Whenever something looks at the arm during the operation (here: at every control step),
    its hand is on the held body's grasp; in the default (non-colliding) mode nothing is solved
    unless something looks."""
    from a3d_bench.sim.tool_arm import ToolArm

    env = make_env(task, "train", nominal_overrides(task))  # the heuristic holds: whole operations
    u = env.unwrapped
    errors, solves = [], []
    follow = u._follow_with_tool
    solve = ToolArm.solve

    def looking_follow():
        follow()
        u._sync_tool_arm()  # what observe(), render() and tool_arm_chain() do before reading the arm
        errors.append(tcp_error(u, u._held_pose() * u._grasp_in_held))

    def counting_solve(arm, target):
        solves.append(1)
        return solve(arm, target)

    try:
        for seed in (3, 4):
            obs, info = env.reset(seed=seed)
            assert info["tool_mounted"], (task, seed)
            dp, ang = tcp_error(u, u.tool_grasp())
            assert dp < 2e-3 and ang < 2.0, (task, seed, dp, ang)
            base = u.tool_arm.robot.pose.raw_pose[0].numpy()
            assert np.allclose(obs.tool_arm[0], base[:3], atol=1e-5)  # the chain runs base -> TCP
            assert np.allclose(obs.tool_arm[-1], u.tool_arm.tcp_pose()[:3], atol=1e-5)
            assert 0.3 < np.linalg.norm(base[:2] - obs.p_op[:2]) < 1.0  # mounted beside the work
            method = make_method("heuristic")
            method.reset(seed)
            action = method.act(obs, []).action
            # unobserved: the attempt solves the arm only at its start and for the next observation
            ToolArm.solve = counting_solve
            try:
                _, _, _, _, info = env.step(action)
            finally:
                ToolArm.solve = solve
            assert info["tool_ik_failures"] == 0, (task, seed)
            assert 1 <= len(solves) <= 4, (task, len(solves))
            solves.clear()
            env.reset(seed=seed)  # the same start again: the step's attempt may have moved the base
            u._follow_with_tool = looking_follow
            try:
                u.run_attempt(action)
            finally:
                u._follow_with_tool = follow
        assert len(errors) > 20  # looked at every control step of two operations
        dps, angs = np.array(errors).T
        assert dps.max() < 2e-3 and angs.max() < 2.0, (task, dps.max(), angs.max())
    finally:
        env.close()


def test_the_parked_arm_of_benchmark_0_1_is_refused_naming_the_tag():
    with pytest.raises(ConfigError, match=r"must be one of posed, got 'parked' .*git tag benchmark-0.4"):
        make_env("screw", "train", {"tool_arm": "parked"})


def support_inside_the_tool_hand(obs, u):
    """A support action whose gripper start pose overlaps the tool arm's hand: pressing down on the
    base point nearest below the tool's TCP, approached along the tool's own approach axis."""
    pts = obs.base_points
    tcp = u.tool_arm.tcp_pose()
    i = int(np.argmin(np.linalg.norm(pts[:, :2] - tcp[:2], axis=1)))
    return make_action(pts[i, :3], -quat_to_mat(tcp[3:])[:, 2])


def test_collisions_with_the_tool_arm_are_optional():
    """Pick-up (the tool's hand comes from above onto the rim): a support started inside the
    tool's hand is a collision with the arm only when tool_arm_collisions is on."""
    for collide in (True, False):
        env = make_env("pickup", "train", {"tool_arm_collisions": collide})
        try:
            u = env.unwrapped
            obs, _ = env.reset(seed=2)
            _, _, _, _, info = env.step(support_inside_the_tool_hand(obs, u))
            res = info["result"]
            arm_links = {link.name for link in u.tool.robot.get_links()}
            hit_arm = res.reason == "collision"
            assert hit_arm == collide, (collide, res.reason, res.contact_with)
            if not collide:
                assert res.contact_with not in arm_links or res.contact_with == ""
        finally:
            env.close()


def test_colliding_tool_arm_never_jumps_through_the_support(monkeypatch):
    """Pull, seed 0: before the continuity guard, the arm switched IK branch mid-attempt (one
    teleport of ~3 rad through the support gripper) and flung the drawer up to 1 m. With arm
    collisions on, every following step moves each joint by at most TOOL_TRACK_MAX_JUMP and the
    base stays near its threshold."""
    from a3d_bench.eval.protocol import run_episode
    from a3d_bench.sim.tool_arm import ToolArm
    from a3d_bench.tasks.tool_mount import TOOL_TRACK_MAX_JUMP

    env = make_env("pull", "train", {"tool_arm_collisions": True})
    try:
        jumps = []
        reach = ToolArm.reach

        def tracked(arm, target, max_jump=None):
            q0 = arm._q.copy()
            ok = reach(arm, target, max_jump)
            if max_jump is not None:
                jumps.append(float(np.abs(arm._q[:7] - q0[:7]).max()))
            return ok

        monkeypatch.setattr(ToolArm, "reach", tracked)
        rec = run_episode(env, make_method("heuristic"), 0)
        assert jumps and max(jumps) <= TOOL_TRACK_MAX_JUMP + 1e-9
        for a in rec.attempts:
            assert a.result.max_translation < 0.1, (a.result.reason, a.result.max_translation)
    finally:
        env.close()


def test_a_part_thrown_out_of_view_ends_the_episode_not_the_run():
    env = make_env("push", "train")
    try:
        u = env.unwrapped
        env.reset(seed=0)
        u.active.base.set_pose(sapien.Pose(p=[0.0, 0.0, -5.0]))  # below the table: no camera sees it
        obs, _, done, _, info = env.step(None)
        assert done and "not visible" in info["observation_error"]
        assert u.observation_space.contains(obs) and not obs.points.any()  # an all-zero cloud
        assert info["result"].reason in {"displaced", "goal_missed", "ok"}
    finally:
        env.close()


def test_mount_falls_back_to_the_next_candidate():
    """A first mount distance out of reach: the arm stands at the next one (v0.2.1 crashed here
    once, on cabinets, where the first candidate fails)."""
    env = make_env("push", "train")
    try:
        u = env.unwrapped
        env.reset(seed=1)
        path = u.tool_path()
        h = u.tool_standoff(path[0])
        d_ok = float(np.linalg.norm(u.tool_arm.robot.pose.raw_pose[0, :2].numpy() - np.asarray(path[0].p)[:2]))
        assert u.tool_arm.mount(path, h, [5.0, d_ok], [0.0, u.tool_arm.robot.pose.raw_pose[0, 2].item()])
        base = u.tool_arm.robot.pose.raw_pose[0].numpy()
        assert abs(np.linalg.norm(base[:2] - np.asarray(path[0].p)[:2]) - d_ok) < 1e-4
        assert not u.tool_arm.mount(path, h, [5.0], [0.0]), "nothing within reach 5 m away"
    finally:
        env.close()
    for seed in range(4):  # the cabinets' first candidate fails
        test_env = make_env("push", "validation")
        try:
            _, info = test_env.reset(seed=seed)
            assert info["tool_mounted"]
        finally:
            test_env.close()


def test_unreachable_target_is_counted_not_raised():
    env = make_env("push", "train")
    try:
        env.reset(seed=0)
        arm = env.unwrapped.tool_arm
        q_before = arm.robot.get_qpos()[0].numpy().copy()
        far = sapien.Pose(p=[5.0, 5.0, 1.0])
        assert arm.solve(far) is None
        assert not arm.reach(far)
        assert arm.ik_failures == 1
        assert np.allclose(arm.robot.get_qpos()[0].numpy(), q_before)
        lo, hi = arm._limits[:, 0], arm._limits[:, 1]
        q = arm.solve(env.unwrapped.tool_grasp())
        assert q is not None and np.all(q[:7] >= lo - 1e-6) and np.all(q[:7] <= hi + 1e-6)
    finally:
        env.close()


def test_bad_tool_arm_config_names_the_choices():
    with pytest.raises(ConfigError, match="must be one of posed, got 'floating'$"):
        TaskConfig(tool_arm="floating")
