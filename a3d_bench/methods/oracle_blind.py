"""`oracle-blind`: the oracle's search with perfect geometry and no knowledge of the episode's hidden
parameters. Each candidate is scored by its mean reward over `n_draws` draws from the task's hidden
prior (never the episode's own draw: the env's true parameters are put back after each what-if).
Its first-attempt gap to `oracle` measures how much knowing the hidden state (what interaction
reveals) can gain (docs/methods.md).
"""
from __future__ import annotations

import numpy as np

from ..tasks.hidden import draw_prior
from .oracle import OracleSupport
from .registry import register_method


@register_method("oracle-blind", privileged=True)
class BlindOracleSupport(OracleSupport):
    name = "oracle-blind"
    arg_ranges = {**OracleSupport.arg_ranges, "n_draws": (1, None)}
    needs_env = True

    def __init__(self, seed: int = 0, n_random: int | None = None, n_heuristic: int | None = None,
                 n_spread: int | None = None, n_rim: int = 24, n_draws: int = 4):
        super().__init__(seed, n_random, n_heuristic, n_spread, n_rim)
        self.n_draws = n_draws

    def _prepare(self, env) -> None:
        self._draws = [draw_prior(env.hidden_prior, self.rng) for _ in range(self.n_draws)]

    def _key(self, env, cand, snap) -> tuple:
        """Mean reward over the imagined draws; the snapshot restores the episode's true draw."""
        rewards, valid = [], True
        for h in self._draws:
            env.set_hidden(h)
            res = env.run_attempt(cand)
            env.restore(snap)
            rewards.append(res.reward)
            valid &= res.valid
        return (float(np.mean(rewards)), valid)

    def config(self) -> dict:
        return {**super().config(), "n_draws": self.n_draws}
