"""`env.snapshot()` / `restore()` and the oracle that rests on them, on real physics (CPU).

A restore that leaked state between candidates (the base left where the last what-if moved it,
the attempt counter or goal progress carried over, the hidden draw replaced) would corrupt the
oracle silently: every candidate after the first would be judged in a different scene.
"""
from __future__ import annotations

import numpy as np

from a3d_bench.eval.runner import make_env
from a3d_bench.methods import make_method
from a3d_bench.methods.heuristic import heuristic_scores
from a3d_bench.tasks.support import make_action

# tolerances: PhysX keeps solver warm-start history across set_state_dict, which is not part of the
# state; after a whole attempt plus the tool's re-grasp we measured 0.12 mm on a 7 mm translation,
# and on a fresh install of 2026-12-16 0.059 deg on a 0.76 deg rotation (m: 1.02e-3). A restore that
# leaked the unsupported attempt would differ by its displacement: > 2 cm or > 5 deg.
NUMERIC = {"goal_completion": 0.01, "translation": 5e-4, "rotation": 0.1, "yaw": 0.1,
           "max_translation": 5e-4, "max_rotation": 0.1, "reward": 0.01}
M_ATOL = 2e-3


def _same_attempt(a, b) -> None:
    assert (a.valid, a.reason, a.success) == (b.valid, b.reason, b.success), (a.summary(), b.summary())
    for k, tol in NUMERIC.items():
        assert abs(getattr(a, k) - getattr(b, k)) < tol, (k, getattr(a, k), getattr(b, k))
    assert np.allclose(a.m, b.m, atol=M_ATOL)


def test_restore_undoes_an_attempt_that_moved_the_base():
    env = make_env("push", "train", assemblies=["drawer-v00"])
    try:
        u = env.unwrapped
        obs, _ = env.reset(seed=2)
        score, dirs = heuristic_scores(obs)
        i = int(np.argmax(score))
        good = make_action(obs.base_points[i, :3], dirs[i])
        fresh = u.run_attempt(good)  # the reference: the first thing done in this episode

        obs, _ = env.reset(seed=2)
        before = u.base_pose().copy()
        snap = u.snapshot()
        _, _, _, _, info = env.step(None)  # unsupported: the base is dragged past the threshold
        moved = info["result"]
        assert moved.reason == "displaced" and max(moved.max_translation / 0.02, moved.max_rotation / 5.0) > 1.0
        assert np.linalg.norm(u.base_pose()[:3] - before[:3]) > 0.01 and u.attempt_index == 1
        u.restore(snap)
        assert np.allclose(u.base_pose(), before, atol=1e-6)
        assert u.attempt_index == 0 and u.progress == 0.0 and not u.episode_done
        _same_attempt(u.run_attempt(good), fresh)
    finally:
        env.close()


def test_restore_keeps_the_episodes_hidden_draw():
    env = make_env("screw", "train", {"max_attempts": 1})
    try:
        u = env.unwrapped
        env.reset(seed=4)
        truth = dict(u.hidden)
        snap = u.snapshot()
        u.set_hidden({**truth, "thread_hand": -truth["thread_hand"], "torque_scale": 1.7})
        u.restore(snap)
        assert u.hidden == truth
    finally:
        env.close()


def test_the_oracles_choice_scores_what_its_search_predicted():
    """The oracle simulates every candidate from one snapshot and picks the best; executed for real
    in the episode, its choice must give the very outcome the search predicted for it."""
    env = make_env("push", "train")
    try:
        u = env.unwrapped
        for seed in (0, 5):
            obs, _ = env.reset(seed=seed)
            oracle = make_method("oracle", n_random=4, n_heuristic=2, n_spread=4)
            oracle.reset(seed)
            snap = u.snapshot()
            predicted = {}
            for cand in oracle.candidates(obs):
                predicted[cand.point.tobytes() + cand.rotation.tobytes()] = u.run_attempt(cand)
                u.restore(snap)
            oracle.reset(seed)  # the same candidates again, now chosen by the oracle itself
            choice = oracle.act(obs, [], env=u).action
            real = u.run_attempt(choice)
            _same_attempt(real, predicted[choice.point.tobytes() + choice.rotation.tobytes()])
            assert real.reward == max(r.reward for r in predicted.values())
    finally:
        env.close()
