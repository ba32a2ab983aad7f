"""The observation after an episode's last attempt is rendered only for Gymnasium callers: the
protocol never reads it, so its runner skips those 4 renders (issue 43), and a Gymnasium step
that ends the episode still returns an element of the observation space."""
from __future__ import annotations

from a3d_bench.eval.protocol import run_episode
from a3d_bench.eval.runner import make_env
from a3d_bench.methods import make_method


def test_the_protocol_renders_one_observation_per_attempt_it_uses_and_gymnasium_still_gets_the_last():
    env = make_env("screw", "train", {"max_attempts": 2})
    u = env.unwrapped
    calls = []
    observe = type(u).observe

    def counted(self):
        calls.append(self.attempt_index)
        return observe(self)

    try:
        type(u).observe = counted
        rec = run_episode(env, make_method("none"), 4)  # no support: both attempts fail
        assert len(rec.attempts) == 2
        assert calls == [0, 1], calls  # reset's and the one before attempt 2; none after the last
        assert u.observe_final, "the runner puts the env's setting back"
        # a Gymnasium caller: the step that ends the episode returns a real observation
        obs, _ = env.reset(seed=4)
        env.step(None)
        last, _, terminated, _, info = env.step(None)
        assert terminated and "observation_skipped" not in info
        assert u.observation_space.contains(last)
    finally:
        type(u).observe = observe
        env.close()
