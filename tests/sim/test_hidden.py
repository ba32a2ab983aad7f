"""Benchmark v0.3's hidden episode parameters on real physics (CPU): drawn from the seed, applied to
the physics, never observed; Gymnasium conformance of the four v2 ids; the blind oracle is blind."""
from __future__ import annotations

import numpy as np
import torch
import pytest
from gymnasium.utils.env_checker import check_env

from a3d_bench.eval.protocol import run_episode
from a3d_bench.eval.runner import make_env
from a3d_bench.methods import make_method
from a3d_bench.errors import ConfigError
from a3d_bench.tasks import ENV_CLASSES, TASKS
from a3d_bench.tasks.hidden import draw_hidden


@pytest.mark.parametrize("task", sorted(TASKS))
def test_the_current_ids_pass_the_gymnasium_checker(task):
    assert TASKS[task].endswith("-v4")  # benchmark 1.0: one suffix for the four tasks
    from a3d_bench.envs import A3DGymWrapper

    env = make_env(task, "train", {"max_attempts": 1})
    try:
        gym_env = A3DGymWrapper(env.unwrapped)  # Gymnasium's conventions (ManiSkill's CPUGymWrapper)
        check_env(gym_env, skip_render_check=True)
        obs, _ = gym_env.reset(seed=3)
        assert env.unwrapped.observation_space.contains(obs)
        _, reward, terminated, truncated, info = gym_env.step(env.unwrapped.action_space.sample())
        assert type(terminated) is type(truncated) is bool and isinstance(reward, float)
        assert type(info["success"]) is bool
        # the env itself: ManiSkill's batched form for its one scene
        env.reset(seed=3)
        _, reward, terminated, truncated, info = env.step(env.unwrapped.action_space.sample())
        assert reward.shape == terminated.shape == truncated.shape == info["success"].shape == (1,)
        assert terminated.dtype == truncated.dtype == torch.bool
    finally:
        env.close()


def test_same_seed_same_draw_and_draws_cover_the_prior():
    prior = ENV_CLASSES["screw"].hidden_prior
    assert draw_hidden(prior, 5) == draw_hidden(prior, 5)
    draws = [draw_hidden(prior, s) for s in range(40)]
    assert {d["thread_hand"] for d in draws} == {1.0, -1.0}
    t = [d["torque_scale"] for d in draws]
    assert min(t) < 1.0 and max(t) > 1.5  # U[0.8, 1.8] (benchmark 1.0)
    one = [draw_hidden(prior, s, "torque_scale") for s in range(40)]
    assert all(d["thread_hand"] == 1.0 and d["mass_scale"] == 1.0 for d in one)
    assert [d["torque_scale"] for d in one] == t  # a selection never shifts the drawn values
    assert draw_hidden(prior, 5, "none") == {p.name: p.nominal for p in prior}


def test_bad_hidden_selection_names_the_valid_parameters():
    with pytest.raises(ConfigError, match=r"hidden='thread': unknown parameter\(s\) \['thread'\].*thread_hand"):
        make_env("screw", "train", {"hidden": "thread"})


@pytest.mark.parametrize("task", ["screw", "pickup"])
def test_observation_carries_no_hidden_state(task):
    """One seed under two hidden draws: identical observations before the first attempt, other labels."""
    obs = {}
    for hidden in ("all", "none"):
        env = make_env(task, "train", {"hidden": hidden})
        try:
            o, info = env.reset(seed=2)
            obs[hidden] = (o, env.unwrapped.privileged()["hidden"])
        finally:
            env.close()
    (a, ha), (b, hb) = obs["all"], obs["none"]
    assert ha != hb
    assert set(a) == set(b) == {"points", "p_op", "tool_state", "tool_grasp"}
    for k in a:
        assert np.array_equal(a[k], b[k]), k
    assert not hasattr(a, "op_direction")


@pytest.mark.parametrize("task", ["screw", "push", "pull", "pickup"])
def test_no_hidden_parameter_shows_in_the_observation(task, monkeypatch):
    """Rule: for every task and every hidden parameter of its prior, two episodes of one seed that
    differ only in that parameter's value (its two extremes, or two of its choices) observe exactly
    the same thing before the first attempt (mutation: any parameter leaking into the clouds, p_op or
    the tool's poses, e.g. a rail asymmetry that shifts the door)."""
    env = make_env(task, "train")
    try:
        u = env.unwrapped
        prior = type(u).hidden_prior
        assert prior, task
        nominal = {p.name: float(p.nominal) for p in prior}
        for p in prior:
            values = (p.choices[0], p.choices[-1]) if p.choices else (p.lo, p.hi)
            seen = []
            for v in values:
                draw = {**nominal, p.name: float(v)}
                monkeypatch.setattr(u, "_draw_hidden", lambda d=draw: setattr(u, "hidden", dict(d)))
                obs, _ = env.reset(seed=4)
                assert u.privileged()["hidden"][p.name] == float(v)  # the draw was applied
                seen.append(obs)
            a, b = seen
            for k in a:
                assert np.array_equal(a[k], b[k]), (task, p.name, k)
    finally:
        env.close()


def _values(x) -> list:
    """Every leaf value of a nested dict / list / array, flattened to floats where numeric."""
    if isinstance(x, dict):
        return [v for k in x for v in _values(x[k])]
    if isinstance(x, (list, tuple)):
        return [v for e in x for v in _values(e)]
    if isinstance(x, np.ndarray):
        return [float(v) for v in x.ravel()] if x.dtype.kind in "fiub" else [x]
    if isinstance(x, (bool, int, float, np.floating, np.integer)):
        return [float(x)]
    return [x]


@pytest.mark.parametrize("task", ["screw", "push", "pull", "pickup"])
def test_info_carries_no_privileged_state(task):
    """Neither reset's nor step's `info` holds the hidden draw or the operation's direction (an agent
    reading `info` could cheat); env.privileged() still has them for the oracle and the labels."""
    env = make_env(task, "train", {"max_attempts": 2})
    try:
        u = env.unwrapped
        _, info_reset = env.reset(seed=3)
        priv = u.privileged()
        _, _, _, _, info_step = env.step(None)
        secret = [v for v in _values(priv["hidden"]) + _values(priv["op_direction"])
                  if isinstance(v, float) and v not in (0.0, 1.0, -1.0)]  # the draw's non-trivial numbers
        assert secret, priv
        for info in (info_reset, info_step):
            assert not {"hidden", "op_direction"} & set(info), sorted(info)
            leaked = [v for v in _values({k: v for k, v in info.items() if k != "result"}) if v in secret]
            assert not leaked, (task, leaked)
        assert set(priv) == {"hidden", "op_direction"} and priv["hidden"]
    finally:
        env.close()


def test_thread_hand_turns_an_unsupported_base_the_other_way():
    env = make_env("screw", "train")
    try:
        u = env.unwrapped
        yaws = {}
        for hand in (1.0, -1.0):
            env.reset(seed=4)
            u.set_hidden({**u.hidden, "thread_hand": hand, "torque_scale": 1.0})
            res = u.run_attempt(None)
            assert res.reason == "displaced"
            yaws[hand] = res.yaw
        # right-hand tightening turns clockwise seen from above (negative yaw), left-hand the other way
        assert yaws[1.0] < -1.0 and yaws[-1.0] > 1.0
    finally:
        env.close()


def test_rail_asymmetry_turns_a_supported_drawer_toward_its_side():
    env = make_env("push", "train", assemblies=["drawer-v00"])
    try:
        u = env.unwrapped
        yaw = {}
        for side in (1.0, -1.0):
            obs, _ = env.reset(seed=1)
            u.set_hidden({**u.hidden, "rail_asymmetry": side * 0.8, "rail_friction_scale": 1.5})
            d = make_method("heuristic").act(obs, []).action
            res = u.run_attempt(d)
            yaw[side] = res.yaw
        assert np.sign(yaw[1.0]) != np.sign(yaw[-1.0]) and abs(yaw[1.0]) > 0.2 and abs(yaw[-1.0]) > 0.2, yaw
    finally:
        env.close()


def _blocking_face_support(obs, side: float):
    """The heuristic's blocking face, but at `side` x 0.75 of its half-width across the rail (the
    highest such point), approached as the heuristic approaches."""
    from a3d_bench.methods.heuristic import heuristic_scores, tool_motion_axis
    from a3d_bench.tasks.support import make_action

    score, dirs = heuristic_scores(obs)
    xyz = obs.base_points[:, :3]
    lateral = np.cross([0.0, 0.0, 1.0], tool_motion_axis(obs))
    offset = (xyz - obs.p_op) @ (lateral / np.linalg.norm(lateral))
    face = np.isfinite(score)
    target = side * 0.75 * np.abs(offset[face]).max()
    i = int(np.argmax(np.where(face, xyz[:, 2] - 10.0 * np.abs(offset - target), -np.inf)))
    return make_action(xyz[i], dirs[i])


def test_the_supports_side_against_the_rail_asymmetry_decides():
    """One rail binding (asymmetry +-0.8): a block on one side of the face holds the base, the same
    block on the other side lets it turn past the threshold, and flipping the asymmetry flips which
    side holds. A static rule cannot know the side; only interaction reveals it."""
    env = make_env("push", "train", assemblies=["drawer-v05"])
    try:
        u = env.unwrapped
        outcome = {}
        for asym in (0.8, -0.8):
            for side in (-1.0, 1.0):
                obs, _ = env.reset(seed=3)
                u.set_hidden({**u.hidden, "rail_asymmetry": asym, "rail_friction_scale": 1.2,
                              "friction_scale": 1.0, "mass_scale": 1.0})
                res = u.run_attempt(_blocking_face_support(obs, side))
                outcome[asym, side] = (res.reason, round(res.yaw, 1))
        holds = {k: v[0] == "ok" for k, v in outcome.items()}
        assert holds[0.8, -1.0] != holds[0.8, 1.0], outcome
        assert holds[-0.8, -1.0] == holds[0.8, 1.0] and holds[-0.8, 1.0] == holds[0.8, -1.0], outcome
        failed = [v for k, v in outcome.items() if not holds[k]]
        assert all(reason == "displaced" and abs(yaw) > 5.0 for reason, yaw in failed), outcome
    finally:
        env.close()


def test_results_rows_carry_hidden_labels_and_the_oracle_blind_is_blind():
    env = make_env("screw", "train", {"max_attempts": 1})
    try:
        u = env.unwrapped
        rec = run_episode(env, make_method("none"), 6)
        row = rec.row()
        assert {f"hidden_{p.name}" for p in u.hidden_prior} <= set(row)
        assert row["hidden_thread_hand"] == draw_hidden(u.hidden_prior, 6)["thread_hand"]
        # the label: the leg's angular velocity, -axis for a right-hand thread (the desk leg axis is +z)
        assert np.allclose(rec.attempts[0].op_direction, [0, 0, -row["hidden_thread_hand"]], atol=1e-3)
        # the blind oracle decides the same under two different true draws; the truth survives its search
        blind = make_method("oracle-blind", n_random=2, n_heuristic=2, n_spread=2, n_draws=2)
        picks = []
        for hand in (1.0, -1.0):
            obs, _ = env.reset(seed=8)
            truth = {**u.hidden, "thread_hand": hand}
            u.set_hidden(truth)
            blind.reset(8)
            picks.append(blind.act(obs, [], env=u).action.point)
            assert u.hidden == truth
        assert np.allclose(picks[0], picks[1])
    finally:
        env.close()


def test_oracle_uses_the_true_draw():
    """The oracle's what-ifs run on the episode's own physics: its pick succeeds under the true draw,
    and its search leaves the true draw in place."""
    env = make_env("screw", "train", {"max_attempts": 1})
    try:
        u = env.unwrapped
        obs, _ = env.reset(seed=0)
        oracle = make_method("oracle")
        oracle.reset(0)
        act = oracle.act(obs, [], env=u).action
        snap = u.snapshot()
        assert u.run_attempt(act).success
        u.restore(snap)
        assert u.hidden == snap["hidden"]
    finally:
        env.close()


def test_screw_records_the_thread_torque_its_physics_applied():
    """torque_scale's label (rows, datasets, `privileged`) is the torque the thread was given: the
    draw, raised to UNSUPPORTED_SPIN x the episode's table-friction torque where it is lower (seed
    28's draw, 0.58, is below its floor, 0.90), so that by-hidden breakdowns bin what the physics did;
    an episode above its floor keeps its draw. The unsupported base still spins."""
    import pytest

    from a3d_bench.tasks.defaults import UNSUPPORTED_SPIN
    from a3d_bench.tasks.hidden import draw_hidden
    from a3d_bench.tasks.screw import THREAD_OVER_TABLE

    env = make_env("screw", "train")
    try:
        u = env.unwrapped
        for seed, floored in ((28, True), (4, False)):
            raw = draw_hidden(u.hidden_prior, seed)
            floor = UNSUPPORTED_SPIN * raw["friction_scale"] * raw["mass_scale"] / THREAD_OVER_TABLE
            assert (raw["torque_scale"] < floor) == floored
            env.reset(seed=seed)
            label = u.privileged()["hidden"]["torque_scale"]
            assert label == pytest.approx(max(raw["torque_scale"], floor))
            assert {k: v for k, v in u.privileged()["hidden"].items() if k != "torque_scale"} == \
                {k: v for k, v in raw.items() if k != "torque_scale"}
        env.reset(seed=28)
        assert u.run_attempt(None).reason == "displaced"
    finally:
        env.close()
